#include "mathchan/channel.hpp"

#include <array>
#include <utility>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

namespace {

constexpr std::array<std::pair<SignConvention, std::string_view>, 5> kConventionNames{{
    {SignConvention::kNone, "none"},
    {SignConvention::kIso8855, "iso8855"},
    {SignConvention::kCompass, "compass"},
    {SignConvention::kClockwisePositive, "clockwise"},
    {SignConvention::kRightPositive, "right-positive"},
}};

}  // namespace

std::string_view to_string(SignConvention convention) noexcept {
  for (const auto& [value, name] : kConventionNames) {
    if (value == convention) return name;
  }
  return "none";
}

SignConvention sign_convention_from_string(std::string_view text) {
  std::string valid;
  for (const auto& [value, name] : kConventionNames) {
    if (name == text) return value;
    valid += valid.empty() ? "" : ", ";
    valid += name;
  }
  throw UsageError(fmt::format("unknown sign convention '{}'; use one of: {}", text, valid));
}

Channel::Channel(ChannelInfo info, TimeBasePtr time, std::vector<double> values)
    : info_(std::move(info)), time_(std::move(time)), values_(std::move(values)) {}

ChannelPtr Channel::create(ChannelInfo info, TimeBasePtr time, std::vector<double> values) {
  if (info.name.empty()) {
    throw OperatorError("a channel needs a name; got an empty one");
  }
  if (!time) {
    throw OperatorError(fmt::format("channel '{}' has no time base", info.name));
  }
  if (values.size() != time->size()) {
    throw OperatorError(fmt::format(
        "channel '{}' has {} values but its time base has {} samples; every value needs a time",
        info.name, values.size(), time->size()));
  }
  return ChannelPtr(new Channel(std::move(info), std::move(time), std::move(values)));
}

Eigen::Map<const Eigen::ArrayXd> Channel::array() const noexcept {
  return {values_.data(), static_cast<Eigen::Index>(values_.size())};
}

ChannelPtr Channel::with_info(ChannelInfo info) const {
  return create(std::move(info), time_, values_);
}

}  // namespace mathchan
