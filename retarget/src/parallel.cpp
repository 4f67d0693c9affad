#include "retarget/parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace retarget {

int worker_threads() {
  unsigned n = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(n, 1u, 8u));
}

void parallel_for_chunks(long count, long chunk, const std::function<void(long, long)>& body) {
  if (count <= 0) return;
  chunk = std::max(1L, chunk);
  const long chunks = (count + chunk - 1) / chunk;
  const int threads = static_cast<int>(std::min<long>(worker_threads(), chunks));
  std::atomic<long> next{0};
  auto work = [&]() {
    for (long c = next++; c < chunks; c = next++) {
      body(c * chunk, std::min(count, (c + 1) * chunk));
    }
  };
  if (threads <= 1) {
    work();
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace retarget
