-- Sideslip from a one-antenna GPS with a gyro, compared with a reference (Pieniazek, Wolak,
-- Janczur: "A method for the estimation of sideslip angle for a vehicle equipped with a
-- one-antenna GPS measuring system for steady state movement").
--
-- beta_GPS comes from the GPS heading and the yaw rate (the paper's eq. 1-3) through the
-- registry's sideslip_gps operator: anchored on straight running (beta = 0 there, found
-- automatically or given with anchor_from/anchor_to), where the gyro bias is estimated and
-- removed; a gyro scale error is not visible on a straight: give its calibration as
-- gyro_scale_error (0.5 % is 1 deg of sideslip after 200 deg of turning). The reference is the dual-antenna Slip_Angle (reference = slip_angle) or an optical
-- sensor's velocities V_L, V_Q reduced to the point with the paper's eq. 4-5 (reference =
-- optical, sensor at optical_dx, optical_dy from the antenna); auto takes Slip_Angle when the log
-- has it. Both are evaluated at the antenna, or at the CoG when cog_dx, cog_dy are set (moved
-- with the rigid-body vector form, sideslip_at_point). The steady window is the longest part
-- where speed and yaw rate stay within their steadiness bands while turning (or from/to).
-- Statistics over the window, as in the paper's Table 3: averages A and standard deviations
-- sigma of both, (beta_ref - beta_GPS)/beta_ref, and the band: the largest |beta - A| / sigma of
-- each run and its share of samples within A +- band_k sigma (the paper: beta_GPS within 2 sigma,
-- the optical beta within 4 sigma).
--
-- Inputs: one log with velocity, heading and YawRate (a one-antenna VBOX with IMU), plus the
-- reference channels (Slip_Angle, or V_L and V_Q). The run must start with straight running.
-- Either turn direction.
--
-- Values: beta_gps_mean, beta_ref_mean (deg, ISO: + when the velocity points left of the body x
-- axis), beta_gps_std, beta_ref_std, difference = beta_ref_mean - beta_gps_mean,
-- relative_difference, beta_gps_band, beta_ref_band, gyro_bias, the windows.
-- Checks: |difference| <= max_error; (beta_ref - beta_GPS)/beta_ref <= max_relative_error when
-- that limit is set (the paper found 8 %).

local p = mathchan.params{
  {name = "reference", default = "auto",
   description = "slip_angle (dual antenna), optical (V_L, V_Q via eq. 4-5) or auto"},
  {name = "slip_channel", default = "Slip_Angle",
   description = "dual-antenna sideslip channel at the antenna (reference = slip_angle)"},
  {name = "v_long_channel", default = "V_L",
   description = "optical sensor's forward velocity channel (reference = optical)"},
  {name = "v_lat_channel", default = "V_Q",
   description = "optical sensor's lateral velocity channel, + left (reference = optical)"},
  {name = "optical_dx", default = 0, unit = "m",
   description = "optical sensor's measuring point forward of the antenna"},
  {name = "optical_dy", default = 0, unit = "m",
   description = "optical sensor's measuring point left of the antenna"},
  {name = "cog_dx", default = 0, unit = "m",
   description = "CoG forward of the antenna (both sideslips are moved there)"},
  {name = "cog_dy", default = 0, unit = "m", description = "CoG left of the antenna"},
  {name = "gyro_scale_error", default = 0,
   description = "calibrated scale error of the gyro (0.01 = 1 % too large); YawRate is divided " ..
                 "by 1 + this"},
  {name = "method", default = "angle",
   description = "sideslip_gps method: angle (no heading derivative) or rate (the paper's eq. 3)"},
  {name = "anchor_from", type = "number", unit = "s",
   description = "start of the straight anchor window (default: automatic)"},
  {name = "anchor_to", type = "number", unit = "s",
   description = "end of the straight anchor window (default: automatic)"},
  {name = "from", type = "number", unit = "s",
   description = "steady window start (default: automatic)"},
  {name = "to", type = "number", unit = "s", description = "steady window end (default: automatic)"},
  {name = "speed_steadiness", default = 1, unit = "km/h",
   description = "speed within +- this in the steady window"},
  {name = "yaw_steadiness", default = 0.5, unit = "deg/s",
   description = "yaw rate within +- this in the steady window"},
  {name = "min_yaw_rate", default = 2, unit = "deg/s",
   description = "smallest |yaw rate| of the steady turning window"},
  {name = "min_duration", default = 3, unit = "s", description = "shortest steady window"},
  {name = "band_k", default = 2, description = "k of the band A +- k sigma"},
  {name = "max_error", default = 0.15, unit = "deg",
   description = "largest allowed |beta_ref_mean - beta_gps_mean|"},
  {name = "max_relative_error", type = "number",
   description = "optional limit of (beta_ref - beta_GPS)/beta_ref (the paper: 0.08)"},
}

if #mathchan.inputs ~= 1 then
  error("give exactly one log, e.g. 'mathchan run " .. mathchan.script .. " turn.vbo'")
end
local log = mathchan.open(1)
for _, name in ipairs({"velocity", "heading", "YawRate"}) do
  if not log:has(name) then
    error(string.format("log '%s' has no channel '%s'; this script needs a GPS with an IMU " ..
                        "(velocity, heading, YawRate)", log.path, name))
  end
end

local reference = p.reference
if reference == "auto" then
  if log:has(p.slip_channel) then
    reference = "slip_angle"
  elseif log:has(p.v_long_channel) and log:has(p.v_lat_channel) then
    reference = "optical"
  else
    error(string.format("log '%s' has neither '%s' nor '%s' and '%s' to compare with; name the " ..
                        "reference channels with --set slip_channel= or v_long_channel=, " ..
                        "v_lat_channel=", log.path, p.slip_channel, p.v_long_channel,
                        p.v_lat_channel))
  end
elseif reference ~= "slip_angle" and reference ~= "optical" then
  error("reference must be slip_angle, optical or auto, got '" .. reference .. "'")
end
if (p.anchor_from == nil) ~= (p.anchor_to == nil) then
  error("give both anchor_from and anchor_to, or neither")
end

local velocity = log:channel("velocity")
local heading = log:channel("heading")
local yaw = log:channel("YawRate")
if p.gyro_scale_error ~= 0 then
  yaw = (yaw / (1 + p.gyro_scale_error)):with{name = yaw.name, unit = yaw.unit,
                                               convention = yaw.convention}
end

local gps_params = {method = p.method}
if p.anchor_from then gps_params.t_start, gps_params.t_end = p.anchor_from, p.anchor_to end
local estimate = mathchan.call("sideslip_gps", {heading = heading, yaw_rate = yaw,
                                                speed = velocity}, gps_params)
-- The bias-corrected ISO yaw rate of the estimate serves every other formula too.
local yaw_iso = estimate.channels[2]

local at_cog = p.cog_dx ~= 0 or p.cog_dy ~= 0
local point = at_cog and "CoG" or "antenna"
local function at_point(beta_antenna)
  if not at_cog then return beta_antenna end
  return mathchan.apply("sideslip_at_point", {speed = velocity, yaw_rate = yaw_iso,
                                              sideslip = beta_antenna},
                        {dx = p.cog_dx, dy = p.cog_dy})
end

local beta_gps = at_point(estimate.channel):with{name = "beta_gps",
  description = "one-antenna sideslip at the " .. point}
local beta_ref
if reference == "slip_angle" then
  beta_ref = at_point(log:channel(p.slip_channel))
else
  -- Eq. 4-5 with (x, y) the point seen from the sensor.
  beta_ref = mathchan.apply("sideslip_optical", {v_long = log:channel(p.v_long_channel),
                                                 v_lat = log:channel(p.v_lat_channel),
                                                 yaw_rate = yaw_iso},
                            {sensor_to_point_x = p.cog_dx - p.optical_dx,
                             sensor_to_point_y = p.cog_dy - p.optical_dy})
end
beta_ref = beta_ref:with{name = "beta_ref", unit = "deg", convention = "iso8855",
  description = reference .. " sideslip at the " .. point}
log:add(beta_gps)
log:add(beta_ref)

local w
if p.from and p.to then
  w = mathchan.window(p.from, p.to)
else
  local steady = mathchan.apply("steady_state", {a = velocity, b = yaw}, {
    tolerance_a = p.speed_steadiness, tolerance_b = p.yaw_steadiness, duration = p.min_duration})
  local turning = yaw:abs():gt(p.min_yaw_rate)
  for _, candidate in ipairs(mathchan.where(steady * turning, {min_duration = p.min_duration})) do
    if not w or candidate.duration > w.duration then w = candidate end
  end
  if not w then
    error(string.format("no steady turning window of at least %g s (speed +- %g km/h, yaw " ..
                        "rate +- %g deg/s, |yaw rate| > %g deg/s); give --set from=, to=",
                        p.min_duration, p.speed_steadiness, p.yaw_steadiness, p.min_yaw_rate))
  end
end

-- Average, sigma, the largest |beta - A| / sigma and the share within A +- k sigma.
local function statistics(channel)
  local s = channel:stats(w)
  local largest, inside, n = 0, 0, 0
  for _, v in ipairs(channel:slice(w):values()) do
    if v == v then
      local d = math.abs(v - s.average)
      largest = math.max(largest, d)
      if d <= p.band_k * s.std then inside = inside + 1 end
      n = n + 1
    end
  end
  return s.average, s.std, largest / s.std, 100 * inside / n
end

local gps_mean, gps_std, gps_band, gps_inside = statistics(beta_gps)
local ref_mean, ref_std, ref_band, ref_inside = statistics(beta_ref)
local difference = ref_mean - gps_mean
local relative = difference / ref_mean

mathchan.value("beta_gps_mean", gps_mean, "deg", "one-antenna sideslip at the " .. point ..
               ", average over the steady window")
mathchan.value("beta_ref_mean", ref_mean, "deg", reference .. " sideslip at the " .. point ..
               ", average over the steady window")
mathchan.value("beta_gps_std", gps_std, "deg", "sigma of the one-antenna sideslip")
mathchan.value("beta_ref_std", ref_std, "deg", "sigma of the reference sideslip")
mathchan.value("difference", difference, "deg", "beta_ref_mean - beta_gps_mean")
mathchan.value("relative_difference", relative, "", "(beta_ref - beta_GPS) / beta_ref")
mathchan.value("beta_gps_band", gps_band, "", "largest |beta_GPS - A| / sigma")
mathchan.value("beta_ref_band", ref_band, "", "largest |beta_ref - A| / sigma")
mathchan.value("gyro_bias", estimate.values.gyro_bias, "deg/s",
               "gyro bias removed (ISO sign), from the straight anchor window")
mathchan.value("anchor_from", estimate.values.anchor_start, "s", "straight anchor window start")
mathchan.value("anchor_to", estimate.values.anchor_end, "s", "straight anchor window end")
mathchan.value("window_from", w.from, "s", "steady window start")
mathchan.value("window_to", w.to, "s", "steady window end")

local band = string.format("within +-%g sigma (%%)", p.band_k)
mathchan.table{title = "sideslip at the " .. point .. " over the steady window",
               columns = {"sideslip", "A (deg)", "sigma (deg)", "max |beta - A| / sigma", band},
               rows = {{"beta_GPS", gps_mean, gps_std, gps_band, gps_inside},
                       {"beta_ref (" .. reference .. ")", ref_mean, ref_std, ref_band,
                        ref_inside}}}
mathchan.plot{title = "sideslip at the " .. point, y = {beta_gps, beta_ref}, window = w}

mathchan.check{name = "|beta_ref - beta_GPS|", value = math.abs(difference), limit = p.max_error,
               unit = "deg", clause = "one-antenna sideslip (Pieniazek et al.)"}
if p.max_relative_error then
  mathchan.check{name = "(beta_ref - beta_GPS)/beta_ref", value = math.abs(relative),
                 limit = p.max_relative_error, clause = "one-antenna sideslip (Pieniazek et al.)"}
end
