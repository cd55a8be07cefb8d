// The proposal g of a density, as the sampler sees it (engine/DESIGN.md section 3): entries
// picked by weight from an alias table, each drawing the samples of one stored lobe, placed
// into the entry's frame; and f and g evaluated together at a batch of directions. Everything
// is in the density's normalized scale (max |c| = 1). A new proposal is one subclass.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "proposal/alias_table.h"
#include "shs/density.h"
#include "shs/error.h"
#include "simd/basis.h"
#include "simd/series.h"

namespace shs::detail {

struct KernelTable;

// Coefficients (normalized) with zeros on both sides, as simd::EvalDensityOne reads them, and
// zeros up to `size` when the proposal's degree is above the density's; with the density's
// domain and degree, for f at one direction. Movable until shared.
class PaddedCoefficients {
 public:
  PaddedCoefficients() = default;
  explicit PaddedCoefficients(size_t size)
      : values_(size + 2 * simd::kOneDirectionPadding, 0.0), size_(size) {}
  PaddedCoefficients(PaddedCoefficients&& other) noexcept;
  PaddedCoefficients& operator=(PaddedCoefficients&& other) noexcept;
  ~PaddedCoefficients();

  // The first `size` of `values` (zeros past them), in place, of a density of `degree` (at
  // most these coefficients') on the hemisphere or the sphere.
  void Assign(std::span<const double> values, size_t size, bool hemisphere, int degree);

  const double* data() const { return values_.data() + simd::kOneDirectionPadding; }
  std::span<const double> span() const { return {data(), size_}; }
  std::span<double> span() { return {values_.data() + simd::kOneDirectionPadding, size_}; }
  // f = sum c_i Y_i at one direction. Up to simd::kMaxSeriesDegree the order series
  // (simd/series.h) take over from the kTableAfter-th call: their setup costs about as many
  // calls as that, so a density asked a few times never pays it (below degree 3 the terms are
  // summed inline from ten constants instead). Thread-safe.
  double F(const Vector3d& w) const {
    if (const Table* t = series_.table.load(std::memory_order_acquire)) [[likely]] {
      if (degree_ <= simd::kMaxLowDegree) {
        return simd::EvalLowDegree(hemisphere_, degree_, t->values(), w.x, w.y, w.z, nullptr);
      }
      return t->series(hemisphere_, degree_, t->values(), w.x, w.y, w.z);
    }
    return SlowF(w);
  }
  // f and the signed lobes' g = max(sum_i max(c_i Y_i, 0), f+), as simd::EvalDensityOne, the
  // same way through simd::EvalOrderLobes.
  simd::LobesFG LobesFG(const Vector3d& w) const {
    if (const Table* t = lobes_.table.load(std::memory_order_acquire)) [[likely]] {
      if (degree_ <= simd::kMaxLowDegree) {
        double g;
        const double f = simd::EvalLowDegree(hemisphere_, degree_, t->values(), w.x, w.y, w.z, &g);
        return {f, g};
      }
      return t->lobes(hemisphere_, degree_, t->values(), w.x, w.y, w.z);
    }
    return SlowLobesFG(w);
  }

 private:
  // A table built from the coefficients on first need, with the kernel that reads it (the
  // other kernel null); its values follow it in the same allocation (one load fewer on the way
  // to them), on a cache line of their own: a row of eight doubles is then one line, never
  // two (malloc's 16-byte alignment made the one-direction pdf vary 1.3x from run to run).
  struct alignas(64) Table {
    simd::OrderSeriesFunction series;
    simd::OrderLobesFunction lobes;
    const double* values() const { return reinterpret_cast<const double*>(this + 1); }
    double* values() { return reinterpret_cast<double*>(this + 1); }
  };
  static_assert(sizeof(Table) % alignof(double) == 0);
  static void Free(const Table* table);
  struct Lazy {
    std::atomic<const Table*> table{nullptr};
    std::atomic<uint32_t> calls{0};
  };
  static void MoveLazy(Lazy& to, Lazy& from);
  static constexpr uint32_t kTableAfter = 8;
  const Table* Build(Lazy& lazy, bool lobes) const;
  double SlowF(const Vector3d& w) const;
  simd::LobesFG SlowLobesFG(const Vector3d& w) const;

  std::vector<double> values_;
  size_t size_ = 0;
  bool hemisphere_ = false;
  int degree_ = 0;
  mutable Lazy series_, lobes_;
};

// Scratch in double of kBatch directions and values, for the paths that work in double.
struct ProposalScratch {
  double *x, *y, *z, *f, *g;
  double *u = nullptr, *v = nullptr;  // the pipeline's, for PlaceWithBounds
  uint64_t* words = nullptr;          // 2 kBatch of them, the same
};

class ProposalDensity {
 public:
  virtual ~ProposalDensity() = default;

