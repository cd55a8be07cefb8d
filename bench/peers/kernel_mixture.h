// The kernel-mixture proposal of issue 8, as a measuring tool (no sampler yet): write a density
// of degree L exactly as a signed mixture of one non-negative zonal kernel about J centres,
//   f(w) = sum_j a_j K(w . mu_j),   so   g(w) = sum_j |a_j| K(w . mu_j) >= |f(w)| >= f+(w),
// and exact mode's acceptance with g as its proposal is Z+ / W_g, W_g = sum_j |a_j| int K.
//
// Funk-Hecke: for K(t) = sum_l k_l P_l(t), the SH coefficients of K(w . mu) are lambda_l
// Y_l^m(mu), lambda_l = 2 pi int_{-1}^{1} K(t) P_l(t) dt = 4 pi k_l / (2l + 1), and
// int K(w . mu) dw = 2 pi int K(t) dt = lambda_0. So the coefficients of the mixture are A a,
// A[i][j] = lambda_{l(i)} Y_i(mu_j), i over the (M + 1)^2 functions of the kernel's degree M >= L
// (f's coefficients padded with zeros above L).
#pragma once

#include <span>
#include <vector>

#include "shs/basis.h"

namespace shs::peers {

// The window w_l of the kernel's square root q(t) = sum_{l <= n} w_l (2l + 1) / (4 pi) P_l(t):
// a box (the Christoffel-Darboux kernel, the sharpest square of degree n at t = 1), Fejer's
// triangle w_l = 1 - l / (n + 1), or Jackson's (the square of Fejer's, renormalized: lower
// side lobes, a wider peak).
enum class KernelWindow { kBox, kFejer, kJackson };

const char* KernelWindowName(KernelWindow window);

// K(t) = q(t)^2 of degree 2n, non-negative by construction.
class ZonalKernel {
 public:
  ZonalKernel(int root_degree, KernelWindow window);

  int degree() const { return 2 * root_degree_; }
  KernelWindow window() const { return window_; }
  // K(t), evaluated as the square of q (so never negative).
  double operator()(double t) const;
  // k_l: K(t) = sum_l k_l P_l(t), l = 0..degree().
  std::span<const double> legendre() const { return legendre_; }
  // lambda_l = 4 pi k_l / (2l + 1), the SH coefficients of K(w . mu) over Y_l^m(mu).
  double FunkHecke(int l) const;
  // int K(w . mu) dw over the sphere = lambda_0.
  double Mass() const { return FunkHecke(0); }

 private:
  int root_degree_;
  KernelWindow window_;
  std::vector<double> root_;      // q's coefficients in P_l
  std::vector<double> legendre_;  // k_l
};

// J points spread evenly over the sphere: the Fibonacci lattice z_k = 1 - (2k + 1) / J,
// phi_k = 2 pi k / golden ratio.
std::vector<Vector3d> FibonacciCentres(int count);

// Dense lower Cholesky factor of a symmetric positive definite n x n matrix (row-major), and
// solves with it. Returns false (and leaves `a` partly overwritten) on a non-positive pivot.
bool CholeskyFactor(std::vector<double>& a, int n);
void CholeskySolve(std::span<const double> factor, int n, std::span<double> x);

class KernelMixture {
 public:
  // Builds A (rows (M + 1)^2, M = kernel.degree() >= degree, one column per centre), A A^T
  // and its Cholesky factor: the per-degree setup. Throws std::invalid_argument if M < degree
  // or A A^T is not positive definite (too few or degenerate centres).
  KernelMixture(int degree, ZonalKernel kernel, std::vector<Vector3d> centres);

  int degree() const { return degree_; }
  const ZonalKernel& kernel() const { return kernel_; }
  int rows() const { return rows_; }
  int centre_count() const { return static_cast<int>(centres_.size()); }
  std::span<const Vector3d> centres() const { return centres_; }

  // The minimum-norm weights a = A^T (A A^T)^{-1} c, c of f's degree (padded with zeros):
  // one solve with the stored factor and one product with A^T per vector. Each refinement
  // (for ill-conditioned A A^T, as with J = (L + 1)^2 centres at L = 16) adds a product with
  // A and another solve: y += (A A^T)^{-1} (c - A A^T y).
  std::vector<double> MinimumNorm(std::span<const double> c, int refinements = 0) const;
  // Near-minimal sum |a_j| subject to A a = c: iteratively reweighted least squares from the
  // minimum-norm weights, a <- D A^T (A D A^T)^{-1} c, D = diag(sqrt(a_j^2 + eps^2)), eps
  // shrinking by 4 per iteration down to 1e-6 of max |a|; each iteration factors A D A^T.
  // A last minimum-norm correction a += A^+ (c - A a) makes A a = c to the stored factor's
  // accuracy.
  std::vector<double> MinimumL1(std::span<const double> c, int iterations) const;

  // A a: the SH coefficients (degree M) of sum_j a_j K(w . mu_j).
  std::vector<double> Coefficients(std::span<const double> a) const;
  // sum_j a_j K(w . mu_j), directly from the kernel (independent of A and lambda_l).
  double Evaluate(std::span<const double> a, const Vector3d& w) const;
  // W_g = lambda_0 sum_j |a_j|.
  double ProposalMass(std::span<const double> a) const;
  // max_i |(A a - c)_i| / max_i |c_i|, c padded with zeros.
  double Residual(std::span<const double> a, std::span<const double> c) const;

 private:
  std::vector<double> Padded(std::span<const double> c) const;
  std::vector<double> Transposed(std::span<const double> y) const;  // A^T y

  int degree_;
  ZonalKernel kernel_;
  std::vector<Vector3d> centres_;
  int rows_;
  std::vector<double> a_;       // rows_ x J, row-major
  std::vector<double> factor_;  // Cholesky factor of A A^T, rows_ x rows_
};

// G = B diag(d) B^T for row-major B (rows x cols), lower triangle filled (and mirrored).
void WeightedGram(std::span<const double> b, int rows, int cols, std::span<const double> d,
                  std::span<double> out);

}  // namespace shs::peers
