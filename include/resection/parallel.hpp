#pragma once
/// \file parallel.hpp
/// The library's thread pool: parallel_for() over independent indices, on standard-library
/// threads (solve_batch(), simulate(), and resect's images).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace resection {

/// Calls f(i) for i = 0 … count − 1 on `threads` threads (≤ 1: on the calling thread), each
/// taking the next chunk of indices from a shared counter (guided: the chunks shrink as the
/// work runs out), so that uneven problems and uneven threads balance.
/// The calls for different i must be independent. An exception thrown by f stops the loop and
/// is rethrown on the calling thread. When fewer threads can be created than asked for, the
/// loop runs on those that could (never fewer than the calling thread).
template <class F>
void parallel_for(std::size_t count, int threads, F&& f) {
  if (threads <= 1 || count < 2) {
    for (std::size_t i = 0; i < count; ++i) f(i);
    return;
  }
  const std::size_t workers = std::min<std::size_t>(std::size_t(threads), count);
  // Guided chunks: a quarter of each worker's share of what is left, at least
  // count / (256·workers) (and 1): large ones first (few atomic operations), then smaller
  // and smaller, so that the workers finish within about one small chunk of each other.
  const std::size_t min_chunk = std::max<std::size_t>(1, count / (256 * workers));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    try {
      for (;;) {
        std::size_t begin = next.load(std::memory_order_relaxed);
        std::size_t size = 0;
        do {
          if (begin >= count || stop.load(std::memory_order_relaxed)) return;
          size = std::max(min_chunk, (count - begin) / (4 * workers));
        } while (!next.compare_exchange_weak(begin, begin + size));
        const std::size_t end = std::min(count, begin + size);
        for (std::size_t i = begin; i < end; ++i) f(i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  // A thread that cannot be created (std::system_error: the process or user limit, no
  // memory for a stack) is not an error: the loop runs on the threads that exist, at least
  // the calling one. Every started thread is joined before this returns or rethrows.
  std::vector<std::thread> pool;
  try {
    pool.reserve(workers - 1);
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  } catch (const std::exception&) {
    // fewer workers: `work` takes chunks from the shared counter, so none is lost
  }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// The number of hardware threads (at least 1).
inline int hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : int(n);
}

}  // namespace resection
