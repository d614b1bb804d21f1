#pragma once

#include "mathchan/registry.hpp"

// One factory per operator (or close family) of the group, each defined in its own source file.
namespace mathchan::signal {

Operator derivative_operator();  // derivative.cpp
Operator savgol_operator();      // savgol.cpp
Operator integral_operator();    // integral.cpp
Operator unwrap_operator();      // unwrap.cpp
Operator lowpass_operator();     // filter_operators.cpp
Operator highpass_operator();    // filter_operators.cpp
Operator lfilter_operator();     // filter_operators.cpp
Operator filtfilt_operator();    // filter_operators.cpp
Operator resample_operator();    // resample.cpp
Operator time_shift_operator();  // resample.cpp

}  // namespace mathchan::signal
