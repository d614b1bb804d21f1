#!/usr/bin/env python3
"""Writes a VBOX 3i dual-antenna style .vbo for the whole-job benchmark.

The motion comes from `mathchan simulate steady_circle` (a straight, then a clockwise circle:
GPS, dual-antenna True_Head, IMU yaw rate and accelerations, steering); this script adds the
other channels a VBOX 3i with IMU and CAN logs (76 in all) and writes every number in the fixed
widths a VBOX writes (zero-padded fixed point for the GPS channels, +d.ddddddE+dd for the
others), so the file is parsed like a real one rather than like mathchan's own output.

Usage: vbox_log.py MATHCHAN OUT.vbo MINUTES [--rate HZ] [--offset MINUTES]
Needs numpy (Debian: python3-numpy).
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

# (header name, column name, unit or None for a standard channel, printf format)
GPS = [
    ("satellites", "sats", None, "%03d"),
    ("time", "time", None, "%010.3f"),
    ("latitude", "lat", None, "%+014.8f"),
    ("longitude", "long", None, "%+014.8f"),
    ("velocity kmh", "velocity", None, "%07.3f"),
    ("heading", "heading", None, "%06.2f"),
    ("height", "height", None, "%+08.2f"),
    ("vertical velocity kmh", "vert-vel", None, "%+08.2f"),
    ("long accel g", "Longacc", None, "%+08.2f"),
    ("lat accel g", "Latacc", None, "%+08.2f"),
    ("glonass_sats", "Glonass_Sats", None, "%03d"),
    ("gps_sats", "GPS_Sats", None, "%03d"),
    ("solution type", "Solution_Type", None, "%+06d"),
    ("event 1 time", "event-1", None, "%.6f"),
    ("_latitude", "_lat", None, "%+014.8f"),
    ("_longitude", "_long", None, "%+014.8f"),
    ("_velocity kmh", "_velocity", None, "%07.3f"),
    ("_heading", "_heading", None, "%06.2f"),
]
# The rest: name, unit (all written as %+.6E like VBOX writes module channels)
OTHER = [
    ("VB3i_AD1", "volts"), ("VB3i_AD2", "volts"), ("VB3i_AD3", "volts"), ("VB3i_AD4", "volts"),
    ("IMU_Kalman_Filter_Status", ""), ("Velocity_Quality", "km/h"),
    ("Temp", "\u00b0C"), ("PitchRate", "\u00b0/s"), ("RollRate", "\u00b0/s"), ("Z_Accel", "g"),
    ("YawRate", "\u00b0/s"), ("X_Accel", "g"), ("Y_Accel", "g"),
    ("True_Head", "deg"), ("Slip_Angle", "deg"), ("Pitch_Ang", "deg"), ("Roll_Ang", "deg"),
    ("Head_imu", "deg"), ("Pitch_imu", "deg"), ("Roll_imu", "deg"), ("Lat_Vel", "km/h"),
    ("Long_Vel", "km/h"), ("Slip_FL", "deg"), ("Slip_FR", "deg"), ("Slip_RL", "deg"),
    ("Slip_RR", "deg"), ("Slip_COG", "deg"), ("Pos_Qual", "m"), ("Vel_Qual", "km/h"),
    ("WheelSpdFL", "km/h"), ("WheelSpdFR", "km/h"), ("WheelSpdRL", "km/h"),
    ("WheelSpdRR", "km/h"), ("AvgWhl_V", "km/h"), ("Veh_VoG_QF", ""), ("LongAccOG", "m/s^2"),
    ("SteeringWh", "deg"), ("SteerRate", "deg/s"), ("BrakePress", "bar"),
    ("FLWheelBra", "Nm"), ("FRWheelBra", "Nm"), ("RLWheelBra", "Nm"), ("RRWheelBra", "Nm"),
    ("EngineSpd", "rpm"), ("Throttle", "%"), ("Gear", ""), ("CoolantT", "\u00b0C"),
    ("OilTemp", "\u00b0C"), ("OilPress", "bar"), ("FuelLevel", "%"), ("BattVolt", "volts"),
    ("AmbientT", "\u00b0C"), ("TyreT_FL", "\u00b0C"), ("TyreT_FR", "\u00b0C"),
    ("TyreT_RL", "\u00b0C"), ("TyreT_RR", "\u00b0C"), ("TyreP_FL", "bar"), ("TyreP_FR", "bar"),
]
assert len(GPS) + len(OTHER) == 76


def simulate(mathchan, minutes, offset, rate):
    """The simulated motion as {column: values}, `minutes` long starting `offset` in."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "sim.vbo")
        subprocess.run([mathchan, "-q", "simulate", "steady_circle",
                        "--set", f"duration={(offset + minutes) * 60}",
                        "--set", "straight_time=10", "--set", "direction=right",
                        "--set", f"rate={rate}", "-o", path],
                       check=True, stdout=subprocess.DEVNULL)
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    at = lines.index("[column names]")
    names = lines[at + 1].split()
    data = np.loadtxt(lines[lines.index("[data]") + 1:], dtype=np.float64)
    first = int(round(offset * 60 * rate))
    data = data[first:first + int(round(minutes * 60 * rate))]
    return {name: data[:, i] for i, name in enumerate(names)}


