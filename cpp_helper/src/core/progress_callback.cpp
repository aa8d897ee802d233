#include "progress_callback.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace sspq {

using Clock = std::chrono::steady_clock;

struct Progress::Shared {
  ProgressCallback callback;
  std::string call;
  double interval;  // seconds
  Clock::time_point last_call;
  bool called = false;
  double largest = 0.0;  // the largest share reported so far
};

Progress::Progress(ProgressCallback callback, std::string call, double interval_seconds) {
  if (!callback) return;
  if (!std::isfinite(interval_seconds) || interval_seconds < 0.0)
    throw std::invalid_argument("the progress interval must be a finite number of seconds >= 0");
  shared_ = std::make_shared<Shared>();
  shared_->callback = std::move(callback);
  shared_->call = std::move(call);
  shared_->interval = interval_seconds;
}

Progress Progress::part(double begin, double end) const {
  Progress p = *this;
  const double span = end_ - begin_, b = std::clamp(begin, 0.0, 1.0);
  p.begin_ = begin_ + span * b;
  p.end_ = begin_ + span * std::clamp(end, b, 1.0);
  return p;
}

void Progress::report(double fraction) const {
  if (!shared_) return;
  // NaN (0 / 0 of an estimate) counts as no progress.
  const double f = fraction > 0.0 ? std::min(fraction, 1.0) : 0.0;
  call(begin_ + (end_ - begin_) * f, false);
}

void Progress::finish() const {
  if (shared_) call(1.0, true);
}

void Progress::call(double overall, bool now) const {
  Shared& s = *shared_;
  s.largest = std::max(s.largest, overall);
  const Clock::time_point t = Clock::now();
  if (!now && s.called && std::chrono::duration<double>(t - s.last_call).count() < s.interval)
    return;
  s.called = true;
  const bool go_on = s.callback(s.largest);
  s.last_call = Clock::now();  // the interval is between calls, however long one takes
  if (!go_on) throw Cancelled("cancelled during the " + s.call);
}

}  // namespace sspq
