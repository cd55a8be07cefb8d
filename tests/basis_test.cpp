// Basis functions against the conventions of engine/DESIGN.md section 1: closed forms,
// orthonormality, Unsold's identity, an independent oracle (Boost.Math), extremes and argument
// checks.
#include "shs/basis.h"

#include <gtest/gtest.h>

#include <boost/math/special_functions/spherical_harmonic.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "numerics/quadrature.h"
#include "shs/error.h"
#include "support.h"

namespace shs {
namespace {

using test::BandScale;
using test::EvaluateBasis;
using test::Evaluator;
using test::TestDirections;

constexpr double kPi = std::numbers::pi;
constexpr Evaluator kAllEvaluators[] = {
    Evaluator::kReferenceDouble, Evaluator::kReferenceLongDouble, Evaluator::kScalarFloat,
    Evaluator::kScalarDouble,    Evaluator::kBatchFloat,          Evaluator::kBatchDouble};
constexpr Evaluator kDoubleEvaluators[] = {Evaluator::kReferenceDouble, Evaluator::kScalarDouble,
                                           Evaluator::kBatchDouble};

bool IsFloat(Evaluator e) { return e == Evaluator::kScalarFloat || e == Evaluator::kBatchFloat; }

TEST(BasisIndex, FollowsTheDesignOrdering) {
  EXPECT_EQ(BasisCount(0), 1);
  EXPECT_EQ(BasisCount(8), 81);
  EXPECT_EQ(BasisIndex(0, 0), 0);
  EXPECT_EQ(BasisIndex(1, -1), 1);
  EXPECT_EQ(BasisIndex(1, 1), 3);
  EXPECT_EQ(BasisIndex(2, -2), 4);
  EXPECT_EQ(BasisIndex(8, 8), 80);
}

// Y_0^0 .. Y_2^2 in Cartesian form, no Condon-Shortley phase (engine/DESIGN.md section 1).
std::vector<double> SphereClosedForm(const Vector3d& w) {
  const double x = w.x, y = w.y, z = w.z;
  const double c0 = 0.5 / std::sqrt(kPi), c1 = std::sqrt(3 / (4 * kPi));
  const double c2 = 0.5 * std::sqrt(15 / kPi), c20 = 0.25 * std::sqrt(5 / kPi);
  return {c0,
          c1 * y,
          c1 * z,
          c1 * x,
          c2 * x * y,
          c2 * y * z,
          c20 * (3 * z * z - 1),
          c2 * x * z,
          0.5 * c2 * (x * x - y * y)};
}

// H_0^0, H_1^{-1,0,1}: P_1^1(2z-1) = 2 sqrt(z(1-z)), so H_1^{+-1} = sqrt(6/pi) sqrt(z(1-z))
// {sin, cos}(phi), with 1 - z = s^2 / (1 + z) to stay accurate at the pole.
std::vector<double> HemisphereClosedForm(const Vector3d& w) {
  const double s = std::hypot(w.x, w.y), z = w.z;
  const double cos_phi = s > 0 ? w.x / s : 1, sin_phi = s > 0 ? w.y / s : 0;
  const double radial = std::sqrt(6 / kPi) * std::sqrt(std::max(0.0, z * s * s / (1 + z)));
  return {1 / std::sqrt(2 * kPi), radial * sin_phi, std::sqrt(3 / (2 * kPi)) * (2 * z - 1),
          radial * cos_phi};
}

// Every evaluator against a closed form of all basis functions to `degree`.
void CheckClosedForm(Domain domain, int degree, std::vector<double> (*closed_form)(const Vector3d&),
                     double float_tol, double double_tol) {
  const auto w = TestDirections(domain, 200, 1);
  const size_t count = static_cast<size_t>(BasisCount(degree));
  for (Evaluator e : kAllEvaluators) {
    const auto values = EvaluateBasis(e, domain, degree, w);
    const double tol = IsFloat(e) ? float_tol : double_tol;
    for (size_t k = 0; k < w.size(); ++k) {
      const auto expected = closed_form(w[k]);
      for (size_t i = 0; i < count; ++i) {
        ASSERT_NEAR(values[k * count + i], expected[i], tol)
            << test::EvaluatorName(e) << " basis " << i << " at direction " << k;
      }
    }
  }
}

TEST(BasisClosedForm, SphereMatchesCartesianPolynomials) {
  CheckClosedForm(Domain::kSphere, 2, SphereClosedForm, 1e-6, 1e-14);
}

TEST(BasisClosedForm, SphereMatchesDesignConstants) {
  // The six-digit constants engine/DESIGN.md section 1 quotes, at directions where the polynomial
  // is 1.
  const double r = std::sqrt(0.5);
  const auto v = EvaluateBasis(Evaluator::kBatchDouble, Domain::kSphere, 2,
                               std::vector<Vector3d>{{r, r, 0}, {0, 0, 1}, {1, 0, 0}});
  EXPECT_NEAR(v[0 * 9 + 4] * 2, 1.092548, 1e-6);               // Y_2^-2 = 1.092548 xy, xy = 1/2
  EXPECT_NEAR(v[1 * 9 + 6] / 2, 0.315392, 1e-6);               // Y_2^0 = 0.315392 (3z^2 - 1)
  EXPECT_NEAR(v[2 * 9 + 8], 0.546274, 1e-6);                   // Y_2^2 = 0.546274 (x^2 - y^2)
  EXPECT_NEAR(v[2 * 9 + 3], std::sqrt(3 / (4 * kPi)), 1e-15);  // +c x: no Condon-Shortley
}

TEST(BasisClosedForm, HemisphereMatchesGautron) {
  CheckClosedForm(Domain::kHemisphere, 1, HemisphereClosedForm, 2e-6, 1e-13);
}

// Gram matrix by a quadrature that is exact for products of degree-L functions:
// Gauss-Legendre in cos(theta) (sphere) or 2 cos(theta) - 1 (hemisphere), equispaced in phi.
double MaxGramError(Evaluator e, Domain domain, int degree) {
  const auto rule = detail::GaussLegendre(degree + 2);
  const int n_phi = 2 * degree + 2;
  std::vector<Vector3d> w;
  std::vector<double> weight;
  for (size_t a = 0; a < rule.nodes.size(); ++a) {
    const double x = rule.nodes[a];
    const double z = domain == Domain::kSphere ? x : 0.5 * (x + 1);
    const double jacobian = domain == Domain::kSphere ? 1 : 0.5;
    for (int b = 0; b < n_phi; ++b) {
      const double phi = 2 * kPi * (b + 0.5) / n_phi, s = std::sqrt(1 - z * z);
      w.push_back({s * std::cos(phi), s * std::sin(phi), z});
      weight.push_back(rule.weights[a] * jacobian * 2 * kPi / n_phi);
    }
  }
  const auto values = EvaluateBasis(e, domain, degree, w);
  const size_t count = static_cast<size_t>(BasisCount(degree));
  std::vector<double> gram(count * count, 0.0);
  for (size_t k = 0; k < w.size(); ++k) {
    const double* v = &values[k * count];
    for (size_t i = 0; i < count; ++i) {
      const double wi = weight[k] * v[i];
      for (size_t j = i; j < count; ++j) gram[i * count + j] += wi * v[j];
    }
  }
  double worst = 0;
  for (size_t i = 0; i < count; ++i) {
    for (size_t j = i; j < count; ++j) {
      worst = std::max(worst, std::fabs(gram[i * count + j] - (i == j ? 1.0 : 0.0)));
    }
  }
  return worst;
}

TEST(BasisOrthonormality, GramIsIdentityToDegree32InDouble) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (Evaluator e : {Evaluator::kReferenceDouble, Evaluator::kBatchDouble}) {
      EXPECT_LT(MaxGramError(e, domain, 32), 1e-10)
          << test::EvaluatorName(e) << " " << DomainName(domain);
    }
  }
}

