#include "sherd/base/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sherd {
namespace {

TEST(Rng, SameSeedGivesSameSequence) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    auto va = a.next_u64();
    EXPECT_EQ(va, b.next_u64());
    EXPECT_NE(va, c.next_u64());
  }
}

// Pinned values: a change here changes every pattern a user has saved a seed for.
TEST(Rng, SequenceIsPinnedAcrossMachines) {
  Rng r(1);
  EXPECT_EQ(r.next_u64(), 0xb3f2af6d0fc710c5ULL);
}

TEST(Rng, UniformStaysInUnitInterval) {
  Rng r(7);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}

TEST(Rng, UnitVectorsAreUnitAndUnbiased) {
  Rng r(3);
  Vec3 mean;
  for (int i = 0; i < 20000; ++i) {
    Vec3 v = r.unit_vector();
    ASSERT_NEAR(norm(v), 1.0, 1e-12);
    mean += v;
  }
  EXPECT_LT(norm(mean / 20000.0), 0.03);
}

TEST(Rng, RotationIsOrthonormal) {
  Rng r(5);
  for (int k = 0; k < 100; ++k) {
    Mat3 q = r.rotation();
    Mat3 p = q * transpose(q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.m[i][j], i == j ? 1.0 : 0.0, 1e-12);
    Vec3 c0{q.m[0][0], q.m[1][0], q.m[2][0]}, c1{q.m[0][1], q.m[1][1], q.m[2][1]},
        c2{q.m[0][2], q.m[1][2], q.m[2][2]};
    EXPECT_NEAR(dot(cross(c0, c1), c2), 1.0, 1e-12);  // det +1: no reflection
  }
}

TEST(Rng, BelowIsInRange) {
  Rng r(9);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(r.below(7), 7u);
}

}  // namespace
}  // namespace sherd
