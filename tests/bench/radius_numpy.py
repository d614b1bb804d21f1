"""The app note's radius-a chain in numpy, timed like expression_bench: prints ns/sample."""
import sys
import time

import numpy as np

n = int(sys.argv[1])
repeats = int(sys.argv[2])
rng = np.random.default_rng(1)
true_head = rng.uniform(0.0, 360.0, n)
heading = np.mod(true_head - rng.uniform(-3.0, 3.0, n), 360.0)
speed = rng.uniform(10.0, 40.0, n)
yaw = rng.uniform(5.0, 30.0, n)
dx, dy, c = 3.8, 1.2, 3.99
k = np.degrees(np.arctan(dy / dx))
deg = np.pi / 180.0


def plain():
    angle_a = 90.0 - (true_head - heading) + k
    radius_b = (speed * 0.2777) / (yaw * 0.0174)
    radius_a = np.sqrt(c**2 + radius_b**2 - 2.0 * c * radius_b * np.cos(angle_a * deg))
    return angle_a, radius_b, radius_a


angle_a = np.empty(n)
radius_b = np.empty(n)
radius_a = np.empty(n)
tmp = np.empty(n)


def with_out():
    np.subtract(true_head, heading, out=angle_a)
    np.subtract(90.0 + k, angle_a, out=angle_a)
    np.multiply(speed, 0.2777, out=radius_b)
    np.multiply(yaw, 0.0174, out=tmp)
    np.divide(radius_b, tmp, out=radius_b)
    np.multiply(angle_a, deg, out=tmp)
    np.cos(tmp, out=tmp)
    np.multiply(tmp, radius_b, out=tmp)
    np.multiply(tmp, -2.0 * c, out=tmp)
    np.multiply(radius_b, radius_b, out=radius_a)
    np.add(radius_a, tmp, out=radius_a)
    np.add(radius_a, c**2, out=radius_a)
    np.sqrt(radius_a, out=radius_a)


for name, fn in (("numpy", plain), ("numpy out=", with_out)):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    print(f"{name}\t{best * 1e9 / n:.2f}")
