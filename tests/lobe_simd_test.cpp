// The sampling kernels of simd/lobe.h on every compiled target: one lobe at candidate points
// against its scalar twin and the polar reference, candidate directions against the scalar
// mapping, and the SIMD hash against rng.h's Mix64.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/basis.h"
#include "shs/rng.h"
#include "simd/lobe.h"
#include "support.h"

namespace shs {
namespace {

class LobeTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(LobeTarget);

std::vector<double> Uniforms(size_t n, uint64_t seed) {
  CounterRng rng(seed, 0);
  std::vector<double> u(n);
  for (double& x : u) x = UnitDouble(rng.Next());
  u[0] = 0;                                   // the pole
  if (n > 2) u[1] = 0.5, u[2] = 1 - 0x1p-53;  // the equator or rim, the other pole
  return u;
}

TEST_P(LobeTarget, LobeMatchesScalarTwinAndReference) {
  constexpr int kDegree = 12;
  for (bool hemisphere : {false, true}) {
    const Domain domain = hemisphere ? Domain::kHemisphere : Domain::kSphere;
    const size_t n = 77;
    const auto u = Uniforms(n, 1), v = Uniforms(n, 2);
    std::vector<double> reference(static_cast<size_t>(BasisCount(kDegree)));
    std::vector<double> simd_values(n), twin(n);
    for (int l = 0; l <= kDegree; ++l) {
      for (int m = -l; m <= l; ++m) {
        simd::EvalLobe(hemisphere, l, m, n, u.data(), v.data(), simd_values.data());
        simd::EvalLobeScalar(hemisphere, l, m, n, u.data(), v.data(), twin.data());
        const double scale = test::BandScale(domain, l);
        for (size_t k = 0; k < n; ++k) {
          ASSERT_NEAR(simd_values[k], twin[k], 1e-13 * scale) << "l " << l << " m " << m;
          // The direction of (u, v) by the scalar map, through the polar reference (whose
          // direction form stays accurate on the rim, where theta itself would not).
          Vector3d w;
          simd::MapDirectionsScalar<double>(hemisphere, 1, &u[k], &v[k], &w.x, &w.y, &w.z);
          EvalBasisReference<double>(domain, kDegree, w, reference);
          ASSERT_NEAR(simd_values[k], reference[BasisIndex(l, m)], 1e-12 * scale)
              << "l " << l << " m " << m << " u " << u[k];
        }
      }
    }
  }
}

template <typename T>
void CheckDirections(bool hemisphere, bool hashed) {
  const size_t n = 101;
  CounterRng rng(9, 1);
  std::vector<uint64_t> a(n), b(n);
  for (size_t k = 0; k < n; ++k) a[k] = rng.Next(), b[k] = rng.Next();
  std::vector<T> x(n), y(n), z(n), xyz(3 * n);
  simd::CandidateDirections<T>(hemisphere, hashed, n, a.data(), b.data(), x.data(), y.data(),
                               z.data());
  simd::CandidateDirectionsInterleaved<T>(hemisphere, hashed, n, a.data(), b.data(), xyz.data());
  // The scalar path: rng.h's hash and unit conversion, then the scalar map in double.
  std::vector<double> u(n), v(n), ex(n), ey(n), ez(n);
  for (size_t k = 0; k < n; ++k) {
    u[k] = UnitDouble(hashed ? Mix64(a[k]) : a[k]);
    v[k] = UnitDouble(hashed ? Mix64(a[k] + kGoldenGamma) : b[k]);
  }
  simd::MapDirectionsScalar<double>(hemisphere, n, u.data(), v.data(), ex.data(), ey.data(),
                                    ez.data());
  const double tol = sizeof(T) == 4 ? 1e-6 : 1e-14;
  for (size_t k = 0; k < n; ++k) {
    ASSERT_NEAR(x[k], ex[k], tol) << k;
    ASSERT_NEAR(y[k], ey[k], tol) << k;
    ASSERT_NEAR(z[k], ez[k], tol) << k;
    ASSERT_EQ(xyz[3 * k], x[k]);
    ASSERT_EQ(xyz[3 * k + 1], y[k]);
    ASSERT_EQ(xyz[3 * k + 2], z[k]);
    const double norm2 = double(x[k]) * x[k] + double(y[k]) * y[k] + double(z[k]) * z[k];
    ASSERT_NEAR(norm2, 1.0, 4 * tol);
    if (hemisphere) {
      ASSERT_GE(z[k], 0);
    }
  }
}

TEST_P(LobeTarget, CandidateDirectionsMatchTheScalarMap) {
  for (bool hemisphere : {false, true}) {
    for (bool hashed : {false, true}) {
      CheckDirections<float>(hemisphere, hashed);
      CheckDirections<double>(hemisphere, hashed);
    }
  }
}

TEST_P(LobeTarget, Mix64BatchIsMix64) {
  std::mt19937_64 rng(5);
  for (size_t n : {size_t{1}, size_t{7}, size_t{64}, size_t{333}}) {
    std::vector<uint64_t> in(n), out(n);
    for (uint64_t& w : in) w = rng();
    simd::Mix64Batch(n, in.data(), out.data());
    for (size_t k = 0; k < n; ++k) ASSERT_EQ(out[k], Mix64(in[k]));
    simd::Mix64Batch(n, in.data(), in.data());  // in place
    ASSERT_EQ(in, out);
  }
}

}  // namespace
}  // namespace shs
