#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mathchan/export.hpp"
#include "mathchan/time_base.hpp"

namespace mathchan {

/// Sign convention of an angle, angular rate or acceleration as the producer wrote it.
/// Operators read it to convert once, at the edge, into ISO 8855 (x forward, y left, z up,
/// yaw positive anticlockwise seen from above).
enum class SignConvention {
  kNone,               ///< not a directional quantity, or unknown
  kIso8855,            ///< anticlockwise / left positive
  kCompass,            ///< heading in degrees clockwise from North
  kClockwisePositive,  ///< yaw angle or rate positive for a right turn
  kRightPositive,      ///< lateral quantity positive to the right
};

/// "iso8855", "compass", "clockwise", "right-positive" or "none".
[[nodiscard]] MATHCHAN_API std::string_view to_string(SignConvention convention) noexcept;
/// Inverse of to_string; throws UsageError listing the valid names.
[[nodiscard]] MATHCHAN_API SignConvention sign_convention_from_string(std::string_view text);

/// Everything about a channel except its samples.
struct ChannelInfo {
  std::string name;           ///< identifier used in expressions, Lua and the CLI
  std::string unit;           ///< e.g. "km/h", "deg/s"; empty when unitless or unknown
  std::string original_name;  ///< name as written in the source file, when it differs
  SignConvention convention = SignConvention::kNone;
  std::string description;
  /// Free-form metadata: provenance ("definition", "inputs", "source"), producer hints, ...
  std::map<std::string, std::string> attributes;
};

class Channel;
using ChannelPtr = std::shared_ptr<const Channel>;

/// A named, unit-carrying sequence of samples on a shared time base. NaN marks a missing sample
/// and is never dropped. Immutable once created.
class MATHCHAN_API Channel {
 public:
  /// The one checked constructor: throws OperatorError when `values.size()` differs from the
  /// time base's size, the time base is null or the name is empty.
  [[nodiscard]] static ChannelPtr create(ChannelInfo info, TimeBasePtr time,
                                         std::vector<double> values);

  [[nodiscard]] const ChannelInfo& info() const noexcept { return info_; }
  [[nodiscard]] const std::string& name() const noexcept { return info_.name; }
  [[nodiscard]] const std::string& unit() const noexcept { return info_.unit; }
  [[nodiscard]] SignConvention convention() const noexcept { return info_.convention; }
  [[nodiscard]] const TimeBasePtr& time_base() const noexcept { return time_; }
  [[nodiscard]] std::span<const double> values() const noexcept { return values_; }
  [[nodiscard]] std::size_t size() const noexcept { return values_.size(); }
  [[nodiscard]] double operator[](std::size_t i) const noexcept { return values_[i]; }
  /// Zero-copy view for vector maths.
  [[nodiscard]] Eigen::Map<const Eigen::ArrayXd> array() const noexcept;

  /// True when both channels share the same time-base object.
  [[nodiscard]] bool aligned_with(const Channel& other) const noexcept {
    return time_ == other.time_;
  }

  /// Same samples and time base under other metadata.
  [[nodiscard]] ChannelPtr with_info(ChannelInfo info) const;

 private:
  Channel(ChannelInfo info, TimeBasePtr time, std::vector<double> values);
  ChannelInfo info_;
  TimeBasePtr time_;
  std::vector<double> values_;
};

}  // namespace mathchan
