// The basis routines of simd/basis.h on every Highway target compiled into this build and
// supported by this CPU, against the scalar twins: same recurrence, same rounding (fused or
// not, as the target), so the SIMD routines must agree with them to 1e-6 (float) / 1e-13
// (double) of the band scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/basis.h"
#include "simd/basis.h"
#include "simd/targets.h"
#include "support.h"

namespace shs {
namespace {

// Highway's per-target fixture: one instance per target compiled and supported, each
// restricting dynamic dispatch to its target for the duration of the test.
class SimdTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(SimdTarget);

template <typename T>
constexpr double kTolerance = sizeof(T) == 4 ? 1e-6 : 1e-13;

template <typename T>
void CheckBasisAgainstTwin(Domain domain, int degree, size_t n) {
  const bool hemisphere = domain == Domain::kHemisphere;
  const auto w = test::TestDirections(domain, static_cast<int>(n), 100 + n);
  const test::SoA<T> soa(std::span<const Vector3d>(w).first(n));
  const size_t count = static_cast<size_t>(BasisCount(degree)), stride = n + 5;
  // Padding between rows and after the last must survive: EvalBasis writes exactly n values
  // per row.
  const T sentinel = T(-12345);
  constexpr size_t kSlack = 64;
  std::vector<T> out(count * stride + kSlack, sentinel), twin(count);
  simd::EvalBasis<T>(hemisphere, degree, n, soa.x.data(), soa.y.data(), soa.z.data(), out.data(),
                     stride);
  double worst = 0;
  for (size_t k = 0; k < n; ++k) {
    simd::EvalBasisScalar<T>(hemisphere, degree, soa.x[k], soa.y[k], soa.z[k], twin.data(), 1,
                             simd::DispatchedRounding());
    for (int l = 0; l <= degree; ++l) {
      for (int m = -l; m <= l; ++m) {
        const size_t i = static_cast<size_t>(BasisIndex(l, m));
        const double error = std::fabs(double(out[i * stride + k]) - double(twin[i]));
        worst = std::max(worst, error / test::BandScale(domain, l));
      }
    }
  }
  EXPECT_LE(worst, kTolerance<T>) << DomainName(domain) << " degree " << degree << " n " << n;
  for (size_t i = 0; i < count; ++i) {
    for (size_t k = n; k < stride; ++k) ASSERT_EQ(out[i * stride + k], sentinel);
  }
  for (size_t k = count * stride; k < out.size(); ++k) ASSERT_EQ(out[k], sentinel);
}

TEST_P(SimdTarget, BasisMatchesScalarTwin) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (size_t n : {size_t{1}, size_t{3}, size_t{17}, size_t{64}, size_t{101}}) {
      for (int degree : {0, 1, 2, 5, 8, 16, 32}) {
        CheckBasisAgainstTwin<float>(domain, degree, n);
        CheckBasisAgainstTwin<double>(domain, degree, n);
      }
    }
    CheckBasisAgainstTwin<float>(domain, kMaxDegree<float>, 19);
    CheckBasisAgainstTwin<double>(domain, 200, 19);
  }
}

template <typename T>
std::vector<T> RandomCoefficients(int degree, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<T> c(static_cast<size_t>(BasisCount(degree)));
  for (T& v : c) v = static_cast<T>(normal(rng));
  c[0] = std::fabs(c[0]) + 1;  // mostly positive, still negative in places
  if (c.size() > 3) c[2] = 0;  // a zero coefficient has no lobe
  return c;
}

