// Tests of the shared geometry helpers (model/include/holdfast/model/geometry.hpp).

#include "holdfast/model/geometry.hpp"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

namespace holdfast {
namespace {

TEST(Geometry, SegmentSegmentDistanceMatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng));
    const Eigen::Vector3d q0(u(rng), u(rng), u(rng)), q1(u(rng), u(rng), u(rng));
    double ref = 1e9;
    for (int i = 0; i <= 400; ++i) {
      for (int j = 0; j <= 400; ++j) {
        ref = std::min(ref, ((p0 + (p1 - p0) * (i / 400.0)) - (q0 + (q1 - q0) * (j / 400.0))).norm());
      }
    }
    const double d = segment_segment_distance(p0, p1, q0, q1);
    EXPECT_LE(d, ref + 1e-12);
    EXPECT_GE(d, ref - 1e-2);
  }
  // Parallel segments, and a degenerate one.
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, 0.3, 0}, {2, 0.3, 0}), 0.3, 1e-12);
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {0, 0, 0}, {1, 1, 0}, {1, -1, 0}), 1.0, 1e-12);
}

}  // namespace
}  // namespace holdfast