TEST(BasisOrthonormality, GramIsIdentityToDegree16InFloat) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    EXPECT_LT(MaxGramError(Evaluator::kBatchFloat, domain, 16), 1e-5) << DomainName(domain);
  }
}

// Worst relative error of Unsold's identity sum_m Y_lm^2 = (2l+1) / area over bands <= degree.
double MaxUnsoldError(const std::vector<double>& values, Domain domain, int degree, size_t n) {
  const size_t count = static_cast<size_t>(BasisCount(degree));
  double worst = 0;
  for (size_t k = 0; k < n; ++k) {
    for (int l = 0; l <= degree; ++l) {
      double sum = 0;
      for (int m = -l; m <= l; ++m) {
        const double v = values[k * count + static_cast<size_t>(BasisIndex(l, m))];
        sum += v * v;
      }
      const double expected = (2 * l + 1) / DomainArea(domain);
      worst = std::max(worst, std::fabs(sum - expected) / expected);
      if (!std::isfinite(sum)) return HUGE_VAL;
    }
  }
  return worst;
}

TEST(BasisUnsold, DoubleHoldsTo1e13UpToBand100) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto w = TestDirections(domain, 64, 3);
    for (Evaluator e : kDoubleEvaluators) {
      const auto values = EvaluateBasis(e, domain, 100, w);
      EXPECT_LE(MaxUnsoldError(values, domain, 100, w.size()), 1e-13)
          << test::EvaluatorName(e) << " " << DomainName(domain);
    }
  }
}

