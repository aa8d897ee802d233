// ParallelExceptions: an exception thrown inside an OpenMP loop would call std::terminate
// (and take FreeCAD down with the user's work). Every `#pragma omp parallel for` body runs
// through run(), which catches whatever the body throws, keeps the first exception and skips
// the remaining iterations; rethrow() after the loop raises it on the calling thread.
//
//   ParallelExceptions errors;
//   #pragma omp parallel for
//   for (int i = 0; i < n; ++i) errors.run([&] { ... });
//   errors.rethrow();
#pragma once
#include <atomic>
#include <exception>
#include <mutex>

namespace sspq {

class ParallelExceptions {
 public:
  template <class Body>
  void run(Body&& body) noexcept {
    if (failed_.load(std::memory_order_relaxed)) return;
    try {
      body();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      failed_.store(true, std::memory_order_relaxed);
    }
  }

  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr error_;
};

}  // namespace sspq
