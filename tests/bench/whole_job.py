#!/usr/bin/env python3
"""Whole-job comparison: the mathchan command line against the same work in pandas/numpy/scipy
(whole_job_pandas.py), in one run, on one generated VBOX 3i style log (vbox_log.py: 76 channels
at 100 Hz, 1 hour by default).

Every measurement is a whole process started from here, mathchan and pandas alternating
(A B A B ...), timed on the wall clock, with its peak resident memory from wait4(); the ratio is
taken pair by pair and its median printed. Jobs:

  load    mathchan info LOG                 | pandas.read_csv of [data] + a summary
          (also mathchan info pinned to one core with taskset, for the one-core load speed)
  radius  mathchan run radius_job.lua LOG   | the app note's radius channels, the Measure table
          (racelogic_radius_of_turn.ch, Measure over a window, write .vbo)
  filter  mathchan eval LOG -c filter_job.ch | filtfilt Butterworth + gradient + one-antenna
          sideslip, summary of each

then the scaling runs: the radius job on the first 1, 4 and 16 minutes of the log (time per
sample should not change), and `mathchan measure` of 8 logs of 4 minutes with --jobs 1 against
--jobs 2. Before timing, the outputs of both sides are compared (Measure values, a few written
samples, summaries): the script stops if they disagree.

Usage: tests/bench/whole_job.py BUILD_DIR [--minutes 60] [--runs 5] [--work DIR]
       [--skip-scaling]
Needs Debian's python3-numpy, python3-pandas, python3-scipy (and util-linux taskset).
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
RADIUS_CH = os.path.join(SOURCE, "channels", "racelogic_radius_of_turn.ch")
FILTER_CH = os.path.join(HERE, "filter_job.ch")
RADIUS_LUA = os.path.join(HERE, "radius_job.lua")
PANDAS = os.path.join(HERE, "whole_job_pandas.py")
MEASURED = ["velocity", "YawRate", "angle_A", "radius_b", "radius_a"]
WINDOW = (60.0, 200.0)     # Measure window (s), inside the steady circle
ANCHOR = (1.0, 9.0)        # straight for the sideslip anchor (s)
COLUMNS = 76


class Timed:
    """Runs a command and records wall time, CPU time and peak memory from wait4()."""

    def __init__(self, name, cmd, out_path=None):
        self.name, self.cmd, self.out_path = name, cmd, out_path
        self.wall, self.cpu, self.peak = [], [], []

    def once(self):
        out = open(self.out_path, "wb") if self.out_path else subprocess.DEVNULL
        try:
            start = time.perf_counter()
            proc = subprocess.Popen(self.cmd, stdout=out, stderr=subprocess.DEVNULL)
            _, status, usage = os.wait4(proc.pid, 0)
            wall = time.perf_counter() - start
        finally:
            if self.out_path:
                out.close()
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            sys.exit(f"failed ({proc.returncode}): {' '.join(self.cmd)}")
        self.wall.append(wall)
        self.cpu.append(usage.ru_utime + usage.ru_stime)
        self.peak.append(usage.ru_maxrss / 1024.0)
        return wall


def load():
    return "load %.2f %.2f %.2f" % os.getloadavg()


def alternate(a, b, runs):
    """A B A B ...; returns the per-pair ratios B/A (how many times faster A is)."""
    ratios = []
    for _ in range(runs):
        ta = a.once()
        tb = b.once()
        ratios.append(tb / ta)
    return ratios


def med(xs):
    return statistics.median(xs)


BUSY_LOOP = "x = 0\nfor i in range(20_000_000):\n    x += i * i\n"


def machine_parallelism(runs=3):
    """How much two CPU-bound processes gain over one on this machine: the ceiling of any
    --jobs 2 speed-up (2.0 on two free cores; less on shared or hyper-threaded ones)."""
    cmd = [sys.executable, "-c", BUSY_LOOP]
    gains = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(cmd, check=True)
        alone = time.perf_counter() - start
        start = time.perf_counter()
        procs = [subprocess.Popen(cmd) for _ in range(2)]
        for proc in procs:
            proc.wait()
        together = time.perf_counter() - start
        gains.append(2.0 * alone / together)
    return med(gains)


def report(a, b, ratios, extra=""):
    print(f"  {a.name:<34} median {med(a.wall):7.3f} s  (min {min(a.wall):.3f}, max "
          f"{max(a.wall):.3f})  cpu {med(a.cpu):6.2f} s  peak {max(a.peak):7.1f} MiB")
    print(f"  {b.name:<34} median {med(b.wall):7.3f} s  (min {min(b.wall):.3f}, max "
          f"{max(b.wall):.3f})  cpu {med(b.cpu):6.2f} s  peak {max(b.peak):7.1f} MiB")
    print(f"  ratio pandas/mathchan (pairwise median) {med(ratios):.2f}x  "
          f"(min {min(ratios):.2f}, max {max(ratios):.2f}); cpu time {med(b.cpu) / med(a.cpu):.2f}x"
          f"{extra}  [{load()}]")


def cut(big, path, minutes, offset_minutes=0.0, rate=100.0):
    """The header of `big` and `minutes` of its rows from `offset_minutes` on."""
    first = int(offset_minutes * 60 * rate)
    count = int(minutes * 60 * rate)
    with open(big, "rb") as src, open(path, "wb") as dst:
        for line in src:
            dst.write(line)
            if line.strip().lower() == b"[data]":
                break
        for i, line in enumerate(src):
            if i >= first + count:
                break
            if i >= first:
                dst.write(line)


def close(a, b, rel=1e-6, what=""):
    if a is None or b is None:
        ok = a is None and b is None
    else:
        ok = abs(a - b) <= rel * max(1.0, abs(a), abs(b))
    if not ok:
        sys.exit(f"outputs differ: {what}: mathchan {a} vs pandas {b}")


def vbo_rows(path, picks):
    """{row index: {column: value}} for a few data rows of a .vbo."""
    names, out = None, {}
    with open(path, "rb") as f:
        lines = iter(f)
        for line in lines:
            text = line.decode("cp1252").strip()
            if text.lower() == "[column names]":
                names = next(lines).decode("cp1252").split()
            if text.lower() == "[data]":
                break
        for i, line in enumerate(lines):
            if i in picks:
                out[i] = dict(zip(names, map(float, line.split())))
    return out


def check_equivalent(mathchan, log, work):
    """Both sides give the same numbers (run once, untimed)."""
    j = lambda path: json.load(open(path))  # noqa: E731
    # load
    subprocess.run([mathchan, "info", "--json", log], check=True,
                   stdout=open(f"{work}/m_info.json", "w"))
    subprocess.run([sys.executable, PANDAS, "load", log], check=True,
                   stdout=open(f"{work}/p_load.json", "w"))
    m, p = j(f"{work}/m_info.json")[0], j(f"{work}/p_load.json")
    assert m["samples"] == p["rows"], (m["samples"], p["rows"])
    assert sum(not c["derived"] for c in m["channels"]) == p["columns"] == COLUMNS
    close(m["duration_s"], p["duration_s"], 1e-9, "duration")
    # radius: Measure table and written samples
    subprocess.run([mathchan, "measure", log, "-c", RADIUS_CH, "--from", str(WINDOW[0]),
                    "--to", str(WINDOW[1]), "--channels", ",".join(MEASURED), "--json"],
                   check=True, stdout=open(f"{work}/m_measure.json", "w"))
    subprocess.run([sys.executable, PANDAS, "radius", log, str(WINDOW[0]), str(WINDOW[1]),
                    f"{work}/p_out.vbo"], check=True, stdout=open(f"{work}/p_radius.json", "w"))
    subprocess.run([mathchan, "-q", "run", RADIUS_LUA, log, "--set", f"channels={RADIUS_CH}",
                    "--set", f"from={WINDOW[0]}", "--set", f"to={WINDOW[1]}", "--set",
                    f"out={work}/m_out.vbo"], check=True, stdout=subprocess.DEVNULL)
    mm = {c["channel"]: c for c in j(f"{work}/m_measure.json")["logs"][0]["channels"]}
    pm = j(f"{work}/p_radius.json")["channels"]
    for name in MEASURED:
        for stat in ("start", "end", "max", "min", "average", "sigma", "count", "duration"):
            close(mm[name][stat], pm[name][stat], 1e-9, f"measure {name} {stat}")
    picks = {0, 12345, m["samples"] // 2, m["samples"] - 1}
    a, b = vbo_rows(f"{work}/m_out.vbo", picks), vbo_rows(f"{work}/p_out.vbo", picks)
    assert len(a) == len(b) == len(picks), (len(a), len(b))
    for i in picks:
        for name in ("time", "velocity", "YawRate", "True_Head", "angle_A", "radius_b",
                     "radius_a"):
            close(a[i][name], b[i][name], 1e-9, f"written row {i} {name}")
    # filter
    subprocess.run([mathchan, "eval", log, "-c", FILTER_CH, "--json"], check=True,
                   stdout=open(f"{work}/m_filter.json", "w"))
    subprocess.run([sys.executable, PANDAS, "filter", log, str(ANCHOR[0]), str(ANCHOR[1])],
                   check=True, stdout=open(f"{work}/p_filter.json", "w"))
    mf = {c["name"]: c for c in j(f"{work}/m_filter.json")}
    pf = j(f"{work}/p_filter.json")
    for name in ("yaw_rate_f", "yaw_acceleration", "sideslip"):
        for stat in ("valid", "min", "max", "mean"):
            close(mf[name][stat], pf[name][stat], 1e-7, f"filter {name} {stat}")
    print(f"outputs agree: samples, duration, Measure of {', '.join(MEASURED)} (1e-9), written "
          f"rows {sorted(picks)} (1e-9), filter/derivative/sideslip summaries (1e-7)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("--minutes", type=float, default=60.0)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--work", help="folder for the generated logs (kept; default: temporary)")
    parser.add_argument("--skip-scaling", action="store_true")
    a = parser.parse_args()
    mathchan = os.path.join(os.path.abspath(a.build), "bin", "mathchan")
    py = sys.executable
    work = a.work or tempfile.mkdtemp(prefix="mathchan-whole-job-")
    os.makedirs(work, exist_ok=True)
    try:
        log = os.path.join(work, f"vbox3i_{a.minutes:g}min.vbo")
        if not os.path.exists(log):
            print(f"generating {log} ...", flush=True)
            subprocess.run([py, os.path.join(HERE, "vbox_log.py"), mathchan, log,
                            str(a.minutes)], check=True)
        size_mb = os.path.getsize(log) / 2**20
        rows = int(a.minutes * 60 * 100)
        values_mb = 8.0 * rows * COLUMNS / 2**20
        limit_mb = 1.3 * values_mb + 50.0
        print(f"log: {size_mb:.1f} MiB, {rows} rows x {COLUMNS} channels; values as doubles "
              f"{values_mb:.1f} MiB, memory limit 1.3 x values + 50 MiB = {limit_mb:.1f} MiB")
        print(f"machine: {os.cpu_count()} cores; {load()}; {a.runs} alternating pairs per job")
        check_equivalent(mathchan, log, work)
        subprocess.run(["cat", log], stdout=subprocess.DEVNULL, check=True)  # page cache

        print("\njob 1: load")
        m = Timed("mathchan info", [mathchan, "info", "--json", log])
        m1 = Timed("mathchan info, one core (taskset)",
                   ["taskset", "-c", "0", mathchan, "info", "--json", log])
        p = Timed("pandas read_csv", [py, PANDAS, "load", log])
        ratios = alternate(m, p, a.runs)
        alternate(m1, m, a.runs)
        report(m, p, ratios)
        print(f"  load speed (whole process, wall): {size_mb / med(m.wall):.0f} MiB/s on two "
              f"cores, {size_mb / med(m1.wall):.0f} MiB/s on one core; pandas "
              f"{size_mb / med(p.wall):.0f} MiB/s")

        print("\njob 2: load + radius channels + Measure + write .vbo")
        m = Timed("mathchan run radius_job.lua",
                  [mathchan, "-q", "run", RADIUS_LUA, log, "--set", f"channels={RADIUS_CH}",
                   "--set", f"from={WINDOW[0]}", "--set", f"to={WINDOW[1]}", "--set",
                   f"out={work}/m_out.vbo"])
        p = Timed("pandas + numpy.savetxt",
                  [py, PANDAS, "radius", log, str(WINDOW[0]), str(WINDOW[1]),
                   f"{work}/p_out.vbo"])
        report(m, p, alternate(m, p, a.runs))

        print("\njob 3: load + filtfilt + derivative + one-antenna sideslip")
        m = Timed("mathchan eval filter_job.ch", [mathchan, "eval", log, "-c", FILTER_CH,
                                                  "--json"])
        p = Timed("pandas + scipy filtfilt", [py, PANDAS, "filter", log, str(ANCHOR[0]),
                                              str(ANCHOR[1])])
        report(m, p, alternate(m, p, a.runs))
        print(f"\npeak memory limit for this log: {limit_mb:.1f} MiB (values {values_mb:.1f} MiB)")

        if a.skip_scaling:
            return
        print("\nscaling: job 2 on the first 1, 4, 16 minutes (and all) of the log")
        for minutes in (1, 4, 16):
            part = os.path.join(work, f"part_{minutes}min.vbo")
            cut(log, part, minutes)
            m = Timed(f"mathchan {minutes:>2} min",
                      [mathchan, "-q", "run", RADIUS_LUA, part, "--set",
                       f"channels={RADIUS_CH}", "--set", f"from={WINDOW[0] * minutes / 16}",
                       "--set", f"to={WINDOW[1] * minutes / 16}", "--set",
                       f"out={work}/m_part.vbo"])
            p = Timed(f"pandas {minutes:>2} min",
                      [py, PANDAS, "radius", part, str(WINDOW[0] * minutes / 16),
                       str(WINDOW[1] * minutes / 16), f"{work}/p_part.vbo"])
            ratios = alternate(m, p, max(3, a.runs))
            n = minutes * 6000
            report(m, p, ratios, f"; mathchan {med(m.wall) / n * 1e6:.2f} us/sample, pandas "
                                 f"{med(p.wall) / n * 1e6:.2f} us/sample")

        print("\nbatch: job 2 without the write on 8 logs of 4 minutes (run --each), --jobs 2 "
              "against --jobs 1")
        parts = []
        for k in range(8):
            part = os.path.join(work, f"batch_{k}.vbo")
            cut(log, part, 4, offset_minutes=4 * k)
            parts.append(part)
        cmd = [mathchan, "-q", "run", RADIUS_LUA, *parts, "--each", "--set",
               f"channels={RADIUS_CH}", "--set", f"from={WINDOW[0]}", "--set",
               f"to={WINDOW[1]}", "--jobs"]
        two = Timed("mathchan run --each --jobs 2", cmd + ["2"])
        one = Timed("mathchan run --each --jobs 1", cmd + ["1"])
        core = Timed("mathchan run --each, one core", ["taskset", "-c", "0", *cmd, "2"])
        ratios = alternate(two, one, max(3, a.runs))
        core_ratios = alternate(two, core, max(3, a.runs))
        for t in (two, one, core):
            print(f"  {t.name:<34} median {med(t.wall):7.3f} s  (min {min(t.wall):.3f}, max "
                  f"{max(t.wall):.3f})  cpu {med(t.cpu):6.2f} s  peak {max(t.peak):7.1f} MiB")
        print(f"  speed-up of --jobs 2 over --jobs 1 (pairwise median) {med(ratios):.2f}x  (min "
              f"{min(ratios):.2f}, max {max(ratios):.2f})")
        print(f"  speed-up of two cores over one core (taskset) {med(core_ratios):.2f}x  (min "
              f"{min(core_ratios):.2f}, max {max(core_ratios):.2f})  [{load()}]")
        print(f"  the machine itself: two busy-loop processes do {machine_parallelism():.2f}x the "
              f"work of one in the same time (2.00x on two free cores)  [{load()}]")
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
