#pragma once
// A tiny deterministic parallel-for: [0, count) is cut into fixed chunks of `chunk` items; chunks
// are handed to threads, and every chunk is computed the same way whatever the thread count, so
// results never depend on it. body(begin, end) must only write its own part of the output.
//
// The threads are a persistent pool (started on first use, restarted in a forked child). A call
// made from inside a body, or while another thread is using the pool, runs its chunks on the
// calling thread: same chunks, same results.

#include <functional>

namespace rigmap {

// Threads used by rigmap: set_worker_threads(n) if n > 0 was called, else the environment
// variable RIGMAP_THREADS if it holds a positive number, else the hardware concurrency; at most
// 64, at least 1.
int worker_threads();

// Overrides the thread count (n <= 0: back to the default). For tests and the command line.
void set_worker_threads(int n);

void parallel_for_chunks(long count, long chunk, const std::function<void(long, long)>& body);

}  // namespace rigmap
