#include "simulator/sensor_suite.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "mathchan/units.hpp"
#include "simulator/normal_source.hpp"
#include "simulator/vbox_channels.hpp"

namespace mathchan::sim {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kStandardGravity = 9.80665;
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;

double wrap360(double deg) {
  double out = std::fmod(deg, 360.0);
  if (out < 0.0) out += 360.0;
  return out >= 360.0 ? 0.0 : out;
}

double wrap180(double deg) {
  const double out = wrap360(deg + 180.0) - 180.0;
  return out;
}

/// Compass heading (deg clockwise from North) of an ISO angle (rad anticlockwise from East).
double compass_of(double iso_rad) { return wrap360(90.0 - iso_rad * kDeg); }

/// Local tangent plane at the origin: metres East/North to degrees.
struct Geodesy {
  double lat0;
  double lon0;
  double metres_per_deg_lat;
  double metres_per_deg_lon;

  Geodesy(double lat, double lon) : lat0(lat), lon0(lon) {
    const double e2 = kWgs84F * (2.0 - kWgs84F);
    const double s = std::sin(lat / kDeg);
    const double w = 1.0 - e2 * s * s;
    const double meridian = kWgs84A * (1.0 - e2) / (w * std::sqrt(w));
    const double prime = kWgs84A / std::sqrt(w);
    metres_per_deg_lat = meridian / kDeg;
    metres_per_deg_lon = prime * std::cos(lat / kDeg) / kDeg;
  }
};

std::vector<bool> dropout_mask(const TimeBase& time, const SensorSuite& sensors) {
  std::vector<bool> lost(time.size(), false);
  const auto count = static_cast<int>(std::lround(sensors.gps_dropouts));
  if (count <= 0 || sensors.gps_dropout_duration <= 0.0 || time.size() < 2) return lost;
  NormalSource random(sensors.seed, "gps_dropouts");
  const double begin = time.front() + 1.0;
  const double end = time.back() - 1.0 - sensors.gps_dropout_duration;
  for (int k = 0; k < count; ++k) {
    const double start = end > begin ? begin + random.uniform() * (end - begin) : time.front();
    const double stop = start + sensors.gps_dropout_duration;
    for (std::size_t i = time.lower_index(start); i < time.size() && time[i] < stop; ++i) {
      lost[i] = true;
    }
  }
  return lost;
}

ChannelPtr make_channel(const VboxChannel& spec, const TimeBasePtr& time,
                        std::vector<double> values) {
  ChannelInfo info;
  info.name = std::string(spec.name);
  info.unit = std::string(spec.unit);
  info.original_name = std::string(spec.column);
  info.convention = spec.convention;
  info.attributes["long_name"] = std::string(spec.header);
  if (!spec.role.empty()) info.attributes["role"] = std::string(spec.role);
  if (spec.standard) info.attributes.emplace("standard", std::string(1, '1'));
  return Channel::create(std::move(info), time, std::move(values));
}

/// The converted channels the log reader adds for the standard ones (degrees, m/s, the
/// satellite count and flags), marked as derived so a writer leaves them out.
ChannelPtr derived_channel(const char* name, const char* unit, const char* description,
                           const ChannelPtr& input, std::vector<double> values) {
  ChannelInfo info;
  info.name = name;
  info.unit = unit;
  info.description = description;
  info.attributes["derived"] = "standard";
  info.attributes["inputs"] = input->name();
  return Channel::create(std::move(info), input->time_base(), std::move(values));
}

void add_derived_channels(Dataset& log) {
  const ChannelPtr sats = log.at(kSats.name);
  const ChannelPtr lat = log.at(kLatitude.name);
  const ChannelPtr lon = log.at(kLongitude.name);
  const ChannelPtr speed = log.at(kVelocity.name);
  const std::size_t n = sats->size();
  const UnitConversion to_mps = unit_conversion(kVelocity.unit, "m/s");
  std::vector<double> count(n), brake(n), dgps(n), lat_deg(n), lon_deg(n), mps(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto bits = static_cast<unsigned>((*sats)[i]);
    count[i] = static_cast<double>(bits & 0x1Fu);
    brake[i] = static_cast<double>((bits >> 6U) & 1U);
    dgps[i] = static_cast<double>((bits >> 7U) & 1U);
    // The same arithmetic as the reader, so both give the same bits.
    lat_deg[i] = (*lat)[i] * (1.0 / 60.0);
    lon_deg[i] = (*lon)[i] * -(1.0 / 60.0);
    mps[i] = to_mps.apply((*speed)[i]);
  }
  log.add(
      derived_channel("sats_count", "count", "satellites used in the fix", sats, std::move(count)));
  log.add(derived_channel("brake_trigger", "",
                          "1 while the brake trigger input is active (sats +64)", sats,
                          std::move(brake)));
  log.add(derived_channel("dgps", "", "1 while the fix is differential (sats +128)", sats,
                          std::move(dgps)));
  log.add(derived_channel("latitude_deg", "deg", "latitude in degrees, North positive", lat,
                          std::move(lat_deg)));
  log.add(derived_channel("longitude_deg", "deg", "longitude in degrees, East positive", lon,
                          std::move(lon_deg)));
  log.add(derived_channel("speed_mps", "m/s", "speed over ground in m/s", speed, std::move(mps)));
}

/// VBOX time channel: UTC time of day as the number HHMMSS.SSS, parsed from its text so it has
/// the same bits as a reader's.
std::vector<double> time_of_day(const TimeBase& time) {
  const double utc = time.utc_start().value_or(0.0);
  std::vector<double> out(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) {
    const auto ms = static_cast<long long>(std::llround((utc + time[i]) * 1000.0)) % 86'400'000LL;
    const long long s = ms / 1000;
    const std::string text =
        fmt::format("{:02}{:02}{:02}.{:03}", s / 3600, (s / 60) % 60, s % 60, ms % 1000);
    std::from_chars(text.data(), text.data() + text.size(), out[i]);
  }
  return out;
}

}  // namespace

