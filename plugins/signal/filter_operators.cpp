#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

// Padding of filtfilt: scipy's 3·max(len(a), len(b)) or MATLAB's 3·(max(len(a), len(b)) − 1).
std::size_t padding_length(const std::string& padding, const FilterCoefficients& f) {
  const std::size_t taps = std::max(f.a.size(), f.b.size());
  return padding == "matlab" ? 3 * (taps - 1) : 3 * taps;
}

// Runs `f` over one segment: zero-phase (filtfilt) or causal (lfilter, zero or steady-state
// initial state). A segment not longer than the padding is left as it is (NaN).
void filter_segment(std::span<const double> xs, std::span<double> ys, const FilterCoefficients& f,
                    bool zero_phase, std::size_t padlen, bool steady_start) {
  if (zero_phase) {
    if (xs.size() > padlen) filtfilt(f, xs, padlen, ys);
    return;
  }
  std::vector<double> state = steady_start ? lfilter_zi(f) : std::vector<double>{};
  for (double& z : state) z *= xs.front();
  lfilter(f, xs, state, ys);
}

// Sample rate of a segment, checking that it is evenly sampled.
double segment_rate(std::string_view op, const Channel& x, const Segment& s) {
  const auto t = x.time_base()->seconds();
  if (s.size() < 2) return 0.0;
  const double mean = (t[s.end - 1] - t[s.begin]) / static_cast<double>(s.size() - 1);
  for (std::size_t i = s.begin + 1; i < s.end; ++i) {
    const double step = t[i] - t[i - 1];
    if (std::abs(step - mean) > 0.5 * mean) {
      throw OperatorError(fmt::format(
          "operator '{}': channel '{}' is not evenly sampled between {} s and {} s (step {} s, "
          "mean {} s); bring it onto an even time base with 'resample' first, or lower "
          "'max_gap' to split it there",
          op, x.name(), t[i - 1], t[i], step, mean));
    }
  }
  return 1.0 / mean;
}

std::vector<double> parse_numbers(std::string_view op, std::string_view name,
                                  const std::string& text) {
  std::vector<double> out;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    if (*p == ' ' || *p == ',' || *p == ';' || *p == '\t' || *p == '[' || *p == ']') {
      ++p;
      continue;
    }
    if (*p == '+') ++p;
    double value = 0.0;
    const auto [next, ec] = std::from_chars(p, end, value);
    if (ec != std::errc()) {
      throw OperatorError(fmt::format(
          "operator '{}': parameter '{}' must be a list of numbers like '0.2, 0.4, 0.2'; cannot "
          "read '{}' at column {}",
          op, name, text, p - text.data() + 1));
    }
    out.push_back(value);
    p = next;
  }
  if (out.empty()) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter '{}' needs at least one coefficient, e.g. '0.2, 0.4, 0.2'", op,
        name));
  }
  return out;
}

ParamSpec padding_param() {
  return {"padding", "", std::string("scipy"),
          "zero-phase end padding: 'scipy' (3·max(len a, len b) samples, odd extension) or "
          "'matlab' (3·(n − 1))"};
}

ParamSpec initial_state_param() {
  return {"initial_state", "", std::string("zero"),
          "causal filter start: 'zero' (scipy lfilter) or 'steady' (lfilter_zi times the first "
          "sample, no start transient)"};
}

