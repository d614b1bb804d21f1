mathchan_plugin_group(signal SOURCES
  register_signal.cpp
  operator_support.cpp
  segments.cpp
  derivative.cpp
  savgol.cpp
  integral.cpp
  unwrap.cpp
  butterworth.cpp
  iir_filter.cpp
  filter_operators.cpp
  resample.cpp
  moving_average.cpp
  sample_hold.cpp
  validity_masks.cpp
  steady_state.cpp
  window_stats.cpp
)
