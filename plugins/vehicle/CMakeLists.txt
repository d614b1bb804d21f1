mathchan_plugin_group(vehicle SOURCES
  register_vehicle.cpp
  iso_conventions.cpp
  operator_support.cpp
  segments.cpp
  turn_radius.cpp
  body_point.cpp
  sideslip_estimator.cpp
  sideslip_gps.cpp
  sideslip_sensors.cpp
  local_position.cpp
  circle_fit.cpp
)
target_link_libraries(mathchan_vehicle PUBLIC Eigen3::Eigen PRIVATE mathchan::signal)
