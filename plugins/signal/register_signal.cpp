#include "signal/register_signal.hpp"

#include "signal/signal_operators.hpp"

namespace mathchan {

void register_signal(Registry& registry) {
  registry.add(signal::derivative_operator());
  registry.add(signal::savgol_operator());
  registry.add(signal::integral_operator());
  registry.add(signal::unwrap_operator());
  registry.add(signal::lowpass_operator());
  registry.add(signal::highpass_operator());
  registry.add(signal::lfilter_operator());
  registry.add(signal::filtfilt_operator());
  registry.add(signal::resample_operator());
  registry.add(signal::time_shift_operator());
  registry.add(signal::moving_average_operator());
  registry.add(signal::previous_operator());
  registry.add(signal::hold_operator());
  registry.add(signal::latch_operator());
  registry.add(signal::gps_valid_operator());
  registry.add(signal::speed_valid_operator());
  registry.add(signal::gap_valid_operator());
  registry.add(signal::apply_mask_operator());
  registry.add(signal::steady_state_operator());
  registry.add(signal::window_stats_operator());
}

}  // namespace mathchan
