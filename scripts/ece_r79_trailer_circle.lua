-- UN R79 6.3.2: growth of the trailer's rear outer edge circle from 5 km/h to 25 km/h.
--
-- Towing vehicle and trailer drive a steady 25 m circle, first at 5 km/h, then at 25 +- 1 km/h.
-- The circle of the trailer's rearmost outer edge may grow by at most max_growth (0.7 m):
-- R25 - R5 <= 0.7 m. (Wording to verify against the regulation; the limit is a parameter.)
--
-- Inputs: one log with both speed phases, or two logs (one per phase). Two ways to measure the
-- edge, chosen with method:
--   edge_antenna (route a): a GPS antenna at the rearmost outer edge (with an IMU for the steady
--     detection): velocity, heading, YawRate and the position (latitude_deg, longitude_deg, which
--     the VBOX reader derives from lat/long). R is the radius of a circle fitted to the
--     antenna's track over each steady part (circle_fit on local_position), cross-checked with
--     V/r: the mean antenna speed over the slope of its unwrapped GPS course (free of gyro
--     bias). Check: |R_fit - V/r| <= max_cross_check at each speed.
--   trailer_imu (route b, the default): a GPS/IMU on the trailer with dual antenna: velocity,
--     heading, YawRate, True_Head and Slip_Angle. Over each steady part the radius at the antenna
--     V/r (V the mean speed, r the slope of the unwrapped True_Head, free of gyro bias) is
--     translated to the edge by the registry's radius_at_point (the exact rigid-body vector form,
--     with the mean Slip_Angle). The edge is corner_back metres behind the antenna and half_width
--     to the outer side, chosen from the turn direction, or given explicitly with corner_dx,
--     corner_dy (forward, left of the antenna).
-- Steady parts are found automatically (speed band, steady speed and yaw rate) in either turn
-- direction, cut by trim at both ends (where a speed change begins inside the steadiness band)
-- and trimmed to whole laps when at least one lap was driven. The speed band applies
-- to the antenna speed (trailer_imu) or, with edge_antenna, to |yaw rate| x circle_radius, the
-- speed on the 25 m circle (the edge runs outside it, 3-6 % faster).
--
-- Values: R5, R25 (m, radius of the edge's circle at each speed), delta_R = R25 - R5 (m); with
-- edge_antenna also R5_speed_yaw, R25_speed_yaw (m, V/r).
-- Checks: delta_R <= max_growth; with edge_antenna the two cross-checks.

local p = mathchan.params{
  {name = "method", default = "trailer_imu",
   description = "edge_antenna (an antenna at the edge: circle fit) or trailer_imu (translate)"},
  {name = "max_growth", default = 0.7, unit = "m",
   description = "largest allowed growth R25 - R5 (UN R79 6.3.2)"},
  {name = "low_speed", default = 5, unit = "km/h", description = "speed of the first circle"},
  {name = "low_tolerance", default = 1, unit = "km/h",
   description = "allowed deviation from low_speed"},
  {name = "high_speed", default = 25, unit = "km/h", description = "speed of the second circle"},
  {name = "high_tolerance", default = 1, unit = "km/h",
   description = "allowed deviation from high_speed (25 +- 1 km/h)"},
  {name = "corner_back", default = 1.5, unit = "m",
   description = "rear outer edge behind the antenna"},
  {name = "half_width", default = 1.25, unit = "m",
   description = "rear outer edge beside the antenna's centreline, to the outer side"},
  {name = "corner_dx", type = "number", unit = "m",
   description = "explicit edge position forward of the antenna (overrides corner_back)"},
  {name = "corner_dy", type = "number", unit = "m",
   description = "explicit edge position left of the antenna (overrides half_width)"},
  {name = "speed_steadiness", default = 0.2, unit = "km/h",
   description = "speed (smoothed over speed_smoothing) must stay within +- this in a steady part"},
  {name = "speed_smoothing", default = 1, unit = "s",
   description = "length of the centred moving average of the speed for the steadiness test"},
  {name = "trim", default = 2, unit = "s",
   description = "cut from both ends of a steady part (the start of a speed change)"},
  {name = "yaw_steadiness", default = 0.5, unit = "deg/s",
   description = "yaw rate must stay within +- this in a steady part"},
  {name = "min_duration", default = 5, unit = "s", description = "shortest steady part used"},
  {name = "circle_radius", default = 25, unit = "m",
   description = "edge_antenna: radius of the test circle; the phase speed is |yaw rate| x this"},
  {name = "max_cross_check", default = 0.1, unit = "m",
   description = "edge_antenna: largest allowed |circle fit - V/r| at each speed"},
  {name = "latitude_channel", default = "latitude_deg",
   description = "edge_antenna: latitude channel (deg, North positive)"},
  {name = "longitude_channel", default = "longitude_deg",
   description = "edge_antenna: longitude channel (deg, East positive)"},
}

if #mathchan.inputs == 0 then
  error("give one log with both speed phases or two logs, e.g. 'mathchan run " ..
        mathchan.script .. " run.vbo'")
end
if #mathchan.inputs > 2 then
  error(#mathchan.inputs .. " logs are one test here, which takes one log with both speed " ..
        "phases or two logs (one per phase); to check each log on its own add --each")
end

local logs = {}
for i = 1, #mathchan.inputs do logs[i] = mathchan.open(i) end

local edge_antenna = p.method == "edge_antenna"
if not edge_antenna and p.method ~= "trailer_imu" then
  error("method must be edge_antenna or trailer_imu, got '" .. p.method .. "'")
end
local needed = edge_antenna and
    {"velocity", "heading", "YawRate", p.latitude_channel, p.longitude_channel} or
    {"velocity", "heading", "YawRate", "True_Head", "Slip_Angle"}
local setup = edge_antenna and "an antenna at the rear outer edge with an IMU" or
    "a trailer GPS/IMU with dual antenna"
for _, name in ipairs(needed) do
  for _, log in ipairs(logs) do
    if not log:has(name) then
      error(string.format("log '%s' has no channel '%s'; method %s needs %s (%s)", log.path, name,
                          p.method, setup, table.concat(needed, ", ")))
    end
  end
end

-- Least-squares slope of a channel over a window (unit per second).
local function slope(channel, w)
  local c = channel:slice(w)
  local t, v = c:time(), c:values()
  local n, st, sv, stt, stv = 0, 0, 0, 0, 0
  for i = 1, #t do
    if v[i] == v[i] then
      n = n + 1
      st, sv = st + t[i], sv + v[i]
      stt, stv = stt + t[i] * t[i], stv + t[i] * v[i]
    end
  end
  return (n * stv - st * sv) / (n * stt - st * st)
end

-- The longest steady part of the log in the speed band, trimmed to whole laps.
local function steady_part(log, speed, tolerance)
  local v = log:channel("velocity")
  local yaw = log:channel("YawRate")
  -- The GPS speed's noise (0.1 km/h per sample) would use up the steadiness band.
  local smoothed = mathchan.apply("moving_average", v,
                                  {window = 2 * math.floor(v.rate * p.speed_smoothing / 2) + 1})
  local steady = mathchan.apply("steady_state", {a = smoothed, b = yaw}, {
    tolerance_a = p.speed_steadiness, tolerance_b = p.yaw_steadiness, duration = p.min_duration})
  local phase_speed = v:convert("km/h")
  if edge_antenna then
    phase_speed = yaw:convert("rad/s"):abs() * (3.6 * p.circle_radius)
  end
  local band = phase_speed:between(speed - tolerance, speed + tolerance)
  local best
  for _, w in ipairs(mathchan.where(steady * band, {min_duration = p.min_duration + 2 * p.trim})) do
    if not best or w.duration > best.duration then best = w end
  end
  if not best then return nil end
  best = mathchan.window(best.from + p.trim, best.to - p.trim)
  local laps = mathchan.laps(log:channel("heading"), best)
  if #laps > 0 then
    return mathchan.window(laps[1].from, laps[#laps].to), #laps
  end
  return best, 0
end

-- Channels holding one steady value each over the window (on one time base), for the
-- registry's operators: {name = {value, unit}, ...} -> {name = channel, ...}.
local function steady_state_channels(w, values)
  local out, time = {}, {w.from, w.to}
  for name, v in pairs(values) do
    out[name] = mathchan.channel{name = name, unit = v[2], convention = "iso8855", time = time,
                                 values = {v[1], v[1]}}
    time = out[name]
  end
  return out
end

-- The ISO yaw rate (deg/s) as the slope of an unwrapped compass heading over the window: free
-- of gyro bias and scale error (a gyro's bias of 0.1 deg/s would be 3 % of the 3.2 deg/s at
-- 5 km/h on 25 m).
local function yaw_rate(log, heading, w)
  return -slope(mathchan.apply("unwrap", log:channel(heading)), w)
end

-- trailer_imu: radius of the rear outer edge from the antenna's steady state (mean speed, the
-- slope of the dual-antenna heading, mean Slip_Angle) translated by radius_at_point.
local function translated_radius(log, w)
  local r = yaw_rate(log, "True_Head", w)
  local left = r > 0
  local dx = p.corner_dx or -p.corner_back
  local dy = p.corner_dy or (left and -p.half_width or p.half_width)
  local edge = mathchan.apply("radius_at_point", steady_state_channels(w, {
    speed = {log:channel("velocity"):convert("m/s"):mean(w), "m/s"},
    yaw_rate = {r, "deg/s"},
    sideslip = {log:channel("Slip_Angle"):mean(w), "deg"}}), {dx = dx, dy = dy, absolute = 1})
  return edge[1], left and "left" or "right"
end

-- edge_antenna: circle fit of the antenna's track, and V/r at the antenna.
local function fitted_radius(log, w)
  local position = mathchan.call("local_position", {latitude = log:channel(p.latitude_channel),
                                                    longitude = log:channel(p.longitude_channel)})
  local fit = mathchan.call("circle_fit", {x = position.channels[1], y = position.channels[2]},
                            {t_start = w.from, t_end = w.to})
  local r = yaw_rate(log, "heading", w)
  local speed_yaw = mathchan.apply("radius_of_turn", steady_state_channels(w, {
    speed = {log:channel("velocity"):convert("m/s"):mean(w), "m/s"}, yaw_rate = {r, "deg/s"}}))
  return fit.values.radius, r > 0 and "left" or "right", math.abs(speed_yaw[1]), fit.values
end

local function measure_phase(label, speed, tolerance)
  for _, log in ipairs(logs) do
    local w, laps = steady_part(log, speed, tolerance)
    if w then
      local v = log:channel("velocity"):mean(w)
      mathchan.plot{title = "speed at " .. label .. " km/h", y = log:channel("velocity"),
                    window = w}
      if edge_antenna then
        local radius, direction, speed_yaw, fit = fitted_radius(log, w)
        mathchan.table{title = label .. " km/h circle (antenna at the edge)", columns = {"log",
          "from (s)", "to (s)", "laps", "direction", "speed (km/h)", "R fit (m)", "V/r (m)",
          "arc (deg)", "rms residual (m)"},
          rows = {{log.path, w.from, w.to, laps, direction, v, radius, speed_yaw, fit.arc_deg,
                   fit.rms_residual}}}
        return radius, speed_yaw
      end
      local radius, direction = translated_radius(log, w)
      mathchan.table{title = label .. " km/h circle", columns = {"log", "from (s)", "to (s)",
        "laps", "direction", "speed (km/h)", "R edge (m)"},
        rows = {{log.path, w.from, w.to, laps, direction, v, radius}}}
      return radius
    end
  end
  error(string.format("no steady part at %g +- %g km/h of at least %g s in any log; check " ..
                      "the speeds or relax --set speed_steadiness/yaw_steadiness/min_duration",
                      speed, tolerance, p.min_duration))
end

local r5, r5_speed_yaw = measure_phase(tostring(p.low_speed), p.low_speed, p.low_tolerance)
local r25, r25_speed_yaw = measure_phase(tostring(p.high_speed), p.high_speed, p.high_tolerance)

mathchan.value("R5", r5, "m", "radius of the rear outer edge's circle at low speed")
mathchan.value("R25", r25, "m", "radius of the rear outer edge's circle at high speed")
local delta = mathchan.value("delta_R", r25 - r5, "m", "R25 - R5")
if edge_antenna then
  mathchan.value("R5_speed_yaw", r5_speed_yaw, "m", "V/r of the edge antenna at low speed")
  mathchan.value("R25_speed_yaw", r25_speed_yaw, "m", "V/r of the edge antenna at high speed")
end
mathchan.check{name = "delta_R", value = delta, limit = p.max_growth, unit = "m",
               clause = "UN R79 6.3.2"}
if edge_antenna then
  mathchan.check{name = "R5 circle fit vs V/r", value = math.abs(r5 - r5_speed_yaw),
                 limit = p.max_cross_check, unit = "m", clause = "measurement consistency"}
  mathchan.check{name = "R25 circle fit vs V/r", value = math.abs(r25 - r25_speed_yaw),
                 limit = p.max_cross_check, unit = "m", clause = "measurement consistency"}
end
