#pragma once

#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <unistd.h>

// libgomp reads OMP_NUM_THREADS when it is loaded, before main, so setting it in main is too
// late: a benchmark that wants muparser's bulk mode on one core, like every other contestant,
// calls this first thing in main. It restarts the program with OMP_NUM_THREADS=1 unless that
// is already set, and returns false only when the restart failed.
inline bool run_on_one_core(char** argv, const char* program) {
  const char* threads = std::getenv("OMP_NUM_THREADS");
  if (threads != nullptr && std::string_view(threads) == "1") return true;
  setenv("OMP_NUM_THREADS", "1", 1);
  execv("/proc/self/exe", argv);
  std::fprintf(stderr, "%s: cannot restart itself with OMP_NUM_THREADS=1\n", program);
  return false;
}
