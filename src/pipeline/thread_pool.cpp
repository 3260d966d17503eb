// jointdyn/pipeline/thread_pool.cpp
#include "pipeline/thread_pool.hpp"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace jointdyn::pipeline {

void parallel_for(size_t n, int threads, const std::function<void(size_t)>& task,
                  const std::function<void(size_t, size_t)>& done) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  size_t count = 0;
  auto worker = [&]() {
    for (;;) {
      if (stop.load()) return;
      const size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
        stop.store(true);
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      ++count;
      if (done) done(i, count);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (size_t i = 0; i < n; ++i)
    if (errors[i]) std::rethrow_exception(errors[i]);
}

}  // namespace jointdyn::pipeline
