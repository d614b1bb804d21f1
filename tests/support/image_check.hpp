#pragma once

#include <string>
#include <vector>

namespace mathchan::test {

/// What a test needs to know about a rendered image.
struct ImageFacts {
  bool valid = false;  ///< the file decodes as the format its name says
  int width = 0;
  int height = 0;
  /// Share of pixels (PNG) that differ from the most common colour, 0..1; for SVG the number of
  /// drawing elements (path, polyline, line, circle, rect) instead.
  double ink = 0.0;
  std::string error;  ///< why it is not valid
};

/// Decodes a PNG with libpng and counts the pixels that are not background.
[[nodiscard]] ImageFacts inspect_png(const std::string& path);
/// Checks an SVG's root element and counts its drawing elements.
[[nodiscard]] ImageFacts inspect_svg(const std::string& path);

/// An SVG <text> element: its text (character references decoded) and its fill colour.
struct SvgText {
  std::string text;
  std::string fill;  ///< e.g. "#1F77B4"; "" when the element has none
};

/// The <text> elements of an SVG, in document order.
[[nodiscard]] std::vector<SvgText> svg_text_elements(const std::string& path);
/// Only their texts.
[[nodiscard]] std::vector<std::string> svg_texts(const std::string& path);

}  // namespace mathchan::test
