#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "mesh_error.h"
#include "parallel_exceptions.h"

using namespace sspq;

// A throw inside an OpenMP loop would be std::terminate; through ParallelExceptions it
// reaches the caller as the exception thrown, and the loop's other iterations are skipped
// or finished.
TEST(ParallelExceptions, AThrowInsideAnOpenMPLoopIsRethrownAfterIt) {
  std::vector<int> done(1000, 0);
  ParallelExceptions errors;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < 1000; ++i)
    errors.run([&] {
      if (i == 500) throw InvalidMeshError("face 500 is bad");
      done[i] = 1;
    });
  try {
    errors.rethrow();
    FAIL() << "no exception";
  } catch (const InvalidMeshError& e) {
    EXPECT_STREQ(e.what(), "face 500 is bad");
  }
  EXPECT_EQ(done[500], 0);
}

TEST(ParallelExceptions, NothingIsThrownWhenNoIterationThrows) {
  int sum = 0;
  ParallelExceptions errors;
#pragma omp parallel for schedule(static) reduction(+ : sum)
  for (int i = 0; i < 100; ++i) errors.run([&] { sum += i; });
  EXPECT_NO_THROW(errors.rethrow());
  EXPECT_EQ(sum, 4950);
}
