#include "support/image_check.hpp"

#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include <png.h>

namespace mathchan::test {

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

ImageFacts inspect_png(const std::string& path) {
  ImageFacts facts;
  const std::string bytes = read_file(path);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) == 0) {
    facts.error = image.message;
    return facts;
  }
  image.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) == 0) {
    facts.error = image.message;
    png_image_free(&image);
    return facts;
  }
  facts.valid = true;
  facts.width = static_cast<int>(image.width);
  facts.height = static_cast<int>(image.height);
  std::map<unsigned, std::size_t> histogram;
  const std::size_t count = pixels.size() / 4;
  for (std::size_t i = 0; i < count; ++i) {
    unsigned rgba = 0;
    std::memcpy(&rgba, &pixels[i * 4], 4);
    ++histogram[rgba];
  }
  std::size_t most = 0;
  for (const auto& [colour, n] : histogram) most = std::max(most, n);
  facts.ink = count == 0 ? 0.0 : static_cast<double>(count - most) / static_cast<double>(count);
  return facts;
}

ImageFacts inspect_svg(const std::string& path) {
  ImageFacts facts;
  const std::string text = read_file(path);
  std::smatch root;
  static const std::regex kRoot(
      R"re(<svg[^>]*\bwidth="([0-9.]+)[a-z]*"[^>]*\bheight="([0-9.]+)[a-z]*")re");
  if (!std::regex_search(text, root, kRoot) || text.find("</svg>") == std::string::npos) {
    facts.error = "no complete <svg> root element with width and height";
    return facts;
  }
  facts.valid = true;
  facts.width = static_cast<int>(std::stod(root[1].str()));
  facts.height = static_cast<int>(std::stod(root[2].str()));
  static const std::regex kElement(R"(<(path|polyline|line|circle|rect)\b)");
  facts.ink = static_cast<double>(std::distance(
      std::sregex_iterator(text.begin(), text.end(), kElement), std::sregex_iterator()));
  return facts;
}

std::vector<std::string> svg_texts(const std::string& path) {
  std::vector<std::string> texts;
  for (auto& element : svg_text_elements(path)) texts.push_back(std::move(element.text));
  return texts;
}

std::vector<SvgText> svg_text_elements(const std::string& path) {
  const std::string svg = read_file(path);
  std::vector<SvgText> texts;
  static const std::regex kText(R"(<text\b([^>]*)>([\s\S]*?)</text>)");
  static const std::regex kFill(R"re(\bfill="([^"]*)")re");
  static const std::regex kTag(R"(<[^>]*>)");
  static const std::regex kReference(R"(&#(x?)([0-9A-Fa-f]+);)");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), kText); it != std::sregex_iterator();
       ++it) {
    const std::string inner = std::regex_replace((*it)[2].str(), kTag, "");
    const std::string attributes = (*it)[1].str();
    std::smatch fill;
    std::regex_search(attributes, fill, kFill);
    std::string decoded;
    std::size_t at = 0;
    for (auto ref = std::sregex_iterator(inner.begin(), inner.end(), kReference);
         ref != std::sregex_iterator(); ++ref) {
      decoded += inner.substr(at, static_cast<std::size_t>(ref->position()) - at);
      const auto code = std::stoul((*ref)[2].str(), nullptr, (*ref)[1].length() > 0 ? 16 : 10);
      if (code < 0x80) decoded += static_cast<char>(code);  // the tests look for ASCII names
      at = static_cast<std::size_t>(ref->position() + ref->length());
    }
    decoded += inner.substr(at);
    texts.push_back({decoded, fill.empty() ? "" : fill[1].str()});
  }
  return texts;
}

}  // namespace mathchan::test