  virtual Proposal kind() const = 0;
  const AliasTable& alias() const { return alias_; }
  // The stored lobe that alias entry j draws from.
  std::span<const uint32_t> stored_lobes() const { return alias_.payloads(); }
  double mass() const { return mass_; }  // W
  double inverse_mass() const { return inverse_mass_; }
  // 1 / Z+ of the density, for its pdf per direction: negative until the density keeps it
  // (any thread, any number of times: the value is Z+'s).
  double inverse_positive_mass() const {
    return inverse_positive_mass_.load(std::memory_order_relaxed);
  }
  void KeepPositiveMass(double z) const {
    inverse_positive_mass_.store(1 / z, std::memory_order_relaxed);
  }
  // The signed lobes, for the paper's pdf and for reports; empty for other proposals.
  virtual std::span<const Density::Lobe> lobes() const { return {}; }
  // Whether samples are the stored lobes' candidate directions unchanged (no frame to apply).
  virtual bool places_in_lobe_frame() const = 0;

  // Directions of n draws of entries `picked`, from their candidates' generator words (a, b).
  virtual void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                     const uint64_t* b, float* x, float* y, float* z,
                     const ProposalScratch& scratch) const = 0;
  virtual void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a,
                     const uint64_t* b, double* x, double* y, double* z,
                     const ProposalScratch& scratch) const = 0;
  // Place, and g at the directions placed, where the proposal knows it from the draw (false:
  // it does not; nothing is written, and the caller places and evaluates).
  virtual bool PlaceWithG(bool, size_t, const uint32_t*, const uint64_t*, const uint64_t*, float*,
                          float*, float*, float*, const ProposalScratch&) const {
    return false;
  }
  virtual bool PlaceWithG(bool, size_t, const uint32_t*, const uint64_t*, const uint64_t*, double*,
                          double*, double*, double*, const ProposalScratch&) const {
    return false;
  }
  // Exact mode's squeeze: Place, with each draw's bound g >= f+ and squeeze s <= f known from
  // the draw, so that a draw with U g < s is accepted without f (false: the proposal has no
  // squeeze; nothing is written). Needs the scratch's u and v.
  virtual bool PlaceWithBounds(bool, size_t, const uint32_t*, const uint64_t*, const uint64_t*,
                               float*, float*, float*, float*, float*,
                               const ProposalScratch&) const {
    return false;
  }
  virtual bool PlaceWithBounds(bool, size_t, const uint32_t*, const uint64_t*, const uint64_t*,
                               double*, double*, double*, double*, double*,
                               const ProposalScratch&) const {
    return false;
  }
  // f alone at n directions, for the draws the squeeze leaves: asked only of a proposal whose
  // PlaceWithBounds is true, which overrides these.
  virtual void EvaluateFOnly(size_t, const float*, const float*, const float*, float*) const {
    throw Error(ErrorCode::kInternal, "EvaluateFOnly: this proposal has no squeeze");
  }
  virtual void EvaluateFOnly(size_t, const double*, const double*, const double*, double*) const {
    throw Error(ErrorCode::kInternal, "EvaluateFOnly: this proposal has no squeeze");
  }
  // A lower bound of Z+ that the proposal knows from its setup (0: none).
  virtual double PositiveLowerBound() const { return 0; }
  // f and g at n finite unit directions.
  virtual void EvaluateFG(size_t n, const float* x, const float* y, const float* z, float* f,
                          float* g, const ProposalScratch& scratch) const = 0;
  virtual void EvaluateFG(size_t n, const double* x, const double* y, const double* z, double* f,
                          double* g, const ProposalScratch& scratch) const = 0;
  // One direction: the batch's values up to rounding, at a few lanes' cost. F and G give one
  // of the pair for less than both (a pdf needs one).
  virtual void EvaluateFG(const Vector3d& w, double& f, double& g) const = 0;
  // f alone, of the density's own coefficients: the same for every proposal.
  double EvaluateF(const Vector3d& w) const { return f_coeffs_.F(w); }
  // g alone. The signed lobes' g is a function of f's own coefficients: it is evaluated here,
  // without a virtual call (a one-direction pdf costs a few nanoseconds); other proposals
  // override OwnG.
  double EvaluateG(const Vector3d& w) const {
    if (g_of_lobes_) [[likely]] {
      return f_coeffs_.LobesFG(w).g;
    }
    return OwnG(w);
  }

 protected:
  virtual double OwnG(const Vector3d& w) const {
    double f, g;
    EvaluateFG(w, f, g);
    return g;
  }
  bool g_of_lobes_ = false;  // the signed lobes' g, set by their proposal
  // f and g at float directions by the double overload, through the scratch.
  void EvaluateFGInDouble(size_t n, const float* x, const float* y, const float* z, float* f,
                          float* g, const ProposalScratch& s) const {
    for (size_t i = 0; i < n; ++i) s.x[i] = x[i], s.y[i] = y[i], s.z[i] = z[i];
    EvaluateFG(n, s.x, s.y, s.z, s.f, s.g, s);
    for (size_t i = 0; i < n; ++i) {
      f[i] = static_cast<float>(s.f[i]);
      g[i] = static_cast<float>(s.g[i]);
    }
  }

  // The alias table over the entries' weights, which sum to W, with the stored lobe of each.
  // W is final when the entries are set.
  template <class WeightOf, class StoredOf>
  void SetEntries(size_t n, WeightOf&& weight, StoredOf&& stored) {
    alias_ = AliasTable(n, weight, stored);
    inverse_mass_ = 1 / mass_;
  }
  template <class WeightOf, class StoredOf>
  void SetEntries(size_t n, WeightOf&& weight, StoredOf&& stored, double total) {
    alias_ = AliasTable(n, weight, stored, total);
    inverse_mass_ = 1 / mass_;
  }
  template <class StoredOf>
  void SetEntries(std::span<const double> weights, StoredOf&& stored, double total) {
    alias_ = AliasTable(weights, stored, total);
    inverse_mass_ = 1 / mass_;
  }

  // The domain and the density's coefficients, padded with zeros to `size`.
  void SetCoefficients(Domain domain, int degree, std::span<const double> coeffs, size_t size) {
    hemisphere_ = domain == Domain::kHemisphere;
    f_coeffs_.Assign(coeffs, size, hemisphere_, degree);
  }

  bool hemisphere_ = false;
  PaddedCoefficients f_coeffs_;
  AliasTable alias_;
  double mass_ = 0, inverse_mass_ = 0;
  mutable std::atomic<double> inverse_positive_mass_{-1};
};

