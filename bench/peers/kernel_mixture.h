// The kernel-mixture proposal as the measuring tools see it: the engine's zonal kernel
// (engine/src/proposal/kernel_grid.h) under the peers' names, and the alternatives to the engine's
// grid weights that bench/proposal_acceptance measures: Fibonacci centres, and minimum-norm or
// near-minimal L1 weights through a dense Cholesky solve. Research code: libshs holds none of it.
#pragma once

#include <span>
#include <vector>

#include "proposal/kernel_grid.h"
#include "shs/basis.h"

namespace shs::peers {

using detail::KernelWindow;
using detail::ZonalKernel;

// "box", "fejer" or "jackson".
const char* KernelWindowName(KernelWindow window);

// J points spread evenly over the sphere: the Fibonacci lattice z_k = 1 - (2k + 1) / J,
// phi_k = 2 pi k / golden ratio.
std::vector<Vector3d> FibonacciCentres(int count);

// Dense lower Cholesky factor of a symmetric positive definite n x n matrix (row-major), and
// solves with it. Returns false (and leaves `a` partly overwritten) on a non-positive pivot.
bool CholeskyFactor(std::vector<double>& a, int n);
void CholeskySolve(std::span<const double> factor, int n, std::span<double> x);

// G = B diag(d) B^T for row-major B (rows x cols), lower triangle filled (and mirrored).
void WeightedGram(std::span<const double> b, int rows, int cols, std::span<const double> d,
                  std::span<double> out);

class KernelMixture {
 public:
  // Builds A (rows (M + 1)^2, M = kernel.degree() >= degree, one column per centre), A A^T
  // and its Cholesky factor: the per-degree setup. Throws shs::Error (kInvalidArgument) if
  // M < degree or A A^T is not positive definite (too few or degenerate centres).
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
  // a += A+ (target - A a): one step of iterative refinement of A a = target.
  void CorrectResidual(std::span<const double> target, std::vector<double>& a) const;

  int degree_;
  ZonalKernel kernel_;
  std::vector<Vector3d> centres_;
  int rows_;
  std::vector<double> a_;       // rows_ x J, row-major
  std::vector<double> factor_;  // Cholesky factor of A A^T, rows_ x rows_
};

}  // namespace shs::peers