Dataset record_log(const Motion& motion, const Rig& rig, const SensorSuite& sensors,
                   double steering_ratio, const TimeBasePtr& time, std::vector<double>& gps_valid) {
  const std::size_t n = time->size();
  const Geodesy geodesy(sensors.latitude, sensors.longitude);
  const Eigen::Vector2d& antenna = rig.at(rig.antenna);
  const Eigen::Vector2d& imu = rig.at(rig.imu);
  const std::vector<bool> lost = dropout_mask(*time, sensors);

  NormalSource gps_noise(sensors.seed, "gps");
  NormalSource dual_noise(sensors.seed, "dual_antenna");
  NormalSource yaw_noise(sensors.seed, "imu_yaw_rate");
  NormalSource accel_noise(sensors.seed, "imu_accel");
  NormalSource optical_noise(sensors.seed, "optical");
  NormalSource steering_noise(sensors.seed, "steering");
  NormalSource validation_noise(sensors.seed, "validation_antenna");

  std::vector<double> sats(n), lat(n), lon(n), speed(n), heading(n), height(n), vert(n);
  std::vector<double> true_head(n), slip(n), yaw_rate(n), x_accel(n), y_accel(n);
  std::vector<double> v_l(n), v_q(n), validation(n), steering(n);
  gps_valid.assign(n, 1.0);

  double last_lat = 0.0;
  double last_lon = 0.0;
  double last_height = sensors.height;
  double last_heading = 0.0;
  double last_true_head = 0.0;
  bool have_fix = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = (*time)[i];
    const RigidState now = motion.at(t);
    const RigidState gps = motion.at(std::max(t - sensors.gps_latency, motion.t_begin()));

    const Eigen::Vector2d position = gps.position_of(antenna);
    const Eigen::Vector2d velocity = gps.to_earth(gps.velocity_at(antenna));
    const double east = position.x() + gps_noise.normal(sensors.gps_position_noise);
    const double north = position.y() + gps_noise.normal(sensors.gps_position_noise);
    const double v_east = velocity.x() + gps_noise.normal(sensors.gps_velocity_noise);
    const double v_north = velocity.y() + gps_noise.normal(sensors.gps_velocity_noise);
    const double h = sensors.height + gps_noise.normal(sensors.gps_height_noise);
    const double v_up = gps_noise.normal(sensors.gps_velocity_noise);
    const double course = compass_of(std::atan2(v_north, v_east));
    const double body_heading =
        wrap360(compass_of(gps.yaw) + dual_noise.normal(sensors.dual_heading_noise));

    if (lost[i] && have_fix) {
      gps_valid[i] = 0.0;
      sats[i] = 0.0;
      lat[i] = last_lat;
      lon[i] = last_lon;
      height[i] = last_height;
      speed[i] = 0.0;
      vert[i] = 0.0;
      heading[i] = last_heading;
      true_head[i] = last_true_head;
      slip[i] = 0.0;
    } else {
      have_fix = true;
      sats[i] = sensors.satellites;
      const double lat_deg = geodesy.lat0 + north / geodesy.metres_per_deg_lat;
      const double lon_deg = geodesy.lon0 + east / geodesy.metres_per_deg_lon;
      lat[i] = last_lat = lat_deg * 60.0;
      lon[i] = last_lon = -lon_deg * 60.0;
      height[i] = last_height = h;
      speed[i] = std::hypot(v_east, v_north) * 3.6;
      vert[i] = v_up * 3.6;
      heading[i] = last_heading = course;
      true_head[i] = last_true_head = body_heading;
      slip[i] = wrap180(body_heading - course);
    }

    const double r_deg = now.r * kDeg;
    yaw_rate[i] = -(1.0 + sensors.imu_yaw_scale_error) * r_deg + sensors.imu_yaw_bias +
                  yaw_noise.normal(sensors.imu_yaw_noise);
    const Eigen::Vector2d accel = now.acceleration_at(imu) / kStandardGravity;
    x_accel[i] = accel.x() + sensors.imu_accel_bias + accel_noise.normal(sensors.imu_accel_noise);
    y_accel[i] = accel.y() + sensors.imu_accel_bias + accel_noise.normal(sensors.imu_accel_noise);
    if (!rig.optical.empty()) {
      const Eigen::Vector2d v = now.velocity_at(rig.at(rig.optical)) * 3.6;
      v_l[i] = v.x() + optical_noise.normal(sensors.optical_noise);
      v_q[i] = v.y() + optical_noise.normal(sensors.optical_noise);
    }
    if (!rig.validation_antenna.empty()) {
      const Eigen::Vector2d v = gps.velocity_at(rig.at(rig.validation_antenna));
      const double ve = v.x() + validation_noise.normal(sensors.gps_velocity_noise);
      const double vn = v.y() + validation_noise.normal(sensors.gps_velocity_noise);
      validation[i] = lost[i] ? 0.0 : std::hypot(ve, vn) * 3.6;
    }
    if (rig.steering) {
      steering[i] =
          now.steer * steering_ratio * kDeg + steering_noise.normal(sensors.steering_noise);
    }
  }

  FileMetadata metadata;
  metadata.format = "vbo";
  metadata.producer = "vbox";
  Dataset log(std::move(metadata));
  ChannelPtr clock = make_channel(kTime, time, time_of_day(*time));
  ChannelInfo clock_info = clock->info();
  clock_info.attributes.insert_or_assign("decimals", std::string(1, '3'));
  log.add(clock->with_info(std::move(clock_info)));
  log.add(make_channel(kSats, time, std::move(sats)));
  log.add(make_channel(kLatitude, time, std::move(lat)));
  log.add(make_channel(kLongitude, time, std::move(lon)));
  log.add(make_channel(kVelocity, time, std::move(speed)));
  log.add(make_channel(kHeading, time, std::move(heading)));
  log.add(make_channel(kHeight, time, std::move(height)));
  log.add(make_channel(kVerticalVelocity, time, std::move(vert)));
  log.add(make_channel(kYawRate, time, std::move(yaw_rate)));
  log.add(make_channel(kXAccel, time, std::move(x_accel)));
  log.add(make_channel(kYAccel, time, std::move(y_accel)));
  if (rig.dual_antenna) {
    log.add(make_channel(kTrueHead, time, std::move(true_head)));
    log.add(make_channel(kSlipAngle, time, std::move(slip)));
  }
  if (!rig.optical.empty()) {
    log.add(make_channel(kOpticalLongitudinal, time, std::move(v_l)));
    log.add(make_channel(kOpticalLateral, time, std::move(v_q)));
  }
  if (!rig.validation_antenna.empty()) {
    log.add(make_channel(kValidationVelocity, time, std::move(validation)));
  }
  if (rig.steering) log.add(make_channel(kSteeringAngle, time, std::move(steering)));
  add_derived_channels(log);
  return log;
}

}  // namespace mathchan::sim
