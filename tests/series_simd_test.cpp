// The one-direction order tables of simd/series.h on every Highway target compiled into this
// build and supported by this CPU: against their scalar twins, and against EvalDensityOne (the
// lanes-over-orders recurrence they replace up to kMaxSeriesDegree), at directions that
// include the poles and the hemisphere's rim.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/basis.h"
#include "simd/basis.h"
#include "simd/series.h"
#include "simd/targets.h"
#include "support.h"

namespace shs {
namespace {

class SeriesTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(SeriesTarget);

struct Case {
  Case(Domain domain, int degree) : hemisphere(domain == Domain::kHemisphere), degree(degree) {
    const size_t count = static_cast<size_t>(BasisCount(degree));
    std::mt19937_64 rng(40 + static_cast<uint64_t>(degree));
    std::normal_distribution<double> normal;
    padded.assign(count + 2 * simd::kOneDirectionPadding, 0.0);
    c = std::span<double>(padded).subspan(simd::kOneDirectionPadding, count);
    for (double& v : c) v = normal(rng);
    c[0] = std::fabs(c[0]) + 1;  // mostly positive, negative in places
    directions = test::TestDirections(domain, 400, 50 + static_cast<uint64_t>(degree));
    basis.resize(count);
  }
  // sum_i |c_i Y_i| at w: the scale of the rounding errors.
  double Scale(const Vector3d& w) {
    simd::EvalBasisScalar<double>(hemisphere, degree, w.x, w.y, w.z, basis.data());
    double s = 1e-300;
    for (size_t i = 0; i < c.size(); ++i) s += std::fabs(c[i] * basis[i]);
    return s;
  }
  bool hemisphere;
  int degree;
  std::vector<double> padded, basis;
  std::span<double> c;
  std::vector<Vector3d> directions;
};

void CheckSeries(Domain domain, int degree) {
  Case k(domain, degree);
  std::vector<double> series(simd::OrderSeriesSize(degree), 0.0);
  simd::MakeOrderSeries(k.hemisphere, degree, k.c.data(), series.data());
  double worst_twin = 0, worst_one = 0;
  for (const Vector3d& w : k.directions) {
    const double f = simd::EvalOrderSeries(k.hemisphere, degree, series.data(), w.x, w.y, w.z);
    const double twin = simd::EvalOrderSeriesScalar(k.hemisphere, degree, series.data(), w.x, w.y,
                                                    w.z, simd::DispatchedRounding());
    double one;
    simd::EvalDensityOne(k.hemisphere, degree, k.c.data(), nullptr, w.x, w.y, w.z, &one, nullptr);
    const double scale = k.Scale(w);
    worst_twin = std::max(worst_twin, std::fabs(f - twin) / scale);
    worst_one = std::max(worst_one, std::fabs(f - one) / scale);
  }
  EXPECT_LE(worst_twin, 4e-16 * (degree + 1)) << DomainName(domain) << " degree " << degree;
  EXPECT_LE(worst_one, 2e-14) << DomainName(domain) << " degree " << degree;
}

void CheckLobes(Domain domain, int degree) {
  Case k(domain, degree);
  std::vector<double> lobes(simd::OrderLobesSize(degree), 0.0);
  simd::MakeOrderLobes(k.hemisphere, degree, k.c.data(), lobes.data());
  double worst_twin = 0, worst_one = 0;
  for (const Vector3d& w : k.directions) {
    double one_f, one_g;
    const auto [f, g] = simd::EvalOrderLobes(k.hemisphere, degree, lobes.data(), w.x, w.y, w.z);
    const auto [twin_f, twin_g] = simd::EvalOrderLobesScalar(
        k.hemisphere, degree, lobes.data(), w.x, w.y, w.z, simd::DispatchedRounding());
    simd::EvalDensityOne(k.hemisphere, degree, k.c.data(), nullptr, w.x, w.y, w.z, &one_f, &one_g);
    ASSERT_GE(g, std::max(f, 0.0)) << DomainName(domain) << " degree " << degree;
    const double scale = k.Scale(w);
    worst_twin =
        std::max({worst_twin, std::fabs(f - twin_f) / scale, std::fabs(g - twin_g) / scale});
    worst_one = std::max({worst_one, std::fabs(f - one_f) / scale, std::fabs(g - one_g) / scale});
  }
  EXPECT_LE(worst_twin, 4e-16 * (degree + 1)) << DomainName(domain) << " degree " << degree;
  EXPECT_LE(worst_one, 2e-14) << DomainName(domain) << " degree " << degree;
}

TEST_P(SeriesTarget, OrderSeriesMatchTheirTwinAndTheRecurrence) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree = 0; degree <= simd::kMaxSeriesDegree; ++degree) CheckSeries(domain, degree);
  }
}

TEST_P(SeriesTarget, OrderLobesMatchTheirTwinAndTheRecurrence) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree = 0; degree <= simd::kMaxSeriesDegree; ++degree) CheckLobes(domain, degree);
  }
}

// The inline sums of the lowest degrees against the recurrence.
TEST(LowDegree, MatchesTheRecurrence) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree = 0; degree <= simd::kMaxLowDegree; ++degree) {
      Case k(domain, degree);
      double constants[simd::kLowDegreeSize];
      simd::MakeLowDegree(k.hemisphere, degree, k.c.data(), constants);
      double worst = 0;
      for (const Vector3d& w : k.directions) {
        double g, one_f, one_g;
        const double f = simd::EvalLowDegree(k.hemisphere, degree, constants, w.x, w.y, w.z, &g);
        simd::EvalDensityOne(k.hemisphere, degree, k.c.data(), nullptr, w.x, w.y, w.z, &one_f,
                             &one_g);
        ASSERT_GE(g, std::max(f, 0.0));
        ASSERT_EQ(simd::EvalLowDegree(k.hemisphere, degree, constants, w.x, w.y, w.z, nullptr), f);
        const double scale = k.Scale(w);
        worst = std::max({worst, std::fabs(f - one_f) / scale, std::fabs(g - one_g) / scale});
      }
      EXPECT_LE(worst, 1e-15) << DomainName(domain) << " degree " << degree;
    }
  }
}

// The kernels a caller keeps, each degree's own up to kMaxPowerDegree, are the ones dispatch
// picks.
TEST_P(SeriesTarget, DispatchedKernelsAreTheTargets) {
  for (int degree : {0, 3, simd::kMaxPowerDegree, simd::kMaxPowerDegree + 1, 11}) {
    Case k(Domain::kSphere, degree);
    std::vector<double> series(simd::OrderSeriesSize(degree)), lobes(simd::OrderLobesSize(degree));
    simd::MakeOrderSeries(false, degree, k.c.data(), series.data());
    simd::MakeOrderLobes(false, degree, k.c.data(), lobes.data());
    const auto series_fn = simd::DispatchedOrderSeries(degree);
    const auto lobes_fn = simd::DispatchedOrderLobes(degree);
    for (const Vector3d& w : k.directions) {
      ASSERT_EQ(series_fn(false, degree, series.data(), w.x, w.y, w.z),
                simd::EvalOrderSeries(false, degree, series.data(), w.x, w.y, w.z));
      const simd::LobesFG kept = lobes_fn(false, degree, lobes.data(), w.x, w.y, w.z);
      const simd::LobesFG called = simd::EvalOrderLobes(false, degree, lobes.data(), w.x, w.y, w.z);
      ASSERT_EQ(kept.f, called.f);
      ASSERT_EQ(kept.g, called.g);
    }
  }
}

}  // namespace
}  // namespace shs
