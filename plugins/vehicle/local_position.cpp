#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/vehicle_operators.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);

struct Ecef {
  double x, y, z;
};

Ecef to_ecef(double latitude, double longitude, double height) {
  const double s = std::sin(latitude);
  const double c = std::cos(latitude);
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * s * s);
  return {(n + height) * c * std::cos(longitude), (n + height) * c * std::sin(longitude),
          (n * (1.0 - kWgs84E2) + height) * s};
}

struct LocalTrack {
  std::vector<double> east;
  std::vector<double> north;
  double origin_latitude;
  double origin_longitude;
};

LocalTrack to_local(std::string_view op, const OperatorArgs& args) {
  const Channel& lat = *args.inputs.at(0);
  const Channel& lon = *args.inputs.at(1);
  const ChannelPtr& height = args.inputs.at(2);
  const std::string& positive = args.params.text("longitude_positive");
  if (positive != "east" && positive != "west") {
    throw OperatorError(fmt::format(
        "operator '{}': parameter 'longitude_positive' must be 'east' or 'west', got '{}'", op,
        positive));
  }
  const double lon_sign = positive == "east" ? 1.0 : -1.0;
  double lat0 = args.params.number("origin_latitude");
  double lon0 = args.params.number("origin_longitude");
  if (std::isnan(lat0) != std::isnan(lon0)) {
    throw OperatorError(fmt::format(
        "operator '{}': give both 'origin_latitude' and 'origin_longitude' or neither (neither "
        "= the first valid sample)",
        op));
  }
  lon0 *= lon_sign;
  const std::size_t n = lat.size();
  auto height_at = [&](std::size_t i) {
    return height && std::isfinite((*height)[i]) ? (*height)[i] : 0.0;
  };
  double h0 = 0.0;
  if (std::isnan(lat0)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(lat[i]) && std::isfinite(lon[i])) {
        lat0 = lat[i];
        lon0 = lon_sign * lon[i];
        h0 = height_at(i);
        break;
      }
    }
  }
  LocalTrack track{std::vector<double>(n, kNaN), std::vector<double>(n, kNaN), lat0, lon0};
  if (std::isnan(lat0)) return track;
  if (std::abs(lat0) > 90.0) {
    throw OperatorError(fmt::format(
        "operator '{}': origin latitude {}° is outside ±90°; is the latitude in degrees (a VBOX "
        "'lat' column is in minutes: divide by 60)?",
        op, lat0));
  }
  const double phi0 = lat0 * kDegToRad;
  const double lambda0 = lon0 * kDegToRad;
  const Ecef origin = to_ecef(phi0, lambda0, h0);
  const double sp = std::sin(phi0), cp = std::cos(phi0);
  const double sl = std::sin(lambda0), cl = std::cos(lambda0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(lat[i]) || !std::isfinite(lon[i])) continue;
    const Ecef p = to_ecef(lat[i] * kDegToRad, lon_sign * lon[i] * kDegToRad, height_at(i));
    const double dx = p.x - origin.x, dy = p.y - origin.y, dz = p.z - origin.z;
    track.east[i] = -sl * dx + cl * dy;
    track.north[i] = -sp * cl * dx - sp * sl * dy + cp * dz;
  }
  return track;
}

OperatorInfo position_info(std::string name, std::string summary, std::string output) {
  OperatorInfo info = vehicle_info(std::move(name), std::move(summary), "m");
  info.details = cat(
      {"Latitude/longitude (WGS84, degrees) to metres in the local tangent plane at the origin: "
       "geodetic → Earth-centred → east/north/up, exact on the ellipsoid (no flat-Earth scale "
       "error; over a few kilometres the plane departs from the ground by centimetres only). The "
       "origin is `origin_latitude`/`origin_longitude`, or the first sample where both inputs "
       "are present. VBOX files store `long` positive **West** and in minutes: the log reader "
       "turns minutes into degrees; if the longitude is still West-positive pass "
       "`longitude_positive` = `west`. The optional `height` input (m above the ellipsoid) only "
       "matters for tracks with large height changes. NaN where an input is NaN.",
       output});
  info.inputs = {
      {"latitude", "deg", "latitude, positive North", false},
      {"longitude", "deg", "longitude (positive East unless `longitude_positive`)", false},
      {"height", "m", "height above the ellipsoid; absent = 0", true}};
  info.params = {{"origin_latitude", "deg", kNaN, "latitude of the origin; NaN = first sample"},
                 {"origin_longitude", "deg", kNaN,
                  "longitude of the origin, counted like the input; NaN = first sample"},
                 {"longitude_positive", "", std::string("east"),
                  "`east` or `west`: which way the longitude input counts"}};
  return info;
}

std::map<std::string, ScalarValue> origin_values(const LocalTrack& track) {
  return {{"origin_latitude", {track.origin_latitude, "deg"}},
          {"origin_longitude", {track.origin_longitude, "deg"}}};
}

}  // namespace

Operator local_position_operator() {
  return {position_info("local_position",
                        "Convert latitude and longitude to local east and "
                        "north metres",
                        "\n\nOutputs two channels, east then north (m); values "
                        "`origin_latitude`, `origin_longitude` (deg, East positive)."),
          [](const OperatorArgs& args) {
            constexpr std::string_view kName = "local_position";
            const TimeBasePtr& time = common_time_base(kName, args);
            LocalTrack track = to_local(kName, args);
            OperatorResult out;
            out.channels = {make_channel("local_east", "m", SignConvention::kNone, time,
                                         std::move(track.east), "metres east of the origin"),
                            make_channel("local_north", "m", SignConvention::kNone, time,
                                         std::move(track.north), "metres north of the origin")};
            out.values = origin_values(track);
            return out;
          }};
}

Operator local_east_operator() {
  return {position_info("local_east", "Convert latitude and longitude to local east metres",
                        "\n\nOutputs the east coordinate (m); `local_north` gives the other "
                        "one, `local_position` both."),
          [](const OperatorArgs& args) {
            constexpr std::string_view kName = "local_east";
            const TimeBasePtr& time = common_time_base(kName, args);
            LocalTrack track = to_local(kName, args);
            return OperatorResult{
                {make_channel(output_name(kName, args), "m", SignConvention::kNone, time,
                              std::move(track.east), "metres east of the origin")},
                origin_values(track)};
          }};
}

Operator local_north_operator() {
  return {position_info("local_north", "Convert latitude and longitude to local north metres",
                        "\n\nOutputs the north coordinate (m); `local_east` gives the other "
                        "one, `local_position` both."),
          [](const OperatorArgs& args) {
            constexpr std::string_view kName = "local_north";
            const TimeBasePtr& time = common_time_base(kName, args);
            LocalTrack track = to_local(kName, args);
            return OperatorResult{
                {make_channel(output_name(kName, args), "m", SignConvention::kNone, time,
                              std::move(track.north), "metres north of the origin")},
                origin_values(track)};
          }};
}

}  // namespace mathchan::vehicle
