// The lobe evaluation of simd/lobe.h on every compiled target: one basis function at candidate
// points against its scalar twin and the polar reference.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/basis.h"
#include "shs/rng.h"
#include "simd/directions.h"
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

}  // namespace
}  // namespace shs
