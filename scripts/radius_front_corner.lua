-- Radius of turn at a point of the body (Racelogic app note "Calculating Radius of Turn from Yaw
-- Rate"): at the reference antenna and translated to a point of interest, e.g. the front corner.
--
-- Over the steady window (found automatically, or from/to) the radius at the antenna is
-- R_ref = V / r (radius_of_turn), V the mean antenna speed and r the yaw rate, taken as the slope
-- of the unwrapped dual-antenna heading True_Head when the log has it, or else of the unwrapped
-- GPS course (in a steady turn both turn at the yaw rate; either is free of gyro bias and scale
-- error). It is translated to the point (poi_dx forward, poi_dy left of the antenna) by the
-- registry's radius_at_point, the exact vector form
-- R_poi = sqrt((R sin b + dx)^2 + (R cos b - dy)^2), b the mean sideslip at the antenna: the
-- dual-antenna Slip_Angle, or, from a one-antenna logger, the GPS sideslip (sideslip_gps,
-- anchored on the straight running before the turn; its gyro integrates the yaw rate, so give
-- the gyro's calibrated scale error as gyro_scale_error). Works in both turn directions. The Measure
-- table of the window is shown. When a validation channel is named (e.g. Velocity_POI, the speed
-- of a second antenna at the point), its radius V_poi / |r| and the % error of R_poi are reported.
--
-- Inputs: one log with velocity, heading and YawRate (and True_Head, Slip_Angle if dual antenna;
-- a one-antenna log must start with straight running).
-- Values: R_ref, R_poi (m, averages over the window), sideslip (deg, at the antenna);
-- R_validation, error_percent when validated.

local p = mathchan.params{
  {name = "poi_dx", default = 3.79, unit = "m", description = "point forward of the antenna"},
  {name = "poi_dy", default = 1.25, unit = "m", description = "point left of the antenna"},
  {name = "from", type = "number", unit = "s", description = "window start (default: automatic)"},
  {name = "to", type = "number", unit = "s", description = "window end (default: automatic)"},
  {name = "validation", default = "", description = "channel with the speed at the point"},
  {name = "speed_steadiness", default = 1, unit = "km/h",
   description = "speed within +- this in the steady window"},
  {name = "yaw_steadiness", default = 1, unit = "deg/s",
   description = "yaw rate within +- this in the steady window"},
  {name = "min_duration", default = 5, unit = "s", description = "shortest steady window"},
  {name = "gyro_scale_error", default = 0,
   description = "one-antenna logger: calibrated scale error of the gyro (0.01 = 1 % too large)"},
}

if #mathchan.inputs ~= 1 then
  error("give exactly one log, e.g. 'mathchan run " .. mathchan.script .. " circle.vbo'")
end
local log = mathchan.open(1)
local velocity = log:channel("velocity")
local yaw = log:channel("YawRate")
if yaw.convention == "clockwise" then yaw = -yaw end
if p.gyro_scale_error ~= 0 then
  yaw = (yaw / (1 + p.gyro_scale_error)):with{name = yaw.name, unit = yaw.unit}
end

local w
if p.from and p.to then
  w = mathchan.window(p.from, p.to)
else
  local steady = mathchan.apply("steady_state", {a = velocity, b = yaw}, {
    tolerance_a = p.speed_steadiness, tolerance_b = p.yaw_steadiness, duration = p.min_duration})
  local turning = yaw:abs():gt(1)
  for _, candidate in ipairs(mathchan.where(steady * turning, {min_duration = p.min_duration})) do
    if not w or candidate.duration > w.duration then w = candidate end
  end
  if not w then
    error("no steady turning window of at least " .. p.min_duration .. " s; give --set from=, to=")
  end
end

local function slope(channel)
  local c = channel:slice(w)
  local t, v = c:time(), c:values()
  local n, st, sv, stt, stv = 0, 0, 0, 0, 0
  for i = 1, #t do
    if v[i] == v[i] then
      n, st, sv = n + 1, st + t[i], sv + v[i]
      stt, stv = stt + t[i] * t[i], stv + t[i] * v[i]
    end
  end
  return (n * stv - st * sv) / (n * stt - st * st)
end

local dual = log:has("True_Head") and log:has("Slip_Angle")
-- ISO yaw rate (deg/s): a compass heading turns clockwise, so ISO is the opposite of its slope.
local r = -slope(mathchan.apply("unwrap", log:channel(dual and "True_Head" or "heading")))
local beta_source = dual and "Slip_Angle" or "one-antenna GPS sideslip"
local beta
if dual then
  beta = log:channel("Slip_Angle"):mean(w)
else
  beta = mathchan.apply("sideslip_gps", {heading = log:channel("heading"), yaw_rate = yaw,
                                         speed = velocity}):mean(w)
end

-- The steady state as channels of one value each over the window, on one time base, for the
-- registry's operators.
local state, time = {}, {w.from, w.to}
for name, v in pairs({speed = {velocity:convert("m/s"):mean(w), "m/s"}, yaw_rate = {r, "deg/s"},
                      sideslip = {beta, "deg"}}) do
  state[name] = mathchan.channel{name = name, unit = v[2], convention = "iso8855", time = time,
                                 values = {v[1], v[1]}}
  time = state[name]
end
local radius = mathchan.apply("radius_of_turn", {speed = state.speed, yaw_rate = state.yaw_rate})[1]
local r_poi = mathchan.apply("radius_at_point", state,
                             {dx = p.poi_dx, dy = p.poi_dy, absolute = 1})[1]

local measured = {velocity, yaw}
if log:has("Slip_Angle") then measured[#measured + 1] = log:channel("Slip_Angle") end
mathchan.measure(measured, w)
mathchan.value("R_ref", math.abs(radius), "m", "radius at the reference antenna")
mathchan.value("R_poi", r_poi, "m", "radius at the point of interest")
mathchan.value("sideslip", beta, "deg", "mean sideslip at the antenna (" .. beta_source .. ")")
mathchan.value("window_from", w.from, "s")
mathchan.value("window_to", w.to, "s")
if p.validation ~= "" then
  local v_poi = log:channel(p.validation):convert("m/s"):mean(w)
  local r_validation = mathchan.value("R_validation", v_poi / math.rad(math.abs(r)), "m",
                                      "radius from the speed measured at the point")
  mathchan.value("error_percent", 100 * (r_poi - r_validation) / r_validation, "%",
                 "R_poi against the validation radius")
end
mathchan.plot{title = "speed and yaw rate", y = {velocity, yaw}, window = w}
