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
}

}  // namespace mathchan
