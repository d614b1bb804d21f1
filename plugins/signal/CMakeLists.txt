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
)
