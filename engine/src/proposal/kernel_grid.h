// The kernel-mixture proposal (engine/DESIGN.md section 11; internal to the engine; no Highway or
// oneTBB here).
//
// A density of degree L is written exactly as a signed mixture of one non-negative zonal
// kernel about J centres,
//   f(w) = sum_j a_j K(w . mu_j),   so   g(w) = sum_j |a_j| K(w . mu_j) >= |f(w)| >= f+(w),
// and exact mode's acceptance with g as its proposal is Z+ / W_g, W_g = sum_j |a_j| int K.
//
// Funk-Hecke: for K(t) = sum_l k_l P_l(t), the SH coefficients of K(w . mu) are lambda_l
// Y_l^m(mu), lambda_l = 2 pi int_{-1}^{1} K(t) P_l(t) dt = 4 pi k_l / (2l + 1), and
// int K(w . mu) dw = 2 pi int K(t) dt = lambda_0. So the coefficients of the mixture are A a,
// A[i][j] = lambda_{l(i)} Y_i(mu_j), i over the (M + 1)^2 functions of the kernel's degree M >= L
// (f's coefficients padded with zeros above L).
//
// The engine's proposal (GetKernelTable): the squared Christoffel-Darboux kernel (box window)
// of root degree n = ceil(L / 2), so M = 2n is L or L + 1 and g is one SH evaluation of that
// degree; the centres and weights of KernelGrid (a product quadrature grid, about 2 (L + 1)^2
// centres, weights in O(L^3) without a solve). bench/proposal_acceptance measured the
// alternatives with KernelMixture (Fibonacci centres, minimum-norm weights A^+ c, IRLS
// weights, more centres, higher kernel degree; bench/results/proposal_acceptance.md): the
// grid's acceptance equals A^+ c's with 2x Fibonacci centres (32.1% against 31.9% at L = 24)
// at a ninth of the setup (105 against 900 us; bench/results/proposal_bench.md).
//
// Replayable samples of the kernel. A sample of g is a centre j
// picked by |a_j| and a sample of K(w . z) / int K rotated by centre j's frame, so one zonal
// sequence serves every centre and every vector. It is stored as one more lobe of the
// .shseq set (LobeRecord::kind = kernel, format version 2; sets without it are still written
// as version 1 and version 1 files load unchanged), baked by the same corrected Algorithm 1:
// the lobes' own uniform candidates (z = 1 - 2u, phi = 2 pi v), its own threshold stream,
// accept when r K(1) < K(z), skip bytes and checkpoints as for any lobe. Chosen over a separate
// baked object because everything downstream is then reused as it is: memory mapping,
// checksum and full validation at load (mass and bound checked against the kernel), cursors,
// checkpoints chosen per stream, the wrap / extend / fail policies, all three generators, and
// the sampler's batched pick-and-advance; only the bake's acceptance test, the extension's
// evaluation and a rotation after mapping are new. A separate object would have duplicated
// the file format, loader, validator and cursor code for one lobe. The cost: uniform
// candidates accept 1 / (n + 1)^2 (int K = (n + 1)^2 / (4 pi), K(1) = that squared), 1/169
// at L = 24, so about 1.5 bytes per stored sample and a bake of (n + 1)^2 candidates per
// sample. A candidate map concentrated towards +z would cut both, but needs a new candidate
// map in bake, replay and extension; measure first.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "shs/basis.h"

namespace shs::detail {

// The window w_l of the kernel's square root q(t) = sum_{l <= n} w_l (2l + 1) / (4 pi) P_l(t):
// a box (the Christoffel-Darboux kernel, the sharpest square of degree n at t = 1), Fejer's
// triangle w_l = 1 - l / (n + 1), or Jackson's (the square of Fejer's, renormalized: lower
// side lobes, a wider peak).
enum class KernelWindow { kBox, kFejer, kJackson };

// K(t) = q(t)^2 of degree 2n, non-negative by construction. Every window is non-negative, so
// |q(t)| <= q(1) and K peaks at t = 1.
class ZonalKernel {
 public:
  // Throws shs::Error (kInvalidArgument) for a negative root degree.
  ZonalKernel(int root_degree, KernelWindow window);

