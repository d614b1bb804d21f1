#pragma once

#include "mathchan/registry.hpp"

// One factory per operator (or close family) of the group, each defined in its own source file.
namespace mathchan::signal {

Operator derivative_operator();      // derivative.cpp
Operator savgol_operator();          // savgol.cpp
Operator integral_operator();        // integral.cpp
Operator unwrap_operator();          // unwrap.cpp
Operator lowpass_operator();         // filter_operators.cpp
Operator highpass_operator();        // filter_operators.cpp
Operator lfilter_operator();         // filter_operators.cpp
Operator filtfilt_operator();        // filter_operators.cpp
Operator resample_operator();        // resample.cpp
Operator time_shift_operator();      // resample.cpp
Operator moving_average_operator();  // moving_average.cpp
Operator previous_operator();        // sample_hold.cpp
Operator hold_operator();            // sample_hold.cpp
Operator latch_operator();           // sample_hold.cpp
Operator gps_valid_operator();       // validity_masks.cpp
Operator speed_valid_operator();     // validity_masks.cpp
Operator gap_valid_operator();       // validity_masks.cpp
Operator apply_mask_operator();      // validity_masks.cpp
Operator steady_state_operator();    // steady_state.cpp
Operator window_stats_operator();    // window_stats.cpp

}  // namespace mathchan::signal
