-- Whole-job benchmark, job 2 (tests/bench/whole_job.py): the app note's radius channels on a
-- log, the Measure table over a window, and the log written back with the new channels.
local p = mathchan.params{
  {name = "channels", type = "input", description = "channels/racelogic_radius_of_turn.ch"},
  {name = "from", default = 0, unit = "s", description = "window start"},
  {name = "to", default = 1e9, unit = "s", description = "window end"},
  {name = "out", type = "output", description = "the log plus the radius channels (.vbo)"},
}
local log = mathchan.open(1)
local defs = log:load_channels(p.channels)
local w = mathchan.window(p.from, p.to)
mathchan.measure({log:channel("velocity"), log:channel("YawRate"), defs.angle_A, defs.radius_b,
                  defs.radius_a}, w)
if p.out then mathchan.write_log(p.out, log) end
