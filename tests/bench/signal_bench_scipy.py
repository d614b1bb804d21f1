#!/usr/bin/env python3
"""Runs the signal benchmarks and the same computations in scipy/numpy on the same data, and
prints samples/s side by side with the ratios.

    python3 tests/bench/signal_bench_scipy.py build/bin/signal_bench

Needs numpy and scipy (Debian: python3-scipy). The C++ side is the signal_bench binary built with
-DMATHCHAN_BUILD_BENCHMARKS=ON.
"""
import json
import subprocess
import sys
import timeit

import numpy as np
from scipy import signal

N = 1 << 20


def best_rate(fn, repeat=5):
    fn()  # warm up
    seconds = min(timeit.repeat(fn, number=1, repeat=repeat))
    return N / seconds


def scipy_rates():
    t = np.arange(N) / 100.0
    x = np.sin(2 * np.pi * t) + 0.5 * np.sin(2 * np.pi * 20 * t) + 0.2 * t
    query = t + 0.005
    b, a = signal.butter(4, 5.0 / 50.0)
    return {
        "Filtfilt": best_rate(lambda: signal.filtfilt(b, a, x)),
        "Savgol": best_rate(lambda: signal.savgol_filter(x, 11, 3, mode="interp")),
        "Derivative": best_rate(lambda: np.gradient(x, t)),
        "Resample": best_rate(lambda: np.interp(query, t, x, left=np.nan, right=np.nan)),
    }


def mathchan_rates(binary):
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_min_time=0.2"],
                         check=True, capture_output=True, text=True).stdout
    rates = {}
    for bench in json.loads(out)["benchmarks"]:
        rates[bench["name"].split("/")[0]] = bench["items_per_second"]
    return rates


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: signal_bench_scipy.py PATH/TO/signal_bench")
    ours = mathchan_rates(sys.argv[1])
    theirs = scipy_rates()
    print(f"{N} samples; millions of samples per second (higher is better)")
    print(f"{'operation':<11} {'kernel':>8} {'operator':>9} {'plain C++':>10} {'scipy':>8} "
          f"{'kernel/scipy':>13} {'operator/scipy':>15} {'kernel/plain':>13}")
    for name, scipy_rate in theirs.items():
        kernel = ours[name + "Kernel"]
        operator = ours[name + "Operator"]
        plain = ours[name + "PlainLoop"]
        print(f"{name:<11} {kernel / 1e6:8.1f} {operator / 1e6:9.1f} {plain / 1e6:10.1f} "
              f"{scipy_rate / 1e6:8.1f} {kernel / scipy_rate:13.2f} {operator / scipy_rate:15.2f} "
              f"{kernel / plain:13.2f}")


if __name__ == "__main__":
    main()
