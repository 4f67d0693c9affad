#pragma once
// A tiny deterministic parallel-for: [0, count) is cut into fixed chunks of `chunk` items; chunks
// are handed to threads, and every chunk is computed the same way whatever the thread count, so
// results never depend on it. body(begin, end) must only write its own part of the output.

#include <functional>

namespace retarget {

// Threads used by retarget/ (hardware concurrency, at most 8; at least 1).
int worker_threads();

void parallel_for_chunks(long count, long chunk, const std::function<void(long, long)>& body);

}  // namespace retarget