template <typename T>
void CheckDensityProposal(Domain domain, int degree, size_t n) {
  const bool hemisphere = domain == Domain::kHemisphere;
  const auto w = test::TestDirections(domain, static_cast<int>(n), 200 + n);
  const test::SoA<T> soa(std::span<const Vector3d>(w).first(n));
  const auto c = RandomCoefficients<T>(degree, 300 + degree);
  std::vector<T> f(n + 1, T(7)), g(n + 1, T(7)), alone(n + 1, T(7));
  simd::EvalDensityProposal<T>(hemisphere, degree, c.data(), n, soa.x.data(), soa.y.data(),
                               soa.z.data(), f.data(), g.data());
  EXPECT_EQ(f[n], T(7));  // nothing written past the batch
  EXPECT_EQ(g[n], T(7));
  // f alone: its twin's bits, the pair's f to rounding, and nothing past the batch either.
  std::vector<T> columns(simd::DensityColumnsSize(degree));
  {
    const std::vector<double> wide(c.begin(), c.end());
    simd::MakeDensityColumns<T>(degree, wide.data(), columns.data());
  }
  simd::EvalDensity<T>(hemisphere, degree, columns.data(), n, soa.x.data(), soa.y.data(),
                       soa.z.data(), alone.data());
  EXPECT_EQ(alone[n], T(7));
  const size_t count = static_cast<size_t>(BasisCount(degree));
  std::vector<T> basis(count * n);
  simd::EvalBasis<T>(hemisphere, degree, n, soa.x.data(), soa.y.data(), soa.z.data(), basis.data(),
                     n);
  for (size_t k = 0; k < n; ++k) {
    T twin_f, twin_g;
    simd::EvalDensityProposalScalar<T>(hemisphere, degree, c.data(), soa.x[k], soa.y[k], soa.z[k],
                                       &twin_f, &twin_g, simd::DispatchedRounding());
    // Errors of a sum are measured against the sum of magnitudes.
    double f_sum = 0, g_sum = 0, scale = 0;
    for (size_t i = 0; i < count; ++i) {
      const double term = double(c[i]) * double(basis[i * n + k]);
      f_sum += term;
      g_sum += std::max(term, 0.0);
      scale += std::fabs(term);
    }
    scale = std::max(scale, 1e-30);
    ASSERT_LE(std::fabs(f[k] - twin_f) / scale, kTolerance<T>) << "direction " << k;
    T twin_alone;
    simd::EvalDensityScalar<T>(hemisphere, degree, columns.data(), soa.x[k], soa.y[k], soa.z[k],
                               &twin_alone, simd::DispatchedRounding());
    ASSERT_EQ(alone[k], twin_alone) << "direction " << k;
    ASSERT_LE(std::fabs(alone[k] - f_sum) / scale, 10 * kTolerance<T>) << "direction " << k;
    ASSERT_LE(std::fabs(g[k] - twin_g) / scale, kTolerance<T>) << "direction " << k;
    ASSERT_LE(std::fabs(f[k] - f_sum) / scale, 10 * kTolerance<T>) << "direction " << k;
    ASSERT_LE(std::fabs(g[k] - std::max(g_sum, f_sum)) / scale, 10 * kTolerance<T>)
        << "direction " << k;
    ASSERT_GE(g[k], std::max(f[k], T(0))) << "direction " << k;  // exactly, not roughly
  }
}

TEST_P(SimdTarget, DensityProposalMatchesTwinAndExplicitSums) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (size_t n : {size_t{1}, size_t{7}, size_t{33}, size_t{128}}) {
      for (int degree : {0, 1, 2, 3, 8, 16, 33, 64}) {  // odd and even, to the bound's 64
        CheckDensityProposal<float>(domain, degree, n);
        CheckDensityProposal<double>(domain, degree, n);
      }
    }
  }
}

// The kernel-mixture proposal's fused pair: f of one vector, g of another, one pass.
template <typename T>
void CheckDensityMixture(Domain domain, int degree, size_t n) {
  const bool hemisphere = domain == Domain::kHemisphere;
  const auto w = test::TestDirections(domain, static_cast<int>(n), 400 + n);
  const test::SoA<T> soa(std::span<const Vector3d>(w).first(n));
  const auto c = RandomCoefficients<T>(degree, 500 + degree);
  const auto b = RandomCoefficients<T>(degree, 600 + degree);
  std::vector<T> f(n + 1, T(7)), g(n + 1, T(7));
  simd::EvalDensityMixture<T>(hemisphere, degree, c.data(), b.data(), n, soa.x.data(), soa.y.data(),
                              soa.z.data(), f.data(), g.data());
  EXPECT_EQ(f[n], T(7));  // nothing written past the batch
  EXPECT_EQ(g[n], T(7));
  const size_t count = static_cast<size_t>(BasisCount(degree));
  std::vector<T> basis(count * n);
  simd::EvalBasis<T>(hemisphere, degree, n, soa.x.data(), soa.y.data(), soa.z.data(), basis.data(),
                     n);
  for (size_t k = 0; k < n; ++k) {
    T twin_f, twin_g;
    simd::EvalDensityMixtureScalar<T>(hemisphere, degree, c.data(), b.data(), soa.x[k], soa.y[k],
                                      soa.z[k], &twin_f, &twin_g, simd::DispatchedRounding());
    double f_sum = 0, g_sum = 0, scale = 0;
    for (size_t i = 0; i < count; ++i) {
      const double y = double(basis[i * n + k]);
      f_sum += double(c[i]) * y;
      g_sum += double(b[i]) * y;
      scale += std::fabs(double(c[i]) * y) + std::fabs(double(b[i]) * y);
    }
    scale = std::max(scale, 1e-30);
    ASSERT_LE(std::fabs(f[k] - twin_f) / scale, kTolerance<T>) << "direction " << k;
    ASSERT_LE(std::fabs(g[k] - twin_g) / scale, kTolerance<T>) << "direction " << k;
    ASSERT_LE(std::fabs(f[k] - f_sum) / scale, 10 * kTolerance<T>) << "direction " << k;
    ASSERT_LE(std::fabs(g[k] - std::max({g_sum, f_sum, 0.0})) / scale, 10 * kTolerance<T>)
        << "direction " << k;
    ASSERT_GE(g[k], std::max(f[k], T(0))) << "direction " << k;
  }
}

