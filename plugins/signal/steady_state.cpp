#include <array>
#include <cmath>
#include <deque>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

constexpr std::array<const char*, 4> kInputs{"a", "b", "c", "d"};

// Running maximum and minimum of a sliding window [i, j] of one channel.
struct Band {
  std::span<const double> x;
  double tolerance = 0.0;
  std::deque<std::size_t> high;  // indices of decreasing values
  std::deque<std::size_t> low;   // indices of increasing values

  [[nodiscard]] bool fits(std::size_t k) const {
    const double top = high.empty() ? x[k] : std::max(x[high.front()], x[k]);
    const double bottom = low.empty() ? x[k] : std::min(x[low.front()], x[k]);
    return top - bottom <= 2.0 * tolerance;
  }
  void push(std::size_t k) {
    while (!high.empty() && x[high.back()] <= x[k]) high.pop_back();
    high.push_back(k);
    while (!low.empty() && x[low.back()] >= x[k]) low.pop_back();
    low.push_back(k);
  }
  void pop(std::size_t k) {
    if (!high.empty() && high.front() == k) high.pop_front();
    if (!low.empty() && low.front() == k) low.pop_front();
  }
  void clear() {
    high.clear();
    low.clear();
  }
};

}  // namespace

Operator steady_state_operator() {
  OperatorInfo info;
  info.name = "steady_state";
  info.group = "signal";
  info.summary = "Mark the spans where up to four channels stay within tolerances for a duration";
  info.details =
      "1 at every sample that lies in a window of at least `duration` seconds in which each given "
      "channel stays within ±tolerance of a common centre (its maximum − minimum ≤ 2·tolerance), "
      "0 elsewhere. A window never spans a NaN in any given channel or a time gap. E.g. speed "
      "±1 km/h and yaw rate ±0.5 °/s for 2 s: the quasi-steady points of ISO 4138.";
  for (std::size_t k = 0; k < kInputs.size(); ++k) {
    info.inputs.push_back(
        {kInputs[k], "",
         k == 0 ? "channel that must be steady" : "another channel that must be steady", k > 0});
  }
  for (const char* name : kInputs) {
    info.params.push_back({fmt::format("tolerance_{}", name), fmt::format("unit of {}", name), 0.0,
                           fmt::format("half-width of the band channel '{}' must stay in "
                                       "(required when '{}' is given)",
                                       name, name)});
  }
  info.params.push_back({"duration", "s", 1.0, "shortest steady window"});
  info.params.push_back(max_gap_param(5.0));
  info.output_unit = "";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& a = *args.inputs.at(0);
            std::vector<Band> bands;
            for (std::size_t k = 0; k < kInputs.size(); ++k) {
              const ChannelPtr& c = args.inputs.at(k);
              if (!c) continue;
              if (k > 0) require_aligned("steady_state", kInputs[k], a, *c);
              const std::string name = fmt::format("tolerance_{}", kInputs[k]);
              const double tolerance = args.params.number(name);
              if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
                throw OperatorError(fmt::format(
                    "operator 'steady_state': set parameter '{}' to the allowed deviation of "
                    "channel '{}' (a positive number in its unit); got {}",
                    name, c->name(), tolerance));
              }
              bands.push_back({c->values(), tolerance, {}, {}});
            }
            const double duration = args.params.number("duration");
            if (!(duration >= 0.0) || !std::isfinite(duration)) {
              throw OperatorError(fmt::format(
                  "operator 'steady_state': parameter 'duration' must be 0 or more seconds, got {}",
                  duration));
            }
            // Valid where every given channel is finite.
            std::vector<double> all(a.size(), 0.0);
            for (std::size_t i = 0; i < a.size(); ++i) {
              bool finite = true;
              for (const Band& band : bands) finite = finite && std::isfinite(band.x[i]);
              all[i] = finite ? 0.0 : std::nan("");
            }
            const auto t = a.time_base()->seconds();
            const auto gap = resolve_max_gap(t, args.params.number("max_gap"), 5.0);
            std::vector<int> cover(a.size() + 1, 0);
            for (const Segment& s : valid_segments(t, all, gap)) {
              for (Band& band : bands) band.clear();
              std::size_t j = s.begin;  // window is [i, j)
              for (std::size_t i = s.begin; i < s.end; ++i) {
                if (j == i) {
                  for (Band& band : bands) band.push(j);
                  ++j;
                }
                while (j < s.end) {
                  bool fits = true;
                  for (const Band& band : bands) fits = fits && band.fits(j);
                  if (!fits) break;
                  for (Band& band : bands) band.push(j);
                  ++j;
                }
                if (t[j - 1] - t[i] >= duration) {
                  ++cover[i];
                  --cover[j];
                }
                for (Band& band : bands) band.pop(i);
              }
            }
            std::vector<double> y(a.size(), 0.0);
            int running = 0;
            for (std::size_t i = 0; i < a.size(); ++i) {
              running += cover[i];
              y[i] = running > 0 ? 1.0 : 0.0;
            }
            return OperatorResult{
                {output_channel(a, "steady_state(" + a.name() + ")", "", std::move(y), false)}, {}};
          }};
}

}  // namespace mathchan::signal
