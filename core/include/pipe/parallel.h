// Deterministic parallel loops for a stage's own work (use ctx.threads() as the thread count).
// Work is cut into blocks whose boundaries depend only on the problem size, never on the thread
// count; combine per-block results in block order and a run gives bit-identical results with 1
// or 16 threads.
//
// The blocks run on the calling thread and on a process-wide pool of worker threads that is
// started once and kept (an iterative fit calls this thousands of times; starting threads each
// time cost more than small blocks). Idle workers sleep on a condition variable, never spin. A
// body that calls parallel_blocks again runs that inner loop on its own thread, in block order.
#pragma once

#include <pipe/value.h>

#include <algorithm>
#include <cstddef>

namespace pipeline {

struct BlockRange {
  std::ptrdiff_t begin = 0, end = 0;
  std::size_t index = 0;
};

inline std::size_t block_count(std::ptrdiff_t items, std::ptrdiff_t block_size) {
  return items <= 0 ? 0 : static_cast<std::size_t>((items + block_size - 1) / block_size);
}

inline namespace v0 {
namespace detail {
// Calls call(context, b) for b in [0, blocks) on the calling thread and up to workers - 1 pool
// threads; rethrows the first exception a call threw once every participating thread stopped.
PIPE_API void run_blocks(std::size_t blocks, unsigned workers, void (*call)(void*, std::size_t), void* context);
}  // namespace detail
}  // namespace v0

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
  auto call = [&](std::size_t b) { body(range(b)); };
  using Call = decltype(call);
  detail::run_blocks(
      blocks, workers, [](void* context, std::size_t b) { (*static_cast<Call*>(context))(b); }, &call);
}

}  // namespace pipeline