TEST(BasisUnsold, FloatHoldsTo2e5UpToBand30) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto w = TestDirections(domain, 256, 4);
    for (Evaluator e : {Evaluator::kScalarFloat, Evaluator::kBatchFloat}) {
      const auto values = EvaluateBasis(e, domain, 30, w);
      EXPECT_LE(MaxUnsoldError(values, domain, 30, w.size()), 2e-5)
          << test::EvaluatorName(e) << " " << DomainName(domain);
    }
  }
}

TEST(BasisUnsold, DoubleStaysFiniteAndBoundedAtBand1000) {
  constexpr int kDegree = 1000;
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto w = TestDirections(domain, 12, 5);
    for (Evaluator e : {Evaluator::kReferenceDouble, Evaluator::kBatchDouble}) {
      const auto values = EvaluateBasis(e, domain, kDegree, w);
      const size_t count = static_cast<size_t>(BasisCount(kDegree));
      for (size_t k = 0; k < w.size(); ++k) {
        for (int l = 0; l <= kDegree; l += 37) {
          for (int m = -l; m <= l; ++m) {
            const double v = values[k * count + static_cast<size_t>(BasisIndex(l, m))];
            ASSERT_TRUE(std::isfinite(v)) << test::EvaluatorName(e) << " l " << l << " m " << m;
            ASSERT_LE(std::fabs(v), BandScale(domain, l) * (1 + 1e-9));
          }
        }
      }
      EXPECT_LE(MaxUnsoldError(values, domain, kDegree, w.size()), 1e-11)
          << test::EvaluatorName(e) << " " << DomainName(domain);
    }
  }
}

// Boost.Math's complex Y_n^m carries the Condon-Shortley phase (-1)^m and e^{i m phi}:
// ours is sqrt(2) (-1)^m {Re, Im} Y_n^|m|. HSH are the same functions at cos t' = 2 cos t - 1,
// with sqrt(2) more normalization.
double BoostBasis(Domain domain, const Vector3d& w, int l, int m) {
  const double rho = std::hypot(w.x, w.y), phi = std::atan2(w.y, w.x);
  double t = std::atan2(rho, w.z), norm = 1;
  if (domain == Domain::kHemisphere) {
    // cos^2(t'/2) = cos t and sin^2(t'/2) = 1 - cos t = rho^2 / (1 + cos t): accurate at the
    // rim and at the pole, where acos(2z - 1) would not be.
    const double z = std::max(w.z, 0.0);
    t = 2 * std::atan2(std::sqrt(rho * rho / (1 + z)), std::sqrt(z));
    norm = std::numbers::sqrt2;
  }
  const unsigned n = static_cast<unsigned>(l);
  if (m == 0) return norm * boost::math::spherical_harmonic_r(n, 0, t, phi);
  const double phase = (m % 2 == 0) ? 1 : -1;
  const double part = m > 0 ? boost::math::spherical_harmonic_r(n, m, t, phi)
                            : boost::math::spherical_harmonic_i(n, -m, t, phi);
  return norm * std::numbers::sqrt2 * phase * part;
}

TEST(BasisOracle, AgreesWithBoostMathTo1e12UpToDegree64) {
  constexpr int kDegree = 64;
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto w = TestDirections(domain, 40, 6);
    for (Evaluator e : kDoubleEvaluators) {
      const auto values = EvaluateBasis(e, domain, kDegree, w);
      double worst = 0;
      for (size_t k = 0; k < w.size(); ++k) {
        for (int l = 0; l <= kDegree; ++l) {
          for (int m = -l; m <= l; ++m) {
            const double ours = values[k * BasisCount(kDegree) + BasisIndex(l, m)];
            const double error =
                std::fabs(ours - BoostBasis(domain, w[k], l, m)) / BandScale(domain, l);
            worst = std::max(worst, error);
          }
        }
      }
      EXPECT_LE(worst, 1e-12) << test::EvaluatorName(e) << " " << DomainName(domain);
    }
  }
}

