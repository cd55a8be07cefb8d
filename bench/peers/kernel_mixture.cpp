#include "peers/kernel_mixture.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "shs/error.h"
#include "validate.h"

namespace shs::peers {

using detail::Fail;
using detail::MixtureMass;
using detail::MixtureValue;

const char* KernelWindowName(KernelWindow window) {
  switch (window) {
    case KernelWindow::kBox:
      return "box";
    case KernelWindow::kFejer:
      return "fejer";
    case KernelWindow::kJackson:
      return "jackson";
  }
  return "?";
}

std::vector<Vector3d> FibonacciCentres(int count) {
  std::vector<Vector3d> centres(count);
  const double golden = (1 + std::sqrt(5.0)) / 2;
  for (int k = 0; k < count; ++k) {
    const double z = 1 - (2.0 * k + 1) / count, s = std::sqrt(std::max(0.0, 1 - z * z));
    const double phi = 2 * std::numbers::pi * (k / golden - std::floor(k / golden));
    centres[k] = {s * std::cos(phi), s * std::sin(phi), z};
  }
  return centres;
}

bool CholeskyFactor(std::vector<double>& a, int n) {
  // Row by row (Cholesky-Banachiewicz): L[i][j] = (A[i][j] - L[i][:j] . L[j][:j]) / L[j][j],
  // each dot product over contiguous rows.
  for (int i = 0; i < n; ++i) {
    double* ri = &a[static_cast<size_t>(i) * n];
    for (int j = 0; j <= i; ++j) {
      const double* rj = &a[static_cast<size_t>(j) * n];
      double s = ri[j];
      for (int k = 0; k < j; ++k) s -= ri[k] * rj[k];
      if (j < i) {
        ri[j] = s / rj[j];
      } else {
        if (!(s > 0)) return false;
        ri[i] = std::sqrt(s);
      }
    }
    for (int j = i + 1; j < n; ++j) ri[j] = 0;
  }
  return true;
}

void CholeskySolve(std::span<const double> factor, int n, std::span<double> x) {
  for (int i = 0; i < n; ++i) {
    const double* ri = &factor[static_cast<size_t>(i) * n];
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= ri[k] * x[k];
    x[i] = s / ri[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (int k = i + 1; k < n; ++k) s -= factor[static_cast<size_t>(k) * n + i] * x[k];
    x[i] = s / factor[static_cast<size_t>(i) * n + i];
  }
}

void WeightedGram(std::span<const double> b, int rows, int cols, std::span<const double> d,
                  std::span<double> out) {
  // Four rows of B d at a time against each earlier row, so that row k streams once per block.
  std::vector<double> bd(static_cast<size_t>(4) * cols);
  for (int i0 = 0; i0 < rows; i0 += 4) {
    const int ni = std::min(4, rows - i0);
    for (int r = 0; r < ni; ++r) {
      const double* bi = &b[static_cast<size_t>(i0 + r) * cols];
      for (int j = 0; j < cols; ++j) bd[static_cast<size_t>(r) * cols + j] = bi[j] * d[j];
    }
    for (int k = 0; k < i0 + ni; ++k) {
      const double* bk = &b[static_cast<size_t>(k) * cols];
      double s[4] = {0, 0, 0, 0};
      for (int r = 0; r < ni; ++r) {
        const double* x = &bd[static_cast<size_t>(r) * cols];
        double acc = 0;
        for (int j = 0; j < cols; ++j) acc += x[j] * bk[j];
        s[r] = acc;
      }
      for (int r = 0; r < ni; ++r) {
        const int i = i0 + r;
        if (k <= i) {
          out[static_cast<size_t>(i) * rows + k] = s[r];
          out[static_cast<size_t>(k) * rows + i] = s[r];
        }
      }
    }
  }
}

KernelMixture::KernelMixture(int degree, ZonalKernel kernel, std::vector<Vector3d> centres)
    : degree_(degree),
      kernel_(std::move(kernel)),
      centres_(std::move(centres)),
      rows_(BasisCount(kernel_.degree())) {
  if (kernel_.degree() < degree) {
    Fail(ErrorCode::kInvalidArgument, "KernelMixture",
         "kernel degree " + std::to_string(kernel_.degree()) + " below the density's " +
             std::to_string(degree));
  }
  const int m = kernel_.degree(), cols = centre_count();
  // A[i][j] = lambda_l Y_i(mu_j).
  a_.assign(static_cast<size_t>(rows_) * cols, 0.0);
  std::vector<double> y(static_cast<size_t>(rows_));
  for (int j = 0; j < cols; ++j) {
    EvalBasisReference<double>(Domain::kSphere, m, centres_[j], y);
    for (int l = 0; l <= m; ++l) {
      const double lambda = kernel_.FunkHecke(l);
      for (int mm = -l; mm <= l; ++mm) {
        const int i = BasisIndex(l, mm);
        a_[static_cast<size_t>(i) * cols + j] = lambda * y[i];
      }
    }
  }
  factor_.assign(static_cast<size_t>(rows_) * rows_, 0.0);
  const std::vector<double> ones(cols, 1.0);
  WeightedGram(a_, rows_, cols, ones, factor_);
  if (!CholeskyFactor(factor_, rows_)) {
    Fail(ErrorCode::kInvalidArgument, "KernelMixture",
         "A A^T is not positive definite with " + std::to_string(cols) +
             " centres at kernel degree " + std::to_string(m));
  }
}

std::vector<double> KernelMixture::Padded(std::span<const double> c) const {
  if (c.size() != static_cast<size_t>(BasisCount(degree_))) {
    Fail(ErrorCode::kInvalidArgument, "KernelMixture",
         "expected " + std::to_string(BasisCount(degree_)) + " coefficients, got " +
             std::to_string(c.size()));
  }
  std::vector<double> x(static_cast<size_t>(rows_), 0.0);
  std::copy(c.begin(), c.end(), x.begin());
  return x;
}

std::vector<double> KernelMixture::Transposed(std::span<const double> y) const {
  const int cols = centre_count();
  std::vector<double> a(static_cast<size_t>(cols), 0.0);
  for (int i = 0; i < rows_; ++i) {
    const double* row = &a_[static_cast<size_t>(i) * cols];
    const double yi = y[i];
    for (int j = 0; j < cols; ++j) a[j] += row[j] * yi;
  }
  return a;
}

std::vector<double> KernelMixture::MinimumNorm(std::span<const double> c, int refinements) const {
  const std::vector<double> target = Padded(c);
  std::vector<double> y = target;
  CholeskySolve(factor_, rows_, y);
  std::vector<double> a = Transposed(y);
  for (int it = 0; it < refinements; ++it) CorrectResidual(target, a);
  return a;
}

void KernelMixture::CorrectResidual(std::span<const double> target, std::vector<double>& a) const {
  std::vector<double> r = Coefficients(a);
  for (int i = 0; i < rows_; ++i) r[i] = target[i] - r[i];
  CholeskySolve(factor_, rows_, r);
  const std::vector<double> correction = Transposed(r);
  for (size_t j = 0; j < a.size(); ++j) a[j] += correction[j];
}

std::vector<double> KernelMixture::MinimumL1(std::span<const double> c, int iterations) const {
  const int cols = centre_count();
  const std::vector<double> target = Padded(c);
  std::vector<double> a = MinimumNorm(c);
  std::vector<double> d(static_cast<size_t>(cols)), gram(static_cast<size_t>(rows_) * rows_);
  double peak = 0;
  for (double v : a) peak = std::max(peak, std::fabs(v));
  double eps = peak;
  for (int it = 0; it < iterations; ++it) {
    for (int j = 0; j < cols; ++j) d[j] = std::sqrt(a[j] * a[j] + eps * eps);
    WeightedGram(a_, rows_, cols, d, gram);
    if (!CholeskyFactor(gram, rows_)) break;  // keep the last iterate
    std::vector<double> y = target;
    CholeskySolve(gram, rows_, y);
    a = Transposed(y);
    for (int j = 0; j < cols; ++j) a[j] *= d[j];
    eps = std::max(eps / 4, 1e-6 * peak);
  }
  // Minimum-norm correction of the residual with the well-conditioned unweighted factor.
  CorrectResidual(target, a);
  return a;
}

std::vector<double> KernelMixture::Coefficients(std::span<const double> a) const {
  const int cols = centre_count();
  std::vector<double> c(static_cast<size_t>(rows_), 0.0);
  for (int i = 0; i < rows_; ++i) {
    const double* row = &a_[static_cast<size_t>(i) * cols];
    double s = 0;
    for (int j = 0; j < cols; ++j) s += row[j] * a[j];
    c[i] = s;
  }
  return c;
}

double KernelMixture::Evaluate(std::span<const double> a, const Vector3d& w) const {
  return MixtureValue(kernel_, centres_, a, w);
}

double KernelMixture::ProposalMass(std::span<const double> a) const {
  return MixtureMass(kernel_, a);
}

double KernelMixture::Residual(std::span<const double> a, std::span<const double> c) const {
  const std::vector<double> target = Padded(c), fitted = Coefficients(a);
  double err = 0, scale = 0;
  for (int i = 0; i < rows_; ++i) {
    err = std::max(err, std::fabs(fitted[i] - target[i]));
    scale = std::max(scale, std::fabs(target[i]));
  }
  return err / scale;
}

}  // namespace shs::peers
