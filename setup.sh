#!/usr/bin/env bash
# Sets up mathchan on Debian 12: installs the missing Debian packages, configures and builds.
#   ./setup.sh         set up, then run the demo job on the bundled default input
#   ./setup.sh test    set up, then run the whole test suite
#   ./setup.sh build   set up only
#   ./setup.sh bench   set up with the benchmarks and their optional Debian packages (python3-numpy,
#                      python3-pandas, python3-scipy), then run them (docs/performance.md)
#   ./setup.sh sanitize          also build the suite with ASan + UBSan (preset asan, build-asan)
#                                and run it there
#   ./setup.sh fuzz [SECONDS]    also build the libFuzzer targets with clang (preset fuzz) and
#                                run each for SECONDS (default 600); see docs/reliability.md
# Environment: BUILD_DIR (default: build), BUILD_TYPE (default: Release), JOBS (default: nproc).
set -euo pipefail

cd "$(dirname "$0")"
mode="${1:-demo}"
build_dir="${BUILD_DIR:-build}"
build_type="${BUILD_TYPE:-Release}"
jobs="${JOBS:-$(nproc)}"

packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libmuparser-dev liblua5.4-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev libfast-float-dev
  libgtest-dev libgmock-dev libbenchmark-dev libxsimd-dev
  libplplot-dev plplot-driver-cairo fonts-dejavu-core libpng-dev libssl-dev
  nodejs chromium
)
# npm ships inside some nodejs builds; Debian packages it on its own.
command -v npm >/dev/null 2>&1 || packages+=(npm)
# Only the benchmarks need these: the pandas/numpy/scipy side of the comparisons.
cmake_options=()
if [ "$mode" = bench ]; then
  packages+=(python3-numpy python3-pandas python3-scipy)
  cmake_options+=(-DMATHCHAN_BUILD_BENCHMARKS=ON -DPython3_EXECUTABLE=/usr/bin/python3)
fi
# libFuzzer and clang's sanitizer runtimes, only for the fuzzing build.
if [ "$mode" = fuzz ]; then packages+=(clang libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# The report's charting library (inlined into the binary) and the browser driver for its test.
if [ ! -d engine/report/node_modules ]; then
  (cd engine/report && npm ci --no-audit --no-fund >&2)
fi

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" "${cmake_options[@]}" >&2
cmake --build "$build_dir" -j "$jobs" >&2

case "$mode" in
  demo)
    echo "setup: built $build_dir/bin/mathchan; demo: UN R79 6.3.2 trailer circle on the bundled simulated log" >&2
    "$build_dir/bin/mathchan" run scripts/ece_r79_trailer_circle.lua "$build_dir/examples/un_r79_trailer.vbo"
    ;;
  test)
    ctest --test-dir "$build_dir" -j "$jobs" --output-on-failure
    ;;
  build) ;;
  bench)
    # Timings, never pass/fail; the machine should be otherwise idle.
    "$build_dir/bin/log_read_bench"
    "$build_dir/bin/expression_bench" 10000000 5
    "$build_dir/bin/graph_bench" --benchmark_min_time=0.1 --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true
    /usr/bin/python3 tests/bench/signal_bench_scipy.py "$build_dir/bin/signal_bench"
    /usr/bin/python3 tests/bench/whole_job.py "$build_dir"
    ;;
  sanitize)
    cmake --preset asan >&2
    cmake --build --preset asan -j "$jobs" >&2
    ctest --preset asan -j "$jobs"
    ;;
  fuzz)
    tests/fuzz/run_fuzzers.sh "${2:-600}"
    ;;
  *)
    echo "setup: unknown mode '$mode'; use demo, test, build, bench, sanitize or fuzz" >&2
    exit 2
    ;;
esac
