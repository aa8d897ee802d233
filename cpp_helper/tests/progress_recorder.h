// A progress callback for the tests: records every share it is given and asks to stop at
// call number stop_at (0: never).
#pragma once
#include <vector>

#include "progress_callback.h"

namespace sspq::test {

struct ProgressRecorder {
  std::vector<double> shares;
  size_t stop_at = 0;

  // A Progress reporting to this recorder, every report passed on (no throttle).
  Progress progress(const char* call = "test") {
    return Progress(
        [this](double share) {
          shares.push_back(share);
          return shares.size() != stop_at;
        },
        call, 0.0);
  }
};

}  // namespace sspq::test
