-- ISO 4138 steady-state circular driving: steering-wheel angle gradient, understeer gradient and
-- sideslip gradient against lateral acceleration.
--
-- From a constant-radius run (speed raised slowly) or a constant-speed run (steering raised
-- slowly). Lateral acceleration is a_y = V r and the radius R = V / r (ISO 4138's steady-state
-- definitions; V the speed, r the yaw rate in ISO sign). The quasi-steady points are the samples
-- where speed and yaw rate stay within the steadiness bands for min_duration and
-- min_ay <= |a_y| <= max_ay (the linear range). Straight lines are fitted by least squares over
-- those points (never by differencing samples):
--   steering_wheel_angle_gradient = d(delta_H)/d(a_y)                    deg/(m/s^2)
--   understeer_gradient = (1/i_s) d(delta_H)/d(a_y) - d(L/R)/d(a_y)       deg/(m/s^2)
--     (the last term is 0 for method = constant_radius and fitted for constant_speed)
--   sideslip_gradient = d(beta)/d(a_y), beta at the CoG                  deg/(m/s^2)
--
-- Inputs: one log with velocity, YawRate, Steering_Angle (deg, + left) and Slip_Angle (deg, ISO,
-- dual antenna; moved to the CoG with cog_dx, cog_dy). Either turn direction. a_y = V r uses the
-- gyro: give its calibration (gyro_bias, gyro_scale_error), else a 0.1 deg/s bias and a 0.5 %
-- scale error move the gradients by about 1 % (in opposite senses for left and right turns).

local p = mathchan.params{
  {name = "method", default = "constant_radius",
   description = "constant_radius (L/R is constant: its gradient is 0) or constant_speed"},
  {name = "steering_ratio", default = 16, description = "overall steering ratio i_s"},
  {name = "wheelbase", default = 2.7, unit = "m", description = "wheelbase L"},
  {name = "min_ay", default = 0.5, unit = "m/s^2", description = "smallest |a_y| used"},
  {name = "max_ay", default = 4, unit = "m/s^2", description = "largest |a_y| used (linear range)"},
  {name = "speed_steadiness", default = 1, unit = "km/h",
   description = "speed within +- this for a quasi-steady point"},
  {name = "yaw_steadiness", default = 1, unit = "deg/s",
   description = "yaw rate within +- this for a quasi-steady point"},
  {name = "min_duration", default = 2, unit = "s", description = "steadiness duration"},
  {name = "cog_dx", default = 0, unit = "m", description = "CoG forward of the antenna"},
  {name = "cog_dy", default = 0, unit = "m", description = "CoG left of the antenna"},
  {name = "gyro_bias", default = 0, unit = "deg/s",
   description = "calibrated gyro bias: what YawRate reads at rest, in its own sign"},
  {name = "gyro_scale_error", default = 0,
   description = "calibrated scale error of the gyro (0.01 = 1 % too large)"},
}

if #mathchan.inputs ~= 1 then
  error("give exactly one log, e.g. 'mathchan run " .. mathchan.script .. " circle.vbo'")
end
local log = mathchan.open(1)

local velocity = log:channel("velocity")
local yaw = log:channel("YawRate")
if p.gyro_bias ~= 0 or p.gyro_scale_error ~= 0 then
  yaw = ((yaw - p.gyro_bias) / (1 + p.gyro_scale_error)):with{name = yaw.name, unit = yaw.unit,
                                                                 convention = yaw.convention}
end
if yaw.convention == "clockwise" then yaw = -yaw end
local steady = mathchan.apply("steady_state", {a = velocity, b = yaw}, {
  tolerance_a = p.speed_steadiness, tolerance_b = p.yaw_steadiness, duration = p.min_duration})

local v = velocity:convert("m/s"):values()
local r = yaw:convert("rad/s"):values()
local delta = log:channel("Steering_Angle"):convert("deg"):values()
-- Sideslip moved from the antenna to the CoG by the registry's sideslip_at_point.
local slip = mathchan.apply("sideslip_at_point", {speed = velocity, yaw_rate = yaw,
                                                  sideslip = log:channel("Slip_Angle")},
                            {dx = p.cog_dx, dy = p.cog_dy}):values()
local use = steady:values()

-- Points (a_y, y) of the quasi-steady samples.
local ay, steer, beta, ackermann = {}, {}, {}, {}
for i = 1, #v do
  local a = v[i] * r[i]
  if use[i] == 1 and math.abs(a) >= p.min_ay and math.abs(a) <= p.max_ay then
    ay[#ay + 1] = a
    steer[#steer + 1] = delta[i]
    beta[#beta + 1] = slip[i]
    ackermann[#ackermann + 1] = math.deg(p.wheelbase * r[i] / v[i])  -- L/R in deg
  end
end
if #ay < 10 then
  error(string.format("only %d quasi-steady points with %g <= |a_y| <= %g m/s^2; relax " ..
                      "--set speed_steadiness/yaw_steadiness or the a_y range",
                      #ay, p.min_ay, p.max_ay))
end

local function fit(x, y)
  local n, sx, sy, sxx, sxy = #x, 0, 0, 0, 0
  for i = 1, n do
    sx, sy = sx + x[i], sy + y[i]
    sxx, sxy = sxx + x[i] * x[i], sxy + x[i] * y[i]
  end
  local slope = (n * sxy - sx * sy) / (n * sxx - sx * sx)
  return slope, (sy - slope * sx) / n
end

local steer_gradient = fit(ay, steer)
if p.method ~= "constant_radius" and p.method ~= "constant_speed" then
  error("method must be constant_radius or constant_speed, got '" .. p.method .. "'")
end
-- On a constant radius L/R does not change; fitting it would only pick up the gyro's bias.
local ackermann_gradient = p.method == "constant_speed" and fit(ay, ackermann) or 0
local beta_gradient = fit(ay, beta)
local lo, hi = math.huge, -math.huge
for i = 1, #ay do lo, hi = math.min(lo, ay[i]), math.max(hi, ay[i]) end

mathchan.value("steering_wheel_angle_gradient", steer_gradient, "deg/(m/s^2)",
               "d(delta_H)/d(a_y)")
mathchan.value("understeer_gradient", steer_gradient / p.steering_ratio - ackermann_gradient,
               "deg/(m/s^2)", "(1/i_s) d(delta_H)/d(a_y) - d(L/R)/d(a_y)")
mathchan.value("sideslip_gradient", beta_gradient, "deg/(m/s^2)", "d(beta)/d(a_y) at the CoG")
mathchan.value("points", #ay, "", "quasi-steady samples used")
mathchan.table{title = "quasi-steady range", columns = {"points", "a_y min (m/s^2)",
               "a_y max (m/s^2)"}, rows = {{#ay, lo, hi}}}
mathchan.plot{title = "steering and yaw rate", y = {log:channel("Steering_Angle"), yaw}}
