#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset 'fuzz', clang) and runs each for a set time.
#   tests/fuzz/run_fuzzers.sh [SECONDS] [TARGET...]
# SECONDS per target (default 600); TARGETs from: log_reader channel_file expression lua_script
# (default all). Each target runs in one process (one core), starting from tests/fuzz/corpus/
# <target>/. New inputs that reach new code are merged into that folder (at most 8 KB each);
# every crash, leak, timeout or out-of-memory input is copied into tests/fuzz/crashes/<target>/,
# where ctest replays it from then on (FuzzReplay.*).
# Exit status 1 when a target found something. Environment: BUILD_DIR (default build-fuzz).
set -euo pipefail

cd "$(dirname "$0")/../.."
seconds="${1:-600}"
shift || true
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(log_reader channel_file expression lua_script)
build_dir="${BUILD_DIR:-build-fuzz}"
fuzz_dir=tests/fuzz

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake --preset fuzz -B "$build_dir" "${launcher[@]}" >&2
cmake --build "$build_dir" -j "${JOBS:-$(nproc)}" --target "${targets[@]/%/_fuzzer}" >&2

max_len() {
  case "$1" in
    log_reader) echo 8192 ;;
    expression) echo 512 ;;
    *) echo 4096 ;;
  esac
}

# The targets write scratch files (a log and its copies, written atomically with fsync): on a
# memory file system that costs nothing.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
found=0
for target in "${targets[@]}"; do
  work="$build_dir/fuzz/$target"
  rm -rf "$work"
  mkdir -p "$work/new" "$work/artifacts" "$fuzz_dir/corpus/$target" "$fuzz_dir/crashes/$target"
  dict=()
  [ -f "$fuzz_dir/$target.dict" ] && dict=(-dict="$fuzz_dir/$target.dict")
  echo "fuzz: $target for ${seconds} s" >&2
  status=0
  # One child process at a time (-fork=1) that goes on after a finding, so one run collects them
  # all.
  "$build_dir/bin/${target}_fuzzer" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len="$(max_len "$target")" -print_final_stats=1 "${dict[@]}" \
    -artifact_prefix="$work/artifacts/" "$work/new" "$fuzz_dir/corpus/$target" \
    > "$work/log.txt" 2>&1 || status=$?
  grep -E "^#[0-9]+: cov:" "$work/log.txt" | tail -n 1 >&2 || true
  # Keep only the new inputs that reach code the stored corpus does not (edges, not hit counts,
  # so the stored corpus stays small).
  "$build_dir/bin/${target}_fuzzer" -merge=1 -use_counters=0 -use_value_profile=0 -timeout=10 \
    -max_len="$(max_len "$target")" \
    "$fuzz_dir/corpus/$target" "$work/new" > "$work/merge.txt" 2>&1 || true
  for artifact in "$work"/artifacts/*; do
    [ -e "$artifact" ] || continue
    cp "$artifact" "$fuzz_dir/crashes/$target/"
    echo "fuzz: $target: $(basename "$artifact") kept in $fuzz_dir/crashes/$target/" >&2
    found=1
  done
  if [ "$status" -ne 0 ]; then
    found=1
    echo "fuzz: $target stopped with status $status; see $work/log.txt" >&2
    tail -n 40 "$work/log.txt" >&2
  fi
done
exit "$found"
