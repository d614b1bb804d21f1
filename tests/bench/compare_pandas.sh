#!/usr/bin/env bash
# Whole-process comparison on one generated VBO-like file: 'mathchan info' (read_log, all
# cores) against pandas.read_csv (Debian's python3-pandas) reading the same [data] rows.
# Usage: tests/bench/compare_pandas.sh BUILD_DIR [MB]   (prints seconds, MB/s, peak MB, ratio)
set -euo pipefail
build="${1:?usage: compare_pandas.sh BUILD_DIR [MB]}"
mb="${2:-64}"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
file="$dir/big.vbo"
/usr/bin/python3 - "$file" "$mb" <<'PY'
import random, sys
path, mb = sys.argv[1], float(sys.argv[2])
random.seed(42)
head = ["File created on 01/03/2016 @ 14:26", "", "[header]", "satellites", "time", "latitude",
        "longitude", "velocity kmh", "heading", "height", "vertical velocity m/s",
        "long accel g", "lat accel g"] + [f"Channel_{i}" for i in range(10)] + \
       ["", "[channel units]"] + ["g"] * 10 + ["", "[column names]",
        "sats time lat long velocity heading height vert-vel Longacc Latacc " +
        " ".join(f"Channel_{i}" for i in range(10)), "", "[data]"]
with open(path, "w", newline="") as out:
    out.write("\r\n".join(head) + "\r\n")
    size, tod, u = 0, 36000.0, random.uniform
    while size < mb * 2**20:
        rows = []
        for _ in range(4096):
            tod += 0.01
            w = int(tod)
            t = f"{w // 3600:02}{w // 60 % 60:02}{w % 60:02}.{int((tod - w) * 100 + 0.5) % 100:02}"
            r = (f"012 {t} {3141.68909263 + u(-1, 1) * 0.01:+013.8f} "
                 f"{99.51333601 + u(-1, 1) * 0.01:+013.8f} {50 + 50 * u(-1, 1):07.3f} "
                 f"{180 + 179 * u(-1, 1):06.2f} {181.5 + u(-1, 1):+09.2f} {u(-1, 1):+08.2f} "
                 f"{u(-1, 1):+08.2f} {u(-1, 1):+08.2f} " +
                 " ".join(f"{u(-1, 1) * 1e-2:+.6E}" for _ in range(10)))
            rows.append(r)
        text = "\r\n".join(rows) + "\r\n"
        out.write(text)
        size += len(text)
PY
skip=$(grep -n -m1 '^\[data\]' "$file" | cut -d: -f1)
bytes=$(stat -c %s "$file")
cat "$file" >/dev/null  # page cache warm for both
measure() {  # prints "seconds peak_kB"
  /usr/bin/time -f "%e %M" -o "$dir/time" "$@" >/dev/null
  cat "$dir/time"
}
read -r m_s m_kb < <(measure "$build/bin/mathchan" info --json "$file")
read -r p_s p_kb < <(measure /usr/bin/python3 -c "import pandas, sys
pandas.read_csv(sys.argv[1], sep=' ', header=None, skiprows=$skip, engine='c')" "$file")
/usr/bin/python3 - "$bytes" "$m_s" "$m_kb" "$p_s" "$p_kb" <<'PY'
import sys
b, ms, mk, ps, pk = int(sys.argv[1]), *map(float, sys.argv[2:])
mb = b / 2**20
print(f"file: {mb:.1f} MB")
print(f"mathchan info:     {ms:6.2f} s  {mb / ms:7.1f} MB/s  peak {mk / 1024:7.1f} MB")
print(f"pandas.read_csv:   {ps:6.2f} s  {mb / ps:7.1f} MB/s  peak {pk / 1024:7.1f} MB")
print(f"ratio (pandas time / mathchan time): {ps / ms:.2f}x")
PY
