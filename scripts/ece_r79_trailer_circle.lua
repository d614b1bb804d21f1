-- UN R79 6.3.2: growth of the trailer's rear outer edge circle from 5 km/h to 25 km/h.
--
-- Towing vehicle and trailer drive a steady 25 m circle, first at 5 km/h, then at 25 +- 1 km/h.
-- The circle of the trailer's rearmost outer edge may grow by at most max_growth (0.7 m):
-- R25 - R5 <= 0.7 m. (Wording to verify against the regulation; the limit is a parameter.)
--
-- Inputs: one log with both speed phases, or two logs (one per phase), from a GPS/IMU on the
-- trailer with dual antenna: velocity (antenna speed), heading, True_Head and Slip_Angle.
-- Over each steady part the radius at the antenna, R = V/r (V the mean speed, r the slope of the
-- unwrapped True_Head, free of gyro bias), is translated to the edge with the exact rigid-body
-- vector form R_P = sqrt((R sin b + dx)^2 + (R cos b - dy)^2), b the mean Slip_Angle. The edge is
-- corner_back metres behind the antenna and half_width to the outer side, chosen from the turn
-- direction, or given explicitly with corner_dx, corner_dy (forward, left of the antenna).
-- Steady parts are found automatically (speed band, steady speed and yaw rate) in either turn
-- direction and trimmed to whole laps when at least one lap was driven.
--
-- Values: R5, R25 (m, radius of the edge's circle at each speed), delta_R = R25 - R5 (m).
-- Check: delta_R <= max_growth.

local p = mathchan.params{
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
  {name = "speed_steadiness", default = 0.5, unit = "km/h",
   description = "speed must stay within +- this in a steady part"},
  {name = "yaw_steadiness", default = 0.5, unit = "deg/s",
   description = "yaw rate must stay within +- this in a steady part"},
  {name = "min_duration", default = 5, unit = "s", description = "shortest steady part used"},
}

if #mathchan.inputs == 0 then
  error("give one log with both speed phases or two logs, e.g. 'mathchan run " ..
        mathchan.script .. " run.vbo'")
end

local logs = {}
for i = 1, #mathchan.inputs do logs[i] = mathchan.open(i) end

for _, name in ipairs({"velocity", "heading", "YawRate", "True_Head", "Slip_Angle"}) do
  for _, log in ipairs(logs) do
    if not log:has(name) then
      error(string.format("log '%s' has no channel '%s'; this script needs a trailer GPS/IMU " ..
                          "with dual antenna (velocity, heading, YawRate, True_Head, Slip_Angle)", log.path, name))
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
  local steady = mathchan.apply("steady_state", {a = v, b = log:channel("YawRate")}, {
    tolerance_a = p.speed_steadiness, tolerance_b = p.yaw_steadiness, duration = p.min_duration})
  local band = v:between(speed - tolerance, speed + tolerance)
  local best
  for _, w in ipairs(mathchan.where(steady * band, {min_duration = p.min_duration})) do
    if not best or w.duration > best.duration then best = w end
  end
  if not best then return nil end
  local laps = mathchan.laps(log:channel("heading"), best)
  if #laps > 0 then
    return mathchan.window(laps[1].from, laps[#laps].to), #laps
  end
  return best, 0
end

-- Radius of the rear outer edge over a steady window, and the turn direction. The yaw rate is
-- the slope of the unwrapped dual-antenna heading (a gyro's bias of 0.1 deg/s would be 3 % of
-- the 3.2 deg/s at 5 km/h on 25 m); speed and sideslip are the window's averages.
local function edge_radius(log, w)
  local yaw = mathchan.apply("unwrap", log:channel("True_Head"))
  local r = math.rad(-slope(yaw, w))  -- compass heading: clockwise, so ISO is the opposite
  local speed = log:channel("velocity"):convert("m/s"):mean(w)
  local beta = math.rad(log:channel("Slip_Angle"):mean(w))
  local left = r > 0
  local dx = p.corner_dx or -p.corner_back
  local dy = p.corner_dy or (left and -p.half_width or p.half_width)
  local radius = speed / r
  local edge = math.sqrt((radius * math.sin(beta) + dx) ^ 2 + (radius * math.cos(beta) - dy) ^ 2)
  return edge, left and "left" or "right"
end

local function measure_phase(label, speed, tolerance)
  for _, log in ipairs(logs) do
    local w, laps = steady_part(log, speed, tolerance)
    if w then
      local radius, direction = edge_radius(log, w)
      local v = log:channel("velocity"):mean(w)
      mathchan.table{title = label .. " km/h circle", columns = {"log", "from (s)", "to (s)",
        "laps", "direction", "speed (km/h)", "R edge (m)"},
        rows = {{log.path, w.from, w.to, laps, direction, v, radius}}}
      mathchan.plot{title = "speed at " .. label .. " km/h", y = log:channel("velocity"),
                    window = w}
      return radius
    end
  end
  error(string.format("no steady part at %g +- %g km/h of at least %g s in any log; check " ..
                      "the speeds or relax --set speed_steadiness/yaw_steadiness/min_duration",
                      speed, tolerance, p.min_duration))
end

local r5 = measure_phase(tostring(p.low_speed), p.low_speed, p.low_tolerance)
local r25 = measure_phase(tostring(p.high_speed), p.high_speed, p.high_tolerance)

mathchan.value("R5", r5, "m", "radius of the rear outer edge's circle at low speed")
mathchan.value("R25", r25, "m", "radius of the rear outer edge's circle at high speed")
local delta = mathchan.value("delta_R", r25 - r5, "m", "R25 - R5")
mathchan.check{name = "delta_R", value = delta, limit = p.max_growth, unit = "m",
               clause = "UN R79 6.3.2"}