// Signed lobes: entry j is lobe Y_i^{sign c_i} with weight |c_i| M_i.
std::shared_ptr<const ProposalDensity> MakeLobeProposal(Domain domain, int degree,
                                                        std::span<const double> coeffs,
                                                        std::vector<Density::Lobe> lobes);

// The tent mixture of mixture mode: entry i P + j is grid node (i, j) of `rings` + 1 rings and
// P = 2 `rings` azimuths, weighted by f+ there; g is the bilinear interpolant of f+ through the
// nodes (in z and phi), zero where f+ is positive only between nodes. Draws take the uniforms
// of stored lobe `stored` (Y_0^0+, whose candidates are all accepted).
std::shared_ptr<const ProposalDensity> MakeTentProposal(Domain domain, int degree,
                                                        std::span<const double> coeffs,
                                                        uint32_t stored, int rings);
// R = max(10, ceil(1.25 (L + 1))).
int DefaultTentRings(int degree);

// Exact mode's certified bound (bound_grid.h): entry i P + j is cell (i, j) of `rings` rings in
// the polar angle and P = 2 `rings` azimuths, weighted by its bound B >= f+ times its solid
// angle; draws are uniform in the cell, from the uniforms of stored lobe `stored` (Y_0^0+), and
// each knows its cell's B and squeeze. `margin_scale` as MakeBoundCells'.
std::shared_ptr<const ProposalDensity> MakeBoundProposal(Domain domain, int degree,
                                                         std::span<const double> coeffs,
                                                         uint32_t stored, int rings,
                                                         double margin_scale = 1);

// The kernel mixture: entry j is centre j with weight |a_j| int K, drawing the set's kernel
// lobe `stored` rotated into the centre's frame.
class KernelProposal : public ProposalDensity {
 public:
  KernelProposal(const KernelTable& table, std::span<const double> coeffs, uint32_t stored);

  Proposal kind() const override { return Proposal::kKernels; }
  bool places_in_lobe_frame() const override { return false; }
  const KernelTable& table() const { return *table_; }
  // The weights a_j of the coefficients, and g's coefficients A |a| (degree M).
  std::span<const double> weights() const { return weights_; }
  std::span<const double> coefficients() const { return g_coeffs_.span(); }
  int kernel_degree() const { return degree_; }
  // The largest g: W / int K times K's peak.
  double Peak() const;

  void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
             float* x, float* y, float* z, const ProposalScratch& scratch) const override;
  void Place(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
             double* x, double* y, double* z, const ProposalScratch& scratch) const override;
  void EvaluateFG(size_t n, const float* x, const float* y, const float* z, float* f, float* g,
                  const ProposalScratch& scratch) const override;
  void EvaluateFG(size_t n, const double* x, const double* y, const double* z, double* f, double* g,
                  const ProposalScratch& scratch) const override;

  void EvaluateFG(const Vector3d& w, double& f, double& g) const override;

 private:
  template <typename T>
  void PlaceIn(bool hashed, size_t n, const uint32_t* picked, const uint64_t* a, const uint64_t* b,
               T* x, T* y, T* z, const ProposalScratch& scratch) const;

  const KernelTable* table_;
  int degree_;
  std::vector<double> weights_;
  PaddedCoefficients g_coeffs_;  // f's (the base's) have zeros up to degree M
  std::vector<float> g_coeffs_float_, f_coeffs_float_;
};

}  // namespace shs::detail
