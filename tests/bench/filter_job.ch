# Whole-job benchmark, job 3 (tests/bench/whole_job.py): zero-phase low-pass, derivative and
# one-antenna sideslip on a VBOX log; whole_job_pandas.py computes the same in scipy/numpy.
dialect standard

channel yaw_rate_f[deg/s] = lowpass(YawRate, cutoff=2, order=4)
  description: yaw rate, Butterworth order 4, 2 Hz, forward and backward (scipy filtfilt)
channel yaw_acceleration[deg/s^2] = derivative(yaw_rate_f)
  description: numpy.gradient of the filtered yaw rate
channel sideslip[deg] = sideslip_gps(heading, YawRate, speed_mps, t_start=1, t_end=9)
  description: one-antenna sideslip at the antenna, anchored on the straight from 1 s to 9 s