TEST_P(SimdTarget, DensityMixtureMatchesTwinAndExplicitSums) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (size_t n : {size_t{1}, size_t{7}, size_t{33}, size_t{128}}) {
      for (int degree : {0, 1, 3, 8, 16, 25}) {
        CheckDensityMixture<float>(domain, degree, n);
        CheckDensityMixture<double>(domain, degree, n);
      }
    }
  }
}

// One direction in its own order (lanes over orders) against the batch, for the lobes' pair
// and the mixture's: within 2e-14 of the sum of magnitudes, g >= f+ exactly. Directions near
// the poles and the rim are among the test directions; coefficients are read from the
// callers' padding, here filled with large values that must not leak in.
void CheckDensityOne(Domain domain, int degree, bool mixture) {
  const bool hemisphere = domain == Domain::kHemisphere;
  constexpr int kCount = 300;
  const auto w = test::TestDirections(domain, kCount, 700 + degree);
  const test::SoA<double> soa(w);
  const size_t count = static_cast<size_t>(BasisCount(degree)), pad = simd::kOneDirectionPadding;
  const auto c = RandomCoefficients<double>(degree, 800 + degree);
  const auto b = RandomCoefficients<double>(degree, 900 + degree);
  // The values a vector reads around each array: garbage times zero must stay zero.
  std::vector<double> padded_c(count + 2 * pad, 1e6), padded_b(count + 2 * pad, -1e6);
  std::copy(c.begin(), c.end(), padded_c.begin() + pad);
  std::copy(b.begin(), b.end(), padded_b.begin() + pad);
  std::vector<double> f(kCount), g(kCount), basis(count * kCount);
  if (mixture) {
    simd::EvalDensityMixture<double>(hemisphere, degree, c.data(), b.data(), kCount, soa.x.data(),
                                     soa.y.data(), soa.z.data(), f.data(), g.data());
  } else {
    simd::EvalDensityProposal<double>(hemisphere, degree, c.data(), kCount, soa.x.data(),
                                      soa.y.data(), soa.z.data(), f.data(), g.data());
  }
  simd::EvalBasis<double>(hemisphere, degree, kCount, soa.x.data(), soa.y.data(), soa.z.data(),
                          basis.data(), kCount);
  double worst = 0;
  for (size_t k = 0; k < static_cast<size_t>(kCount); ++k) {
    double one_f, one_g;
    simd::EvalDensityOne(hemisphere, degree, padded_c.data() + pad,
                         mixture ? padded_b.data() + pad : nullptr, soa.x[k], soa.y[k], soa.z[k],
                         &one_f, &one_g);
    double scale = 1e-300;
    for (size_t i = 0; i < count; ++i) {
      const double y = std::fabs(basis[i * kCount + k]);
      scale += std::fabs(c[i]) * y + (mixture ? std::fabs(b[i]) * y : 0.0);
    }
    worst = std::max({worst, std::fabs(one_f - f[k]) / scale, std::fabs(one_g - g[k]) / scale});
    ASSERT_GE(one_g, std::max(one_f, 0.0)) << "direction " << k;
    double f_alone = -1;
    simd::EvalDensityOne(hemisphere, degree, padded_c.data() + pad, nullptr, soa.x[k], soa.y[k],
                         soa.z[k], &f_alone, nullptr);
    if (!mixture) {
      ASSERT_EQ(f_alone, one_f) << "f alone, direction " << k;
    }
  }
  EXPECT_LE(worst, 2e-14) << DomainName(domain) << " degree " << degree
                          << (mixture ? " mixture" : " lobes");
}

TEST_P(SimdTarget, DensityOneMatchesTheBatch) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree : {0, 1, 2, 3, 4, 5, 7, 8, 9, 13, 16, 17, 31, 32, 64}) {
      CheckDensityOne(domain, degree, false);
      CheckDensityOne(domain, degree, true);
    }
  }
}

template <typename T>
void CheckFindBadDirection() {
  const auto w = test::TestDirections(Domain::kSphere, 70, 7);
  test::SoA<T> soa(w);
  const size_t n = soa.x.size();
  EXPECT_EQ(
      simd::FindBadDirection<T>(n, soa.x.data(), soa.y.data(), soa.z.data(), kUnitTolerance<T>), n);
  for (size_t bad : {size_t{0}, size_t{5}, size_t{31}, n - 1}) {
    for (T value : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(), T(0.5),
                    T(1.001)}) {
      const T saved = soa.y[bad];
      soa.y[bad] = value;
      EXPECT_EQ(
          simd::FindBadDirection<T>(n, soa.x.data(), soa.y.data(), soa.z.data(), kUnitTolerance<T>),
          bad)
          << "value " << value;
      soa.y[bad] = saved;
    }
  }
}

TEST_P(SimdTarget, FindBadDirectionPointsAtTheFirstBadOne) {
  CheckFindBadDirection<float>();
  CheckFindBadDirection<double>();
}

}  // namespace
}  // namespace shs
