#include "worker_pool.hpp"

namespace armap::tools {

WorkerPool::WorkerPool(unsigned threads) {
  for (unsigned k = 1; k < threads; ++k) helpers_.emplace_back([this] { helper(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void WorkerPool::work() {
  try {
    for (std::size_t k; (k = next_.fetch_add(1)) < n_;) (*job_)(k);
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
    next_ = n_;  // the others stop at their next k
  }
}

void WorkerPool::helper() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    work();
    std::lock_guard lock(mutex_);
    if (--working_ == 0) done_.notify_one();
  }
}

void WorkerPool::run(std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (helpers_.empty() || n <= 1) {
    for (std::size_t k = 0; k < n; ++k) fn(k);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &fn;
    n_ = n;
    next_ = 0;
    error_ = nullptr;
    working_ = static_cast<unsigned>(helpers_.size());
    ++generation_;
  }
  wake_.notify_all();
  work();
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return working_ == 0; });
    job_ = nullptr;
    error = error_;
  }
  if (error) std::rethrow_exception(error);
}

RangeRunner WorkerPool::range_runner() {
  return [this](std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
    run(n, [&](std::size_t k) { f(k, k + 1); });
  };
}

}  // namespace armap::tools
