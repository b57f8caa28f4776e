// Deterministic parallel loops for a stage's own work (use ctx.threads() as the thread count).
// Work is cut into blocks whose boundaries depend only on the problem size, never on the thread
// count; combine per-block results in block order and a run gives bit-identical results with 1
// or 16 threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pipeline {

struct BlockRange {
  std::ptrdiff_t begin = 0, end = 0;
  std::size_t index = 0;
};

inline std::size_t block_count(std::ptrdiff_t items, std::ptrdiff_t block_size) {
  return items <= 0 ? 0 : static_cast<std::size_t>((items + block_size - 1) / block_size);
}

// Calls body(BlockRange) for every block of [0, items), on up to `threads` threads. The first
// exception thrown by a body is rethrown on the calling thread after all workers stopped.
template <class Body>
void parallel_blocks(std::ptrdiff_t items, std::ptrdiff_t block_size, unsigned threads, Body&& body) {
  const std::size_t blocks = block_count(items, block_size);
  auto range = [&](std::size_t b) {
    const std::ptrdiff_t begin = static_cast<std::ptrdiff_t>(b) * block_size;
    return BlockRange{begin, std::min(items, begin + block_size), b};
  };
  const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), blocks));
  if (workers <= 1) {
    for (std::size_t b = 0; b < blocks; ++b) body(range(b));
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t b; (b = next.fetch_add(1)) < blocks;) {
      try {
        body(range(b));
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = blocks;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace pipeline
