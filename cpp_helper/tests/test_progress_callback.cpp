// Progress: parts, the never-decreasing share, the time throttle and the stop request.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "progress_recorder.h"

using namespace sspq;

using test::ProgressRecorder;

TEST(Progress, PartsMapIntoTheWholeAndTheShareNeverDecreases) {
  ProgressRecorder r;
  const Progress whole = r.progress();
  const Progress second_half = whole.part(0.5, 1.0);
  second_half.part(0.5, 1.0).report(0.5);  // 0.5 + 0.5 * (0.5 + 0.5 * 0.5)
  whole.part(0.0, 0.5).report(0.2);        // 0.1: earlier than what was reported
  second_half.report(2.0);                 // clamped to the end of the part
  whole.finish();
  EXPECT_EQ(r.shares, (std::vector<double>{0.875, 0.875, 1.0, 1.0}));
}

TEST(Progress, ThrottleLetsTheFirstReportAndTheFinishThrough) {
  std::vector<double> shares;
  const Progress p([&](double share) { return shares.push_back(share), true; }, "test", 100.0);
  for (int i = 0; i <= 1000; ++i) p.report(i / 1000.0);
  EXPECT_EQ(shares, (std::vector<double>{0.0}));
  p.finish();
  EXPECT_EQ(shares, (std::vector<double>{0.0, 1.0}));
}

TEST(Progress, FalseFromTheCallbackThrowsCancelledNamingTheCall) {
  ProgressRecorder r;
  r.stop_at = 3;
  const Progress p = r.progress("cross field");
  p.report(0.1);
  p.report(0.2);
  try {
    p.report(0.3);
    FAIL() << "expected Cancelled";
  } catch (const Cancelled& e) {
    EXPECT_STREQ(e.what(), "cancelled during the cross field");
  }
  EXPECT_EQ(r.shares.size(), 3u);
}

TEST(Progress, WithoutACallbackNothingHappensAndBadIntervalsAreRejected) {
  const Progress none;
  none.part(0.2, 0.4).report(0.5);
  none.finish();
  const Progress empty(ProgressCallback{}, "test", 0.0);
  empty.report(1.0);
  EXPECT_THROW(Progress([](double) { return true; }, "test", -1.0), std::invalid_argument);
  EXPECT_THROW(Progress([](double) { return true; }, "test", std::nan("")),
               std::invalid_argument);
}
