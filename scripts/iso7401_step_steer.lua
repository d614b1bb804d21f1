-- ISO 7401 step steer: response time, peak response time, overshoot, gains and TB factor.
--
-- Straight running at constant speed, then a fast steering-wheel step held to the end of the log.
-- t0 is the instant the steering-wheel angle reaches 50 % of its final value; the yaw-rate
-- response time is the first crossing of 90 % of the steady yaw rate after t0, the peak response
-- time the first maximum, the overshoot (max - steady) / steady. Crossing times are interpolated
-- linearly and the peak by a parabola through the three samples around it, so 100 Hz data is not
-- quantised to 10 ms. The TB factor (Zomotor) is the yaw-rate peak response time times the
-- steady sideslip (s deg). Steady values are averages over the last steady_window seconds.
--
-- Inputs: one log with Steering_Angle (deg, + left), YawRate (deg/s), velocity, Slip_Angle (deg,
-- ISO, dual antenna; moved to the CoG with cog_dx, cog_dy) and Y_Accel (g, + left). Either
-- steering direction works. The gyro's calibration (gyro_bias, gyro_scale_error) is removed from
-- YawRate first (a 0.1 deg/s bias is 1 % of a 10 deg/s steady yaw rate).
--
-- Values: steering_wheel_angle_ss (deg), yaw_rate_ss (deg/s), sideslip_ss (deg),
-- lateral_acceleration_ss (m/s^2), yaw_rate_response_time (s), yaw_rate_peak_time (s),
-- yaw_rate_overshoot, yaw_rate_gain (1/s), lateral_acceleration_gain (m/s^2/deg), TB (s deg).
-- Optional checks when limits are set: max_response_time, max_overshoot.

local p = mathchan.params{
  {name = "steady_window", default = 1, unit = "s",
   description = "the steady values are averages over the last this many seconds"},
  {name = "response_level", default = 0.9, description = "fraction of the steady yaw rate"},
  {name = "cog_dx", default = 0, unit = "m",
   description = "CoG forward of the antenna (the sideslip is moved there)"},
  {name = "cog_dy", default = 0, unit = "m", description = "CoG left of the antenna"},
  {name = "gyro_bias", default = 0, unit = "deg/s",
   description = "calibrated gyro bias: what YawRate reads at rest, in its own sign"},
  {name = "gyro_scale_error", default = 0,
   description = "calibrated scale error of the gyro (0.01 = 1 % too large)"},
  {name = "max_response_time", type = "number", unit = "s",
   description = "optional limit of the yaw-rate response time"},
  {name = "max_overshoot", type = "number", description = "optional limit of the overshoot"},
}

if #mathchan.inputs ~= 1 then
  error("give exactly one log with the step steer, e.g. 'mathchan run " .. mathchan.script ..
        " step.vbo'")
end
local log = mathchan.open(1)

local steer = log:channel("Steering_Angle")
local yaw = log:channel("YawRate")
if p.gyro_bias ~= 0 or p.gyro_scale_error ~= 0 then
  yaw = ((yaw - p.gyro_bias) / (1 + p.gyro_scale_error)):with{name = yaw.name, unit = yaw.unit,
                                                                 convention = yaw.convention}
end
if yaw.convention == "clockwise" then yaw = -yaw end
local sideslip = log:channel("Slip_Angle")
local ay = log:channel("Y_Accel"):convert("m/s^2")

local last = mathchan.window(steer.to - p.steady_window, steer.to)
local steer_ss = steer:mean(last)
local yaw_ss = yaw:mean(last)
-- Sideslip moved from the antenna to the CoG by the registry's sideslip_at_point (the rigid-body
-- vector form), sample by sample.
local beta_cog = mathchan.apply("sideslip_at_point", {speed = log:channel("velocity"),
                                                      yaw_rate = yaw, sideslip = sideslip},
                                {dx = p.cog_dx, dy = p.cog_dy})
local beta_ss = beta_cog:mean(last)
local ay_ss = ay:mean(last)

-- First time after `after` where channel / reference rises through `level` (interpolated).
local function crossing(channel, reference, level, after)
  local t, v = channel:time(), channel:values()
  for i = 2, #t do
    if t[i] > after then
      local a, b = v[i - 1] / reference, v[i] / reference
      if a < level and b >= level then
        return t[i - 1] + (level - a) / (b - a) * (t[i] - t[i - 1])
      end
    end
  end
  error(string.format("channel '%s' never reaches %g %% of its steady value %g %s; is the " ..
                      "step in the log?", channel.name, level * 100, reference, channel.unit))
end

local t0 = crossing(steer, steer_ss, 0.5, steer.from)
local t_response = crossing(yaw, yaw_ss, p.response_level, t0)

-- First maximum of |yaw rate| after the response, refined by a parabola.
local t, v = yaw:time(), yaw:values()
local s = yaw_ss > 0 and 1 or -1
local peak_time, peak_value
for i = 2, #t - 1 do
  if t[i] > t_response and s * v[i] >= s * v[i - 1] and s * v[i] > s * v[i + 1] then
    local y0, y1, y2 = s * v[i - 1], s * v[i], s * v[i + 1]
    local h = t[i + 1] - t[i]
    local d = y0 - 2 * y1 + y2
    local offset = d ~= 0 and 0.5 * (y0 - y2) / d or 0
    peak_time = t[i] + offset * h
    peak_value = s * (y1 - 0.25 * (y0 - y2) * offset)
    break
  end
end
if not peak_time then
  error("the yaw rate has no maximum after its response; the step may be too slow or too short")
end

local response_time = mathchan.value("yaw_rate_response_time", t_response - t0, "s",
                                     "t(90 % steady yaw rate) - t0")
local peak = mathchan.value("yaw_rate_peak_time", peak_time - t0, "s",
                            "t(first yaw-rate maximum) - t0")
local overshoot = mathchan.value("yaw_rate_overshoot", (peak_value - yaw_ss) / yaw_ss, "",
                                 "(maximum - steady) / steady")
mathchan.value("steering_wheel_angle_ss", steer_ss, "deg", "steady steering-wheel angle")
mathchan.value("yaw_rate_ss", yaw_ss, "deg/s", "steady yaw rate (ISO, + left)")
mathchan.value("sideslip_ss", beta_ss, "deg", "steady sideslip at the CoG (ISO)")
mathchan.value("lateral_acceleration_ss", ay_ss, "m/s^2", "steady lateral acceleration")
mathchan.value("yaw_rate_gain", yaw_ss / steer_ss, "1/s", "steady yaw rate per steering angle")
mathchan.value("lateral_acceleration_gain", ay_ss / steer_ss, "m/s^2/deg",
               "steady lateral acceleration per steering angle")
mathchan.value("TB", peak * beta_ss, "s*deg", "yaw-rate peak time x steady sideslip")
mathchan.value("t0", t0, "s", "50 % of the steering step")

mathchan.plot{title = "step steer", y = {steer, yaw}, window = {from = t0 - 1, to = steer.to}}
if p.max_response_time then
  mathchan.check{name = "yaw_rate_response_time", value = response_time,
                 limit = p.max_response_time, unit = "s", clause = "ISO 7401"}
end
if p.max_overshoot then
  mathchan.check{name = "yaw_rate_overshoot", value = overshoot, limit = p.max_overshoot,
                 clause = "ISO 7401"}
end