def columns(sim, rate):
    n = len(sim["time"])
    rng = np.random.default_rng(7)
    t = np.arange(n) / rate
    noise = lambda s: rng.normal(0.0, s, n)  # noqa: E731
    wave = lambda period, amp, mean: mean + amp * np.sin(2 * np.pi * t / period)  # noqa: E731
    v = sim["velocity"]
    g = 9.80665
    c = {
        "sats": sim["sats"], "time": sim["time"], "lat": sim["lat"], "long": sim["long"],
        "velocity": v, "heading": sim["heading"], "height": sim["height"],
        "vert-vel": sim["vert_vel"], "Longacc": sim["X_Accel"] + noise(0.01),
        "Latacc": -sim["Y_Accel"] + noise(0.01),
        "Glonass_Sats": np.full(n, 7.0), "GPS_Sats": sim["sats"] - 7,
        "Solution_Type": np.full(n, 4.0), "event-1": np.zeros(n),
        "_lat": sim["lat"] + noise(1e-6), "_long": sim["long"] + noise(1e-6),
        "_velocity": v + noise(0.02), "_heading": sim["heading"],
    }
    yaw = sim["YawRate"]
    other = {
        "VB3i_AD1": wave(37.0, 0.2, 2.5) + noise(1e-3), "VB3i_AD2": noise(1e-3),
        "VB3i_AD3": noise(1e-3), "VB3i_AD4": noise(1e-3),
        "IMU_Kalman_Filter_Status": np.full(n, 317.0), "Velocity_Quality": 0.1 + abs(noise(0.01)),
        "Temp": wave(3600.0, 2.0, 31.0), "PitchRate": noise(0.3), "RollRate": noise(0.3),
        "Z_Accel": 1.0 + noise(0.02), "YawRate": yaw, "X_Accel": sim["X_Accel"],
        "Y_Accel": sim["Y_Accel"], "True_Head": sim["True_Head"], "Slip_Angle": sim["Slip_Angle"],
        "Pitch_Ang": noise(0.2), "Roll_Ang": -sim["Y_Accel"] * 3.0 + noise(0.1),
        "Head_imu": sim["True_Head"] + noise(0.1), "Pitch_imu": noise(0.2), "Roll_imu": noise(0.2),
        "Lat_Vel": v * np.sin(np.radians(sim["Slip_Angle"])),
        "Long_Vel": v * np.cos(np.radians(sim["Slip_Angle"])),
        "Slip_FL": sim["Slip_Angle"] + 3.0, "Slip_FR": sim["Slip_Angle"] + 3.2,
        "Slip_RL": sim["Slip_Angle"] - 0.5, "Slip_RR": sim["Slip_Angle"] - 0.4,
        "Slip_COG": sim["Slip_Angle"] + 0.7, "Pos_Qual": 0.02 + abs(noise(0.005)),
        "Vel_Qual": 0.05 + abs(noise(0.01)),
        "WheelSpdFL": v * 0.99 + noise(0.1), "WheelSpdFR": v * 1.01 + noise(0.1),
        "WheelSpdRL": v * 0.99 + noise(0.1), "WheelSpdRR": v * 1.01 + noise(0.1),
        "AvgWhl_V": v + noise(0.05), "Veh_VoG_QF": np.full(n, 3.0),
        "LongAccOG": sim["X_Accel"] * g + noise(0.05), "SteeringWh": sim["Steering_Angle"],
        "SteerRate": np.gradient(sim["Steering_Angle"], 1.0 / rate),
        "BrakePress": np.clip(wave(120.0, 30.0, -20.0), 0.0, None),
        "FLWheelBra": np.clip(wave(120.0, 900.0, -600.0), 0.0, None),
        "FRWheelBra": np.clip(wave(120.0, 900.0, -600.0), 0.0, None),
        "RLWheelBra": np.clip(wave(120.0, 400.0, -250.0), 0.0, None),
        "RRWheelBra": np.clip(wave(120.0, 400.0, -250.0), 0.0, None),
        "EngineSpd": v * 60.0 + 800.0 + noise(5.0), "Throttle": np.clip(wave(90.0, 40.0, 25.0),
                                                                         0.0, 100.0),
        "Gear": np.full(n, 2.0), "CoolantT": wave(1800.0, 3.0, 88.0),
        "OilTemp": wave(2400.0, 4.0, 102.0), "OilPress": wave(60.0, 0.3, 3.8) + noise(0.02),
        "FuelLevel": 45.0 - t * 0.004, "BattVolt": 13.8 + noise(0.02),
        "AmbientT": np.full(n, 18.5), "TyreT_FL": wave(900.0, 5.0, 75.0),
        "TyreT_FR": wave(900.0, 5.0, 80.0), "TyreT_RL": wave(900.0, 5.0, 70.0),
        "TyreT_RR": wave(900.0, 5.0, 73.0), "TyreP_FL": 2.3 + t * 1e-5,
        "TyreP_FR": 2.35 + t * 1e-5,
    }
    out = [c[col] for _, col, _, _ in GPS] + [other[name] for name, _ in OTHER]
    fmt = " ".join([f for _, _, _, f in GPS] + ["%+.6E"] * len(OTHER))
    # time of day as the VBOX number HHMMSS.SSS (the simulator writes it that way already)
    return out, fmt


