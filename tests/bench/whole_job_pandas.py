#!/usr/bin/env python3
"""The pandas/numpy/scipy side of the whole-job benchmark: what an engineer writes instead of
mathchan, doing the same work on the same .vbo and printing the same numbers as JSON.

  whole_job_pandas.py load LOG
      read the log; print rows, columns, duration and the satellites range
  whole_job_pandas.py radius LOG FROM TO OUT.vbo
      read, compute the app note's angle_A, radius_b, radius_a (channels/
      racelogic_radius_of_turn.ch), the Measure table of MEASURED channels over [FROM, TO] s,
      write the log plus the three channels as .vbo (CRLF, VBOX sections, each file column with
      its own decimals)
  whole_job_pandas.py filter LOG T_START T_END
      read, low-pass the yaw rate (Butterworth order 4, 2 Hz, scipy filtfilt), differentiate it
      (numpy.gradient), estimate the one-antenna sideslip (heading + gyro, anchored on the
      straight [T_START, T_END] s, as mathchan's sideslip_gps method 'angle'); print count, min,
      max, mean of each

Needs Debian's python3-pandas, python3-numpy and python3-scipy.
"""
import json
import os
import sys

import numpy as np
import pandas as pd
from scipy import signal

MEASURED = ["velocity", "YawRate", "angle_A", "radius_b", "radius_a"]


def read_vbo(path):
    """(sections before [data] as {name: lines}, column names, DataFrame, seconds from the first
    row, the first data row's fields)."""
    sections = {"": []}
    current = ""
    skip = 0
    with open(path, "rb") as f:
        for raw in f:
            skip += 1
            line = raw.decode("cp1252").rstrip("\r\n")
            key = line.strip()
            if key.startswith("[") and key.endswith("]"):
                current = key[1:-1].lower()
                if current == "data":
                    first = f.readline().decode("ascii").split()
                    break
                sections[current] = []
            else:
                sections[current].append(line)
    for lines in sections.values():
        if lines and not lines[-1].strip():
            lines.pop()  # the blank line before the next section
    names = " ".join(sections["column names"]).split()
    df = pd.read_csv(path, sep=" ", header=None, names=names, skiprows=skip, engine="c",
                     encoding="latin-1", index_col=False)
    tod = df["time"].to_numpy()
    seconds = (np.floor(tod / 10000.0) * 3600.0 + (np.floor(tod / 100.0) % 100.0) * 60.0
               + (tod - np.floor(tod / 100.0) * 100.0))
    return sections, names, df, seconds - seconds[0], first


def decimals(text):
    """Digits after the point of a number as written in the file."""
    mantissa = text.upper().split("E")[0]
    return len(mantissa.split(".")[1]) if "." in mantissa else 0


def job_load(path):
    _, names, df, t, _ = read_vbo(path)
    sats = df["sats"].to_numpy()
    return {"rows": len(df), "columns": len(names), "duration_s": float(t[-1]),
            "sats_min": float(sats.min()), "sats_max": float(sats.max())}


def measure(t, x, start, end):
    sel = (t >= start) & (t <= end) & np.isfinite(x)
    v, tt = x[sel], t[sel]
    if len(v) == 0:
        return {"count": 0}
    return {"start": float(v[0]), "end": float(v[-1]), "difference": float(v[-1] - v[0]),
            "max": float(v.max()), "min": float(v.min()), "average": float(v.mean()),
            "sigma": float(v.std()), "count": int(len(v)), "duration": float(tt[-1] - tt[0])}