TEST(BasisExtremes, PolesAndRimTakeTheirExactValues) {
  constexpr int kDegree = 40;
  for (Evaluator e : kAllEvaluators) {
    const double tol = IsFloat(e) ? 2e-5 : 1e-12;
    // Sphere: at z = +-1 only m = 0 survives, Y_l^0 = (+-1)^l sqrt((2l+1)/4pi).
    const auto v =
        EvaluateBasis(e, Domain::kSphere, kDegree, std::vector<Vector3d>{{0, 0, 1}, {0, 0, -1}});
    // Hemisphere: at the pole the same; on the rim (z = 0) H_l^0 = (-1)^l sqrt((2l+1)/2pi).
    const auto h = EvaluateBasis(e, Domain::kHemisphere, kDegree,
                                 std::vector<Vector3d>{{0, 0, 1}, {1, 0, 0}, {0.6, -0.8, -1e-17}});
    const size_t count = static_cast<size_t>(BasisCount(kDegree));
    for (int l = 0; l <= kDegree; ++l) {
      const double sign = l % 2 == 0 ? 1 : -1;
      for (int m = -l; m <= l; ++m) {
        const size_t i = static_cast<size_t>(BasisIndex(l, m));
        const double s = BandScale(Domain::kSphere, l), hs = BandScale(Domain::kHemisphere, l);
        EXPECT_NEAR(v[i] / s, m == 0 ? 1 : 0, tol) << test::EvaluatorName(e);
        EXPECT_NEAR(v[count + i] / s, m == 0 ? sign : 0, tol) << test::EvaluatorName(e);
        EXPECT_NEAR(h[i] / hs, m == 0 ? 1 : 0, tol) << test::EvaluatorName(e);
        EXPECT_NEAR(h[count + i] / hs, m == 0 ? sign : 0, tol) << test::EvaluatorName(e);
        EXPECT_NEAR(h[2 * count + i] / hs, m == 0 ? sign : 0, tol) << test::EvaluatorName(e);
      }
    }
  }
}

TEST(BasisExtremes, ZSlightlyAboveOneIsClampedNotNaN) {
  const std::vector<Vector3d> w = {
      {0, 0, std::nextafter(1.0, 2.0)}, {0, 0, std::nextafter(-1.0, -2.0)}, {1e-9, 0, 1 + 4e-16}};
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (Evaluator e : kAllEvaluators) {
      for (double v : EvaluateBasis(e, domain, 24, w)) {
        ASSERT_TRUE(std::isfinite(v)) << test::EvaluatorName(e);
      }
    }
  }
}

// Runs f, which must throw shs::Error, and returns its message.
template <class F>
std::string ErrorMessage(F&& f) {
  try {
    f();
  } catch (const Error& error) {
    EXPECT_EQ(error.code(), ErrorCode::kInvalidArgument);
    return error.what();
  }
  ADD_FAILURE() << "no shs::Error thrown";
  return {};
}

TEST(BasisErrors, BadArgumentsNameTheValue) {
  std::vector<double> out(100), x = {1, 0}, y = {0, 1}, z = {0, 0}, f(2), g(2);
  const DirectionBatch<double> w{x, y, z};
  EXPECT_NE(
      ErrorMessage([&] { EvalBasisBatch<double>(Domain::kSphere, -1, w, out); }).find("degree -1"),
      std::string::npos);
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisBatch<double>(Domain::kSphere, 1001, w, out);
            }).find("degree 1001"),
            std::string::npos);
  std::vector<float> outf(200), xf = {1}, yf = {0}, zf = {0};
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisBatch<float>(Domain::kSphere, 129, {xf, yf, zf}, outf);
            }).find("degree 129"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisBatch<double>(Domain::kSphere, 8, w, out);
            }).find("out holds 100 values, needs 162"),
            std::string::npos);
  std::vector<double> long_x = {1, 0, 0};
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisBatch<double>(Domain::kSphere, 1, {long_x, y, z}, out);
            }).find("differ in length"),
            std::string::npos);
  std::vector<double> bad_y = {0, 0.5};
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisBatch<double>(Domain::kSphere, 1, {x, bad_y, z}, out);
            }).find("direction 1 (0, 0.5, 0)"),
            std::string::npos);
  std::vector<double> nan_z = {0, std::nan("")};
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisBatch<double>(Domain::kSphere, 1, {x, y, nan_z}, out);
            }).find("direction 1"),
            std::string::npos);
  std::vector<double> coeffs(4, 0.5);
  EXPECT_NE(ErrorMessage([&] {
              EvalDensityProposal<double>(Domain::kSphere, 2, coeffs, w, f, g);
            }).find("4 coefficients given, degree 2 needs 9"),
            std::string::npos);
  coeffs[3] = std::numeric_limits<double>::infinity();
  EXPECT_NE(ErrorMessage([&] {
              EvalDensityProposal<double>(Domain::kSphere, 1, coeffs, w, f, g);
            }).find("coefficient 3 is inf"),
            std::string::npos);
  std::vector<float> huge = {3e38f, 3e38f, 0, 0}, ff(1), gf(1);
  EXPECT_NE(ErrorMessage([&] {
              EvalDensityProposal<float>(Domain::kSphere, 1, huge, {xf, yf, zf}, ff, gf);
            }).find("overflows float"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] {
              EvalBasisReference<double>(Domain::kSphere, 2, std::nan(""), 0.0, out);
            }).find("not finite"),
            std::string::npos);
}

}  // namespace
}  // namespace shs
