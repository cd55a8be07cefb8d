// The kernel-mixture proposal (bench/peers/kernel_mixture.h): the kernel is
// non-negative and its Funk-Hecke coefficients are the sphere integrals they claim, the
// minimum-norm and L1 weights reproduce the coefficients (A a = c), the mixture evaluated from
// the kernel itself equals f, and g = sum |a_j| K >= f everywhere sampled.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "numerics/quadrature.h"
#include "peers/densities.h"
#include "peers/kernel_mixture.h"
#include "shs/basis.h"
#include "shs/error.h"

namespace shs::peers {
namespace {

double Dot(const Vector3d& a, const Vector3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

std::vector<double> Eval(int degree, const Vector3d& w) {
  std::vector<double> y(static_cast<size_t>(BasisCount(degree)));
  EvalBasisReference<double>(Domain::kSphere, degree, w, y);
  return y;
}

double Density(const std::vector<double>& c, const Vector3d& w, int degree) {
  const std::vector<double> y = Eval(degree, w);
  double f = 0;
  for (size_t i = 0; i < c.size(); ++i) f += c[i] * y[i];
  return f;
}

TEST(ZonalKernel, NonNegativeLegendreSeries) {
  for (KernelWindow window : {KernelWindow::kBox, KernelWindow::kFejer, KernelWindow::kJackson}) {
    for (int n : {1, 4, 12}) {
      const ZonalKernel kernel(n, window);
      const int m = kernel.degree();
      std::vector<double> p(static_cast<size_t>(m + 1));
      for (int q = 0; q <= 4000; ++q) {
        const double t = -1 + q / 2000.0;
        p[0] = 1;
        p[1] = t;
        for (int l = 2; l <= m; ++l) p[l] = ((2 * l - 1) * t * p[l - 1] - (l - 1) * p[l - 2]) / l;
        double series = 0;
        for (int l = 0; l <= m; ++l) series += kernel.legendre()[l] * p[l];
        EXPECT_GE(series, -1e-12 * kernel(1.0)) << KernelWindowName(window) << " n " << n;
        EXPECT_NEAR(series, kernel(t), 1e-11 * kernel(1.0)) << KernelWindowName(window);
      }
    }
  }
}

// SH coefficients of K(w . mu) by a product rule exact for the integrand's degree, against
// lambda_l Y_l^m(mu); and int K = 2 pi int K(t) dt = lambda_0.
TEST(ZonalKernel, FunkHeckeCoefficients) {
  const ZonalKernel kernel(5, KernelWindow::kBox);
  const int m = kernel.degree();
  const Vector3d mu = ObliqueAxis();
  const detail::GaussLegendreRule rule = detail::GaussLegendre(m + 1);
  const int phis = 2 * m + 2;
  std::vector<double> coeffs(static_cast<size_t>(BasisCount(m)), 0.0);
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    const double z = rule.nodes[q], s = std::sqrt(1 - z * z);
    for (int k = 0; k < phis; ++k) {
      const double phi = 2 * std::numbers::pi * (k + 0.5) / phis;
      const Vector3d w{s * std::cos(phi), s * std::sin(phi), z};
      const std::vector<double> y = Eval(m, w);
      const double weight = rule.weights[q] * 2 * std::numbers::pi / phis * kernel(Dot(w, mu));
      for (size_t i = 0; i < y.size(); ++i) coeffs[i] += weight * y[i];
    }
  }
  const std::vector<double> y_mu = Eval(m, mu);
  for (int l = 0; l <= m; ++l) {
    for (int mm = -l; mm <= l; ++mm) {
      const int i = BasisIndex(l, mm);
      EXPECT_NEAR(coeffs[i], kernel.FunkHecke(l) * y_mu[i], 1e-12 * kernel.Mass())
          << l << " " << mm;
    }
  }
  double integral = 0;
  for (size_t q = 0; q < rule.nodes.size(); ++q)
    integral += rule.weights[q] * kernel(rule.nodes[q]);
  EXPECT_NEAR(kernel.Mass(), 2 * std::numbers::pi * integral, 1e-13 * kernel.Mass());
}

void ExpectExactMixture(const KernelMixture& mixture, const std::vector<double>& c,
                        const std::vector<double>& a, const char* what) {
  const int degree = mixture.degree();
  EXPECT_LT(mixture.Residual(a, c), 1e-10) << what;
  double peak = 0;
  const std::vector<Vector3d> points = FibonacciCentres(3001);
  std::vector<double> f(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    f[k] = Density(c, points[k], degree);
    peak = std::max(peak, std::fabs(f[k]));
  }
  std::vector<double> abs_a(a.size());
  for (size_t j = 0; j < a.size(); ++j) abs_a[j] = std::fabs(a[j]);
  for (size_t k = 0; k < points.size(); ++k) {
    // The mixture from the kernel itself (no lambda_l, no A) is f, and g >= f.
    EXPECT_NEAR(mixture.Evaluate(a, points[k]), f[k], 1e-10 * peak) << what << " at " << k;
    EXPECT_GE(mixture.Evaluate(abs_a, points[k]), f[k] - 1e-10 * peak) << what << " at " << k;
  }
  EXPECT_NEAR(
      mixture.ProposalMass(abs_a),
      mixture.kernel().Mass() *
          [&] {
            double s = 0;
            for (double v : a) s += std::fabs(v);
            return s;
          }(),
      1e-12 * mixture.ProposalMass(a));
}

TEST(KernelMixture, MinimumNormReproducesDensity) {
  for (int degree : {2, 6}) {
    for (int per_row : {1, 2}) {
      const KernelMixture mixture(degree, ZonalKernel(degree / 2, KernelWindow::kBox),
                                  FibonacciCentres(per_row * BasisCount(degree)));
      for (const std::vector<double>& c :
           {HeatLobe(degree, 2.5 * degree, ObliqueAxis()), RandomCoefficients(degree, 3)}) {
        ExpectExactMixture(mixture, c, mixture.MinimumNorm(c), "minimum norm");
      }
    }
  }
}

TEST(KernelMixture, L1WeightsReproduceDensityAndShrinkMass) {
  const int degree = 6;
  const KernelMixture mixture(degree, ZonalKernel(degree / 2, KernelWindow::kBox),
                              FibonacciCentres(2 * BasisCount(degree)));
  const std::vector<double> c = HeatLobe(degree, 2.5 * degree, ObliqueAxis());
  const std::vector<double> a2 = mixture.MinimumNorm(c), a1 = mixture.MinimumL1(c, 8);
  ExpectExactMixture(mixture, c, a1, "L1");
  EXPECT_LT(mixture.ProposalMass(a1), mixture.ProposalMass(a2));
}

// A kernel of higher degree than the density: the padded rows must come out zero.
TEST(KernelMixture, HigherKernelDegree) {
  const int degree = 4;
  const KernelMixture mixture(degree, ZonalKernel(3, KernelWindow::kFejer),
                              FibonacciCentres(2 * BasisCount(6)));
  const std::vector<double> c = RandomCoefficients(degree, 11);
  ExpectExactMixture(mixture, c, mixture.MinimumNorm(c), "M = 6");
}

TEST(KernelMixture, RejectsLowKernelDegreeAndTooFewCentres) {
  EXPECT_THROW(KernelMixture(4, ZonalKernel(1, KernelWindow::kBox), FibonacciCentres(100)), Error);
  EXPECT_THROW(KernelMixture(4, ZonalKernel(2, KernelWindow::kBox), FibonacciCentres(10)), Error);
}

}  // namespace
}  // namespace shs::peers