def write(path, sim, rate):
    cols, fmt = columns(sim, rate)
    head = ["File created on 14/12/2026 @ 12:00", "", "[header]"]
    head += [h for h, _, _, _ in GPS] + [name for name, _ in OTHER]
    head += ["", "[channel units]"] + [u for _, u in OTHER]
    head += ["", "[comments]", "Racelogic", "Log Rate (Hz) : %.2f" % rate,
             "Generated for the mathchan whole-job benchmark", "",
             "[column names]",
             " ".join([c for _, c, _, _ in GPS] + [name for name, _ in OTHER]), "", "[data]"]
    n = len(cols[0])
    block = 8192
    tmp = path + ".part"
    with open(tmp, "w", encoding="windows-1252", newline="") as out:
        out.write("\r\n".join(head) + "\r\n")
        for start in range(0, n, block):
            rows = zip(*(c[start:start + block].tolist() for c in cols))
            out.write("".join(fmt % r + "\r\n" for r in rows))
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mathchan")
    parser.add_argument("out")
    parser.add_argument("minutes", type=float)
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--offset", type=float, default=0.0)
    a = parser.parse_args()
    write(a.out, simulate(a.mathchan, a.minutes, a.offset, a.rate), a.rate)


if __name__ == "__main__":
    sys.exit(main())
