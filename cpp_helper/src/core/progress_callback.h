// progress_callback: a long computation tells its caller how far it is, and learns that the
// caller wants it to stop.
//
// Input:  a ProgressCallback (called with the share of the whole call done, 0..1; returns
//         false to ask the computation to stop), a name for the call (for the message of
//         Cancelled) and the least time between two calls, in seconds.
// Progress hands out parts of the call (part(begin, end): shares of the parent) to the
// stages and their loops; report(f) says that the part is f done. The callback sees the
// overall share, never decreasing (estimates such as a solver's residual go back and forth),
// at most once per `interval` (the first report always gets through, so that a request made
// before the call stops it at once), and finish() reports 1 regardless of the interval.
// The callback is called on the thread that reports, so stages report only from the thread
// that holds the call, never inside an OpenMP parallel region (an exception must not leave
// one). A default-constructed Progress reports nothing and costs nothing.
// Output: none; throws Cancelled when the callback returns false, and lets an exception of
//         the callback propagate as it is (the computation unwinds; nothing partial is
//         returned).
#pragma once
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace sspq {

using ProgressCallback = std::function<bool(double)>;

// The callback asked the computation to stop.
struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Progress {
 public:
  Progress() = default;
  Progress(ProgressCallback callback, std::string call, double interval_seconds);

  // The share [begin, end] (0 <= begin <= end <= 1) of this part, as a part of its own.
  Progress part(double begin, double end) const;

  // This part is `fraction` (clamped to 0..1) done.
  void report(double fraction) const;

  // The whole call is done (reports 1 now).
  void finish() const;

 private:
  struct Shared;
  void call(double overall, bool now) const;

  std::shared_ptr<Shared> shared_;  // one throttle and one "largest share" for all parts
  double begin_ = 0.0, end_ = 1.0;
};

}  // namespace sspq