Operator butterworth_operator(const std::string& name, FilterType type) {
  const bool low = type == FilterType::kLowpass;
  OperatorInfo info;
  info.name = name;
  info.group = "signal";
  info.summary = low ? "Remove frequencies above a cutoff with a Butterworth low-pass filter"
                     : "Remove frequencies below a cutoff with a Butterworth high-pass filter";
  info.details = fmt::format(
      "Butterworth design as scipy.signal.butter(order, cutoff/(fs/2), '{}'): analog prototype, "
      "pre-warped bilinear transform; fs is each segment's own mean sample rate. "
      "`zero_phase=1` runs it forward and backward (scipy filtfilt with odd padding; the "
      "magnitude is squared, so the cutoff is at −6 dB and the −3 dB point moves into the pass "
      "band), "
      "`zero_phase=0` once forward (scipy lfilter, −3 dB at the cutoff, with delay). Each "
      "segment (finite samples without a time gap) is filtered on its own; a segment not longer "
      "than the padding stays NaN. The channel must be evenly sampled within a segment.",
      low ? "lowpass" : "highpass");
  info.inputs = {{"x", "", "evenly sampled channel to filter", false}};
  info.params = {{"cutoff", "Hz", 0.0, "cutoff (−3 dB of one pass) frequency; required"},
                 {"order", "", 4.0, "filter order (1 to 20)"},
                 {"zero_phase", "", 1.0, "1 = forward-backward (filtfilt), 0 = causal (lfilter)"},
                 padding_param(),
                 initial_state_param(),
                 max_gap_param(1.5)};
  info.output_unit = "=input";
  return {std::move(info), [name, type](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const double cutoff = args.params.number("cutoff");
            const int order = integer_param(name, args.params, "order", 1, 20);
            const bool zero_phase = flag_param(name, args.params, "zero_phase");
            const auto& padding = choice_param(name, args.params, "padding", {"scipy", "matlab"});
            const bool steady =
                choice_param(name, args.params, "initial_state", {"zero", "steady"}) == "steady";
            if (!(cutoff > 0.0) || !std::isfinite(cutoff)) {
              throw OperatorError(fmt::format(
                  "operator '{}': set parameter 'cutoff' to the cutoff frequency in Hz (above 0); "
                  "got {}",
                  name, cutoff));
            }
            const auto segments = channel_segments(x, args.params, 1.5);
            std::vector<double> y = nan_values(x.size());
            for (const Segment& s : segments) {
              const double fs = segment_rate(name, x, s);
              if (s.size() < 2) continue;
              if (!(cutoff < 0.5 * fs)) {
                throw OperatorError(fmt::format(
                    "operator '{}': cutoff {} Hz of channel '{}' must be below the Nyquist "
                    "frequency {} Hz (half the sample rate)",
                    name, cutoff, x.name(), 0.5 * fs));
              }
              const FilterCoefficients f = butter(order, cutoff / (0.5 * fs), type);
              filter_segment(x.values().subspan(s.begin, s.size()),
                             std::span<double>(y).subspan(s.begin, s.size()), f, zero_phase,
                             padding_length(padding, f), steady);
            }
            return OperatorResult{
                {output_channel(x, name + "(" + x.name() + ")", x.unit(), std::move(y), true)}, {}};
          }};
}

Operator coefficient_filter_operator(bool zero_phase) {
  const std::string name = zero_phase ? "filtfilt" : "lfilter";
  OperatorInfo info;
  info.name = name;
  info.group = "signal";
  info.summary = zero_phase
                     ? "Filter a channel forward and backward with given coefficients (zero phase)"
                     : "Filter a channel causally with given coefficients";
  info.details = zero_phase
                     ? "scipy.signal.filtfilt(b, a, x): odd extension of `padding` length at each "
                       "end, initial state lfilter_zi times the first sample, forward pass, "
                       "backward pass, padding removed. Each segment on its own; a segment not "
                       "longer than the padding stays NaN."
                     : "scipy.signal.lfilter(b, a, x), direct form II transposed, on each "
                       "segment on its own from a zero (or steady-state) initial state.";
  info.inputs = {{"x", "", "channel to filter", false}};
  info.params = {
      {"b", "", std::string(""), "numerator coefficients, e.g. '0.2, 0.4, 0.2'; required"},
      {"a", "", std::string("1"), "denominator coefficients, a[0] first"}};
  info.params.push_back(zero_phase ? padding_param() : initial_state_param());
  info.params.push_back(max_gap_param(1.5));
  info.output_unit = "=input";
  return {std::move(info), [name, zero_phase](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            FilterCoefficients f{parse_numbers(name, "b", args.params.text("b")),
                                 parse_numbers(name, "a", args.params.text("a"))};
            if (f.a[0] == 0.0) {
              throw OperatorError(fmt::format(
                  "operator '{}': the first coefficient of parameter 'a' must not be 0", name));
            }
            const std::string padding =
                zero_phase ? choice_param(name, args.params, "padding", {"scipy", "matlab"})
                           : std::string("scipy");
            const bool steady = !zero_phase && choice_param(name, args.params, "initial_state",
                                                            {"zero", "steady"}) == "steady";
            std::vector<double> y = nan_values(x.size());
            for (const Segment& s : channel_segments(x, args.params, 1.5)) {
              filter_segment(x.values().subspan(s.begin, s.size()),
                             std::span<double>(y).subspan(s.begin, s.size()), f, zero_phase,
                             padding_length(padding, f), steady);
            }
            return OperatorResult{
                {output_channel(x, name + "(" + x.name() + ")", x.unit(), std::move(y), true)}, {}};
          }};
}

}  // namespace

Operator lowpass_operator() { return butterworth_operator("lowpass", FilterType::kLowpass); }
Operator highpass_operator() { return butterworth_operator("highpass", FilterType::kHighpass); }
Operator lfilter_operator() { return coefficient_filter_operator(false); }
Operator filtfilt_operator() { return coefficient_filter_operator(true); }

}  // namespace mathchan::signal
