#include "simulator/ground_truth.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace mathchan::sim {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Column {
  std::string name;
  std::string unit;
  SignConvention convention;
  std::string description;
  std::vector<double> values;
};

}  // namespace

Dataset record_truth(const Motion& motion, const Rig& rig, double steering_ratio,
                     const TimeBasePtr& time, const std::vector<double>& gps_valid) {
  const std::size_t n = time->size();
  std::vector<Column> columns;
  auto add = [&](std::string name, std::string unit, SignConvention convention,
                 std::string description) {
    columns.push_back({std::move(name), std::move(unit), convention, std::move(description),
                       std::vector<double>(n)});
    return columns.size() - 1;
  };
  const auto iso = SignConvention::kIso8855;
  const auto none = SignConvention::kNone;
  const std::size_t yaw = add("yaw", "deg", iso, "yaw angle from East, continuous");
  const std::size_t yaw_rate = add("yaw_rate", "deg/s", iso, "yaw rate");
  const std::size_t yaw_acc = add("yaw_acceleration", "deg/s^2", iso, "yaw acceleration");
  const bool steers = rig.steering;
  const std::size_t steer = steers ? add("steer_angle", "deg", iso, "road-wheel angle") : 0;
  const std::size_t wheel =
      steers ? add("steering_wheel_angle", "deg", iso, "steering-wheel angle") : 0;
  const std::size_t valid = add("gps_valid", "", none, "1 when the GPS had a fix, 0 in a dropout");

  struct PointColumns {
    const BodyPoint* point;
    std::size_t east, north, speed, sideslip, course, icr, radius, ax, ay;
  };
  std::vector<PointColumns> per_point;
  for (const auto& point : rig.points) {
    const std::string& p = point.name;
    PointColumns c{
        &point,
        add("east_" + p, "m", none, "position East of the origin"),
        add("north_" + p, "m", none, "position North of the origin"),
        add("speed_" + p, "m/s", none, "speed over ground"),
        add("sideslip_" + p, "deg", iso, "velocity direction minus yaw"),
        add("course_" + p, "deg", iso, "velocity direction from East, continuous"),
        add("icr_distance_" + p, "m", none, "distance to the instantaneous centre of rotation"),
        add("radius_" + p, "m", iso, "speed / yaw rate, + for a left turn"),
        add("ax_" + p, "m/s^2", iso, "acceleration along body x"),
        add("ay_" + p, "m/s^2", iso, "acceleration along body y, + left")};
    per_point.push_back(c);
  }

  for (std::size_t i = 0; i < n; ++i) {
    const RigidState s = motion.at((*time)[i]);
    columns[yaw].values[i] = s.yaw * kDeg;
    columns[yaw_rate].values[i] = s.r * kDeg;
    columns[yaw_acc].values[i] = s.r_dot * kDeg;
    if (steers) {
      columns[steer].values[i] = s.steer * kDeg;
      columns[wheel].values[i] = s.steer * steering_ratio * kDeg;
    }
    columns[valid].values[i] = i < gps_valid.size() ? gps_valid[i] : 1.0;
    const bool turning = std::abs(s.r) > 1e-12;
    const Eigen::Vector2d icr =
        turning ? Eigen::Vector2d{-s.w / s.r, s.u / s.r} : Eigen::Vector2d{kNaN, kNaN};
    for (const auto& c : per_point) {
      const Eigen::Vector2d& p = c.point->position;
      const Eigen::Vector2d position = s.position_of(p);
      const Eigen::Vector2d v = s.velocity_at(p);
      const Eigen::Vector2d a = s.acceleration_at(p);
      const double speed = v.norm();
      const double sideslip = std::atan2(v.y(), v.x());
      columns[c.east].values[i] = position.x();
      columns[c.north].values[i] = position.y();
      columns[c.speed].values[i] = speed;
      columns[c.sideslip].values[i] = sideslip * kDeg;
      columns[c.course].values[i] = (s.yaw + sideslip) * kDeg;
      columns[c.icr].values[i] = turning ? (p - icr).norm() : kNaN;
      columns[c.radius].values[i] = turning ? speed / s.r : kNaN;
      columns[c.ax].values[i] = a.x();
      columns[c.ay].values[i] = a.y();
    }
  }

  FileMetadata metadata;
  metadata.format = "simulated";
  metadata.producer = "mathchan";
  Dataset truth(std::move(metadata));
  for (auto& column : columns) {
    ChannelInfo info;
    info.name = std::move(column.name);
    info.unit = std::move(column.unit);
    info.convention = column.convention;
    info.description = std::move(column.description);
    truth.add(Channel::create(std::move(info), time, std::move(column.values)));
  }
  return truth;
}

}  // namespace mathchan::sim