def job_radius(path, start, end, out_path):
    sections, names, df, t, first = read_vbo(path)
    dx, dy, c = 3.8, 1.2, 3.99  # the channel file's constants
    # vbox dialect: degrees in and out of the trigonometric functions
    df["angle_A"] = 90.0 - (df["True_Head"] - df["heading"]) + np.degrees(np.arctan(dy / dx))
    df["radius_b"] = (df["velocity"] * 0.2777) / (df["YawRate"] * 0.0174)
    b = df["radius_b"]
    df["radius_a"] = np.sqrt(c**2 + b**2 - 2.0 * c * b * np.cos(np.radians(df["angle_A"])))
    table = {name: measure(t, df[name].to_numpy(), start, end) for name in MEASURED}

    # Each file column keeps the decimals (and exponent form) of its first row; the new
    # channels get 10 significant digits.
    formats = [f"%+.{decimals(x)}E" if "E" in x.upper() else f"%.{decimals(x)}f" for x in first]
    formats += ["%.10g"] * 3
    new = MEASURED[2:]
    out = sections[""] + [""]
    for name, lines in sections.items():
        if name == "":
            continue
        if name == "header":
            lines = [x for x in lines if x.strip()] + new
        elif name == "channel units":
            lines = lines + ["deg", "m", "m"]
        elif name == "column names":
            lines = [" ".join(names + new)]
        out += [f"[{name}]"] + lines + [""]
    out.append("[data]")
    tmp = out_path + ".part"
    with open(tmp, "w", encoding="cp1252", newline="") as f:
        f.write("\r\n".join(out) + "\r\n")
        np.savetxt(f, df.to_numpy(), fmt=formats, delimiter=" ", newline="\r\n")
    os.replace(tmp, out_path)
    return {"window": [start, end], "channels": table}


def sideslip_angle(t, heading_deg, yaw_rate_cw_deg, speed_mps, t_start, t_end, min_speed=0.83):
    """sideslip_gps, method 'angle', anchor window given, one valid segment: the ISO course
    unwrapped minus the integrated bias-corrected ISO yaw rate, mean 0 over the anchor."""
    ok = np.isfinite(heading_deg) & np.isfinite(speed_mps) & (np.abs(speed_mps) >= min_speed)
    if not ok.all():
        raise SystemExit("this benchmark expects one valid segment (no dropouts, no stops)")
    course = np.unwrap(np.radians(-heading_deg))
    r = np.radians(-yaw_rate_cw_deg)
    first = np.searchsorted(t, t_start, side="left")
    last = np.searchsorted(t, t_end, side="right")
    r = r - r[first:last].mean()
    psi = np.concatenate(([0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * np.diff(t))))
    beta = course - psi
    beta += 0.0 - beta[first:last].mean()
    beta = np.pi - np.mod(np.pi - beta, 2.0 * np.pi)  # into (-pi, pi]
    return np.degrees(beta)


def summary(x):
    v = x[np.isfinite(x)]
    return {"valid": int(len(v)), "min": float(v.min()), "max": float(v.max()),
            "mean": float(v.mean())}


def job_filter(path, t_start, t_end):
    _, _, df, t, _ = read_vbo(path)
    fs = (len(t) - 1) / (t[-1] - t[0])
    b, a = signal.butter(4, 2.0 / (fs / 2.0), "lowpass")
    yaw = df["YawRate"].to_numpy()
    yaw_f = signal.filtfilt(b, a, yaw)
    yaw_acc = np.gradient(yaw_f, t)
    speed = df["velocity"].to_numpy() / 3.6
    beta = sideslip_angle(t, df["heading"].to_numpy(), yaw, speed, t_start, t_end)
    return {"yaw_rate_f": summary(yaw_f), "yaw_acceleration": summary(yaw_acc),
            "sideslip": summary(beta)}


def main(argv):
    job = argv[1]
    if job == "load":
        result = job_load(argv[2])
    elif job == "radius":
        result = job_radius(argv[2], float(argv[3]), float(argv[4]), argv[5])
    elif job == "filter":
        result = job_filter(argv[2], float(argv[3]), float(argv[4]))
    else:
        raise SystemExit(__doc__)
    json.dump(result, sys.stdout, indent=1, allow_nan=True)
    print()


if __name__ == "__main__":
    main(sys.argv)