  int root_degree() const { return root_degree_; }
  int degree() const { return 2 * root_degree_; }
  KernelWindow window() const { return window_; }
  // K(t), evaluated as the square of q (so never negative), by Clenshaw's recurrence in plain
  // arithmetic: the same value on every CPU (baking decides acceptance with it).
  double operator()(double t) const;
  // out[k] = K(t[k]), the same arithmetic as operator(), a batch at a time.
  void Evaluate(size_t n, const double* t, double* out) const;
  // k_l: K(t) = sum_l k_l P_l(t), l = 0..degree().
  std::span<const double> legendre() const { return legendre_; }
  // lambda_l = 4 pi k_l / (2l + 1), the SH coefficients of K(w . mu) over Y_l^m(mu).
  double FunkHecke(int l) const;
  // int K(w . mu) dw over the sphere = lambda_0.
  double Mass() const { return FunkHecke(0); }
  // K(1), the maximum, padded by kLobeBoundPadding (relative) as lobe bounds are.
  double Bound() const;

 private:
  int root_degree_;
  KernelWindow window_;
  std::vector<double> root_;      // q's coefficients in P_l
  std::vector<double> legendre_;  // k_l
};

// sum_j a_j K(w . mu_j), directly from the kernel, and lambda_0 sum_j |a_j|, its mass with
// |a|: shared by both ways of choosing centres and weights below.
double MixtureValue(const ZonalKernel& kernel, std::span<const Vector3d> centres,
                    std::span<const double> a, const Vector3d& w);
double MixtureMass(const ZonalKernel& kernel, std::span<const double> a);

// The engine's weights: centres on a product grid exact for degree L + M, Gauss-Legendre in
// z (R = floor((L + M) / 2) + 1 rings) by P = L + M + 1 equispaced azimuths (alternate rings
// shifted by half a step), J = R P, about 2 (L + 1)^2. With h = sum c_lm / lambda_l Y_l^m,
// int h(mu) K(w . mu) dmu = f(w), and the grid integrates h(mu) K(w . mu) (degree L + M in mu)
// exactly, so a_j = q_j h(mu_j) (q_j the rule's weight) gives f = sum_j a_j K(w . mu_j)
// exactly: no linear solve. On an equal-weight spherical design these would be the
// minimum-norm weights A^+ c. Both directions cost O(L^3) through the grid's product form:
// per ring, Legendre sums over l for each m, then trigonometric sums over the azimuths.
class KernelGrid {
 public:
  // Throws shs::Error (kInvalidArgument) if kernel.degree() < degree or some lambda_l,
  // l <= degree, is not positive (h would not exist). `order` < degree + M gives a coarser
  // grid whose weights do not reproduce f: for estimates only (0: degree + M, exact).
  KernelGrid(int degree, ZonalKernel kernel, int order = 0);

  int degree() const { return degree_; }
  const ZonalKernel& kernel() const { return kernel_; }
  int rings() const { return static_cast<int>(ring_z_.size()); }
  int ring_size() const { return ring_size_; }
  int centre_count() const { return rings() * ring_size_; }
  // Ring-major: centre j = ring * ring_size() + k.
  std::span<const Vector3d> centres() const { return centres_; }

  // The weights a (centre_count()) of f with coefficients c of degree(); if `positive` is not
  // empty, also sum_j q_j max(f(mu_j), 0): the grid's estimate of Z+ (not exact, f+ has kinks).
  void Weights(std::span<const double> c, std::span<double> a, double* positive = nullptr) const;
  // A a: the SH coefficients of degree M of sum_j a_j K(w . mu_j).
  void Coefficients(std::span<const double> a, std::span<double> out) const;
  // sum_j a_j K(w . mu_j), directly from the kernel.
  double Evaluate(std::span<const double> a, const Vector3d& w) const;
  // W_g = lambda_0 sum_j |a_j|.
  double ProposalMass(std::span<const double> a) const;

