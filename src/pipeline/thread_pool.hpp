// jointdyn/pipeline/thread_pool.hpp: run n independent tasks over a fixed number of threads, the
// calling thread included. Tasks are taken in index order; the first task that throws stops the
// run (no task starts after it) and, once every running task has returned, the exception of the
// lowest index is rethrown.
#pragma once
#include <cstddef>
#include <functional>

namespace jointdyn::pipeline {

//! Calls task(i) for i in [0, n) on `threads` threads (>= 1; the caller is one of them). After
//! each task that returns, done(i, count) runs with count = tasks finished so far; the done
//! calls are serialized (one at a time), so done may print or update shared state.
void parallel_for(size_t n, int threads, const std::function<void(size_t)>& task,
                  const std::function<void(size_t i, size_t count)>& done = {});

}  // namespace jointdyn::pipeline
