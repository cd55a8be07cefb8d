// The tent draws of simd/tent.h on every compiled target against their scalar twin: hashed and
// plain words, both domains, every ring (the edge rings reflect) and the uniform 1/2, whose
// triangle offset is 0 (on the last ring it must blend the cell before, not read past the grid).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/rng.h"
#include "simd/tent.h"

namespace shs {
namespace {

class TentTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(TentTarget);

template <typename T>
void CheckTent(bool hemisphere, bool hashed) {
  constexpr int kRings = 5, kAzimuths = 10, kNodes = (kRings + 1) * kAzimuths;
  // NaN past the grid: a read there would show in g.
  std::vector<double> values(kNodes + kAzimuths, std::nan(""));
  for (size_t i = 0; i < kNodes; ++i) values[i] = 0.25 + std::sin(1.7 * double(i));
  const simd::TentGrid grid{values.data(), kRings, kAzimuths};
  const size_t n = 3 * kNodes + 5;  // a tail too
  std::vector<uint32_t> picked(n);
  std::vector<uint64_t> a(n), b(n);
  CounterRng rng(21, 3);
  for (size_t k = 0; k < n; ++k) {
    picked[k] = static_cast<uint32_t>(kNodes - 1 - k % kNodes);
    a[k] = rng.Next();
    b[k] = rng.Next();
  }
  // Uniforms of exactly 1/2 (plain words) on the last ring and the first.
  a[0] = b[0] = uint64_t{1} << 63;
  picked[1] = kRings * kAzimuths + 3;
  a[1] = b[1] = uint64_t{1} << 63;
  picked[2] = 0;
  a[2] = b[2] = uint64_t{1} << 63;
  std::vector<T> x(n), y(n), z(n), g(n + 1, T(7));
  std::vector<double> ex(n), ey(n), ez(n), eg(n);
  simd::TentSamples<T>(hemisphere, hashed, grid, n, picked.data(), a.data(), b.data(), x.data(),
                       y.data(), z.data(), g.data());
  simd::TentSamplesScalar(hemisphere, hashed, grid, n, picked.data(), a.data(), b.data(), ex.data(),
                          ey.data(), ez.data(), eg.data());
  const double tol = sizeof(T) == 4 ? 1e-6 : 1e-13;
  for (size_t k = 0; k < n; ++k) {
    ASSERT_NEAR(x[k], ex[k], tol) << k;
    ASSERT_NEAR(y[k], ey[k], tol) << k;
    ASSERT_NEAR(z[k], ez[k], tol) << k;
    ASSERT_NEAR(g[k], eg[k], tol * (1 + std::fabs(eg[k]))) << k;
    if (hemisphere) {
      ASSERT_GE(z[k], 0) << k;
    }
  }
  EXPECT_EQ(g[n], T(7));  // nothing written past n
}

TEST_P(TentTarget, TentSamplesMatchTheScalarTwin) {
  for (bool hemisphere : {false, true}) {
    for (bool hashed : {false, true}) {
      CheckTent<float>(hemisphere, hashed);
      CheckTent<double>(hemisphere, hashed);
    }
  }
}

// The twin's draws land in their node's tent: within one cell of the node in u and v.
TEST(TentScalar, DrawsStayInTheirNodesTent) {
  constexpr int kRings = 4, kAzimuths = 8;
  std::vector<double> values((kRings + 1) * kAzimuths, 1.0);
  const simd::TentGrid grid{values.data(), kRings, kAzimuths};
  CounterRng rng(5, 1);
  for (uint32_t node = 0; node < values.size(); ++node) {
    for (int k = 0; k < 200; ++k) {
      const uint64_t a = rng.Next(), b = rng.Next();
      double x, y, z, g;
      simd::TentSamplesScalar(false, false, grid, 1, &node, &a, &b, &x, &y, &z, &g);
      const uint32_t ring = node / kAzimuths;
      const double u = 0.5 * (1 - z);
      ASSERT_LE(std::fabs(u * kRings - static_cast<double>(ring)), 1 + 1e-9) << node;
      ASSERT_NEAR(g, 1.0, 1e-12);  // the interpolant of constant nodes
    }
  }
}

}  // namespace
}  // namespace shs