 private:
  // lambda_l, l <= M, and 1 / lambda_l, l <= degree (throws if one of those is not positive).
  void SetLambdas();
  // `count` Gauss-Legendre rings: their z, weights, Theta, shifts' cos and sin, and centres.
  void PlaceRings(int count, double step);
  // synthesis_ and analysis_ for the azimuths phi_k = k step.
  void TabulateAzimuths(double step);
  // h's coefficients c_lm / lambda_l, so that int h(mu) K(w . mu) dmu = f(w).
  std::vector<double> Deconvolve(std::span<const double> c) const;
  // Ring r's cos then sin amplitudes per m <= L of v (degree L) at phi_k + d; sc, ss: scratch.
  void RingAmplitudes(int r, const double* v, std::span<double> sc, std::span<double> ss,
                      std::span<double> amplitudes) const;

  int degree_;
  ZonalKernel kernel_;
  int ring_size_;
  std::vector<double> ring_z_, ring_weight_;  // Gauss nodes, and weights times 2 pi / P
  std::vector<Vector3d> centres_;
  // Per ring, Y_l^m(ring, phi = 0) = Theta_l^|m| for l <= M, 0 <= m <= l, index l (l+1)/2 + m
  // (Y_l^-m is the same times sin(m phi), Y_l^m times cos(m phi)).
  std::vector<double> theta_;
  // Row-major tables of the azimuths phi_k = 2 pi k / P: synthesis_ [cos m phi_k, m <= L; then
  // sin] x k, analysis_ k x [cos m phi_k, m <= M; then sin]; and each ring's shift's cos and
  // sin of m d.
  std::vector<double> synthesis_, analysis_, shift_cos_, shift_sin_;
  std::vector<double> lambda_, inverse_lambda_;
};

// An orthonormal frame whose third axis is a centre: a direction w sampled about +z maps to
// w.x t + w.y b + w.z n.
struct KernelFrame {
  Vector3d t, b, n;
};

// A right-handed orthonormal frame with third axis n (unit), continuous but at n.z = -1
// (Duff et al. 2017, "Building an orthonormal basis, revisited").
KernelFrame FrameAbout(const Vector3d& n);

// The engine's proposal kernels go up to this degree: the kernel lobe's bake accepts
// 1 / (n + 1)^2 of its uniform candidates (1/289 at L = 32), and KernelMixture's A, which the
// benchmarks build, has (M + 1)^2 x 2 (M + 1)^2 entries, 19 MB at L = 32.
inline constexpr int kMaxKernelDegree = 32;

// n = ceil(L / 2): the root degree of the proposal kernel for densities of degree L.
constexpr int KernelRootDegree(int degree) { return (degree + 1) / 2; }

// The proposal kernel of degree-L densities alone (cheap: O(L^2)), for the bake and for
// validating a stored kernel lobe's mass and bound.
ZonalKernel ProposalKernel(int degree);

// Everything per degree L that a kernel-mixture density needs: the kernel, its centres and
// their frames, A and the Cholesky factor of A A^T.
struct KernelTable {
  int degree;
  KernelGrid grid;
  // Order L, about a quarter of grid's centres: kAuto's cheap forecast of W and Z+ (sums of
  // |h| and f+ on it are quadratures of the same integrals as on grid, a few per cent off).
  KernelGrid coarse;
  std::vector<KernelFrame> frames;  // one per centre, frames[j].n = grid.centres()[j]
};

// Built once per process and degree, on first use, and kept; thread-safe (one lock per
// degree, so degrees build concurrently). The reference stays valid for the process's life.
// Throws shs::Error (kUnsupported) past kMaxKernelDegree.
const KernelTable& GetKernelTable(int degree);

}  // namespace shs::detail
