mathchan_plugin_group(signal SOURCES register_signal.cpp derivative.cpp)
