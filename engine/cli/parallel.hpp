#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace mathchan::cli {

/// Worker threads for `--jobs N`: N itself, or the hardware concurrency when N is 0.
[[nodiscard]] inline unsigned job_count(unsigned requested) {
  if (requested > 0) return requested;
  return std::max(1U, std::thread::hardware_concurrency());
}

/// Threads one log's reader may use while `jobs` threads process `items` logs: the threads no
/// other log of the batch needs, at least 1, so a batch never runs more than `jobs` parsing
/// threads (`--jobs 1` reads on one thread; one log on two jobs reads on two).
[[nodiscard]] inline unsigned reader_threads(unsigned jobs, std::size_t items) {
  const std::size_t at_once = std::max<std::size_t>(1, std::min<std::size_t>(jobs, items));
  return std::max(1U, jobs / static_cast<unsigned>(at_once));
}

/// Calls `work(i)` for i = 0..count-1 on up to `jobs` threads, each index once; the caller
/// keeps results by index, so the order of the output never depends on the scheduling. An
/// exception escaping `work` stops the rest from starting and is rethrown here (the one of
/// the lowest index).
inline void for_each_index(std::size_t count, unsigned jobs,
                           const std::function<void(std::size_t)>& work) {
  const auto threads = static_cast<std::size_t>(std::max(1U, jobs));
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto worker = [&]() {
    for (std::size_t i = next++; i < count && !failed; i = next++) {
      try {
        work(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  if (threads == 1 || count <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < std::min(threads, count); ++t) pool.emplace_back(worker);
    for (auto& thread : pool) thread.join();
  }
  for (auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace mathchan::cli
