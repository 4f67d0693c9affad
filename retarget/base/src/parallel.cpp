#include "base/parallel.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

namespace rigmap {
namespace {

std::atomic<int> g_override{0};

int default_threads() {
  if (const char* env = std::getenv("RIGMAP_THREADS")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end != env && *end == '\0' && n > 0) return static_cast<int>(std::min(n, 64L));
  }
  const unsigned n = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(n, 1u, 64u));
}

thread_local bool t_in_body = false;

// One job at a time: workers wait for a new generation, take chunks from a shared counter, and
// report when they have left the job.
class Pool {
 public:
  explicit Pool(int workers) {
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { loop(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }
  int workers() const { return static_cast<int>(threads_.size()); }

  // Runs chunks [0, chunks) of `work` on `helpers` pool threads and the caller.
  void run(long chunks, int helpers, const std::function<void(long)>& work) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      work_ = &work;
      chunks_ = chunks;
      next_.store(0);
      active_ = helpers;
      wanted_ = helpers;
      ++generation_;
    }
    wake_.notify_all();
    drain(work, chunks);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return active_ == 0; });
    work_ = nullptr;
  }

 private:
  void drain(const std::function<void(long)>& work, long chunks) {
    t_in_body = true;
    for (long c = next_++; c < chunks; c = next_++) work(c);
    t_in_body = false;
  }

  void loop() {
    long seen = 0;
    for (;;) {
      const std::function<void(long)>* work = nullptr;
      long chunks = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || (generation_ != seen && wanted_ > 0); });
        if (stop_) return;
        seen = generation_;
        --wanted_;
        work = work_;
        chunks = chunks_;
      }
      drain(*work, chunks);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (--active_ == 0) done_.notify_one();
      }
    }
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(long)>* work_ = nullptr;
  long chunks_ = 0;
  long generation_ = 0;
  int active_ = 0, wanted_ = 0;
  bool stop_ = false;
  std::atomic<long> next_{0};
};

std::mutex g_pool_mutex;  // held by the one caller using the pool
Pool* g_pool = nullptr;   // grown on demand, never shrunk; leaked at exit (threads wait idle)

void forget_pool_in_child() {
  // The pool's threads do not exist in a forked child: start a new one there when needed.
  g_pool = nullptr;
  new (&g_pool_mutex) std::mutex();
}

Pool* pool_with(int workers) {
  static const bool registered = [] {
    pthread_atfork(nullptr, nullptr, forget_pool_in_child);
    return true;
  }();
  (void)registered;
  if (!g_pool || g_pool->workers() < workers) {
    delete g_pool;
    g_pool = new Pool(workers);
  }
  return g_pool;
}

}  // namespace

int worker_threads() {
  const int o = g_override.load();
  if (o > 0) return std::min(o, 64);
  static const int n = default_threads();
  return n;
}

void set_worker_threads(int n) { g_override.store(n > 0 ? n : 0); }

void parallel_for_chunks(long count, long chunk, const std::function<void(long, long)>& body) {
  if (count <= 0) return;
  chunk = std::max(1L, chunk);
  const long chunks = (count + chunk - 1) / chunk;
  const std::function<void(long)> work = [&](long c) {
    body(c * chunk, std::min(count, (c + 1) * chunk));
  };
  const int threads = static_cast<int>(std::min<long>(worker_threads(), chunks));
  std::unique_lock<std::mutex> lock(g_pool_mutex, std::defer_lock);
  if (threads <= 1 || t_in_body || !lock.try_lock()) {
    const bool outer = t_in_body;
    t_in_body = true;
    for (long c = 0; c < chunks; ++c) work(c);
    t_in_body = outer;
    return;
  }
  pool_with(threads - 1)->run(chunks, threads - 1, work);
}

}  // namespace rigmap
