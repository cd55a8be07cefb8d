#include "peers/method.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "peers/grid.h"
#include "peers/naive.h"
#include "proposal/proposal.h"
#include "shs/density.h"
#include "shs/error.h"

namespace shs::peers {

namespace {

constexpr std::array<const char*, 11> kNames = {
    "naive",     "engine_mixture", "engine_exact", "engine_kernels", "engine_tent", "engine_bound",
    "tabulated", "alias",          "bilinear",     "hierarchical",   "rejection"};

// shs::Sampler over one Density per vector; the sampler (its cursors) outlives the vectors.
class EngineMethod final : public Method {
 public:
  EngineMethod(const MethodOptions& options, bool exact, Proposal proposal)
      : set_(options.set),
        sampler_(options.set, options.stream),
        mode_(exact ? SampleMode::kExact : SampleMode::kMixture),
        proposal_(proposal),
        double_(options.double_precision),
        prune_(options.prune),
        tent_rings_(options.tent_rings) {}

  void SetCoefficients(std::span<const double> coeffs) override {
    density_.reset();
    density_.emplace(set_, coeffs, DensityOptions{mode_, prune_, proposal_, 256, tent_rings_});
    // Every Sample returns pdfs, which in exact mode need Z+ (computed on first use): count it
    // in the setup, where the trade's fresh-vector budgets look for it.
    if (mode_ == SampleMode::kExact) positive_mass_ = density_->PositiveMass();
  }
  void Sample(std::span<DirectionSample<float>> out) override {
    if (!double_) {
      sampler_.Sample<float>(*density_, out);
      return;
    }
    scratch_.resize(out.size());
    sampler_.Sample<double>(*density_, scratch_);
    for (size_t k = 0; k < out.size(); ++k) out[k] = ToFloat(scratch_[k]);
  }
  void SampleDirections(std::span<Vector3f> out) override {
    sampler_.SampleDirections<float>(*density_, out);
  }
  double PDF(const Vector3d& w) const override { return density_->PDF(w); }
  uint64_t reuses() const override { return sampler_.counters().wraps; }
  size_t memory_bytes() const override {
    const size_t lobes = density_ ? density_->lobes().size() : 0;
    const size_t coeffs = density_ ? density_->normalized_coefficients().size() : 0;
    // The kernel mixture's per-vector weights, alias table and proposal coefficients (its
    // per-degree grid tables are shared and not counted).
    const auto* kernels =
        density_ ? dynamic_cast<const detail::KernelProposal*>(&density_->proposal_density())
                 : nullptr;
    const size_t centres = kernels ? kernels->weights().size() : 0;
    const size_t proposal = kernels ? 2 * kernels->coefficients().size() : 0;
    // The bound's cells: B and S in double, and the alias table's three words per cell.
    const size_t cells = density_ && density_->proposal() == Proposal::kBound
                             ? density_->proposal_density().alias().size()
                             : 0;
    return set_->memory_bytes() + cells * (2 * sizeof(double) + 3 * sizeof(uint32_t)) +
           lobes * (sizeof(Density::Lobe) + sizeof(uint32_t) * 2 + sizeof(uint64_t)) +
           centres * (sizeof(double) + sizeof(uint32_t) * 2 + sizeof(uint64_t)) +
           (coeffs + proposal) * (sizeof(double) + sizeof(float));
  }

 private:
  std::shared_ptr<const SequenceSet> set_;
  Sampler sampler_;
  SampleMode mode_;
  Proposal proposal_;
  double positive_mass_ = 0;
  bool double_;
  double prune_;
  int tent_rings_;
  std::vector<DirectionSample<double>> scratch_;
  std::optional<Density> density_;
};

// The paper's Algorithm 2 (NaiveSampler) over a paper-mode Density.
class NaiveMethod final : public Method {
 public:
  explicit NaiveMethod(const MethodOptions& options) : set_(options.set) {}

  void SetCoefficients(std::span<const double> coeffs) override {
    sampler_.reset();
    density_.reset();
    density_.emplace(set_, coeffs, SampleMode::kPaper);
    sampler_.emplace(*density_);
  }
  void Sample(std::span<DirectionSample<float>> out) override {
    FillSamples(out, [&] { return sampler_->Sample(); });
  }
  void SampleDirections(std::span<Vector3f> out) override {
    FillDirections(out, [&] { return sampler_->Sample(); });
  }
  bool HasPDF() const override { return false; }
  double PDF(const Vector3d& w) const override {
    double out = 0;
    density_->TargetPDF({&w.x, 1}, {&w.y, 1}, {&w.z, 1}, {&out, 1});
    return out;
  }
  size_t memory_bytes() const override {
    const size_t lobes = density_ ? density_->lobes().size() : 0;
    return set_->memory_bytes() + lobes * 96;  // NaiveSampler::Lobe and its CDF entry
  }

 private:
  std::shared_ptr<const SequenceSet> set_;
  std::optional<Density> density_;
  std::optional<NaiveSampler> sampler_;
};

}  // namespace

std::span<const char* const> MethodNames() { return kNames; }

std::unique_ptr<Method> MakeMethod(const std::string& name, const MethodOptions& options) {
  const bool needs_set = name == "naive" || name.starts_with("engine_");
  if (needs_set) {
    if (!options.set) throw Error(ErrorCode::kInvalidArgument, name + ": needs a baked set");
    if (options.set->domain() != options.domain || options.set->degree() != options.degree) {
      throw Error(ErrorCode::kInvalidArgument, name + ": the set's domain or degree differs");
    }
  }
  if (options.degree < 0 || options.degree > 64) {
    throw Error(ErrorCode::kInvalidArgument,
                name + ": degree " + std::to_string(options.degree) + " is outside [0, 64]");
  }
  if (name == "naive") return MakeNaive(options);
  if (name == "engine_mixture") return MakeEngine(options, false, Proposal::kLobes);
  if (name == "engine_exact") return MakeEngine(options, true, Proposal::kLobes);
  if (name == "engine_kernels") return MakeEngine(options, true, Proposal::kKernels);
  if (name == "engine_tent") return MakeEngine(options, false, Proposal::kTent);
  if (name == "engine_bound") return MakeEngine(options, true, Proposal::kBound);
  if (name == "tabulated") return MakeTabulated(options, false);
  if (name == "alias") return MakeTabulated(options, true);
  if (name == "bilinear") return MakeBilinear(options);
  if (name == "hierarchical") return MakeHierarchical(options);
  if (name == "rejection") return MakeRejection(options);
  throw Error(ErrorCode::kInvalidArgument, "unknown method '" + name + "'");
}

std::unique_ptr<Method> MakeEngine(const MethodOptions& options, bool exact, Proposal proposal) {
  return std::make_unique<EngineMethod>(options, exact, proposal);
}

std::unique_ptr<Method> MakeNaive(const MethodOptions& options) {
  return std::make_unique<NaiveMethod>(options);
}

std::vector<double> Method::Expected(const DirectionGrid& grid, double total) const {
  return ExpectedCounts(
      grid,
      [this](size_t n, const double* x, const double* y, const double* z, double* out) {
        for (size_t k = 0; k < n; ++k) out[k] = PDF({x[k], y[k], z[k]});
      },
      total);
}

namespace {

// overlap[i * m + j] = the fraction of interval i of n equal parts of [0, 1) that lies in
// interval j of m equal parts.
std::vector<double> Overlap(int n, int m) {
  std::vector<double> overlap(static_cast<size_t>(n) * m, 0.0);
  for (int i = 0; i < n; ++i) {
    const double a = static_cast<double>(i) / n, b = static_cast<double>(i + 1) / n;
    for (int j = static_cast<int>(a * m); j < m && static_cast<double>(j) / m < b; ++j) {
      const double lo = std::max(a, static_cast<double>(j) / m);
      const double hi = std::min(b, static_cast<double>(j + 1) / m);
      if (hi > lo) overlap[static_cast<size_t>(i) * m + j] = (hi - lo) * n;
    }
  }
  return overlap;
}

}  // namespace

std::vector<double> OverlapCounts(const DirectionGrid& source, std::span<const double> probability,
                                  const DirectionGrid& target, double total) {
  if (source.domain != target.domain || probability.size() != source.cells()) {
    throw Error(ErrorCode::kInvalidArgument, "OverlapCounts: grids differ");
  }
  const std::vector<double> rows = Overlap(source.rows, target.rows);
  const std::vector<double> columns = Overlap(source.columns, target.columns);
  // Columns first: per source row, the mass in every target column.
  std::vector<double> by_column(static_cast<size_t>(source.rows) * target.columns, 0.0);
  for (int r = 0; r < source.rows; ++r) {
    for (int c = 0; c < source.columns; ++c) {
      const double p = probability[static_cast<size_t>(r) * source.columns + c];
      if (p == 0) continue;
      for (int j = 0; j < target.columns; ++j) {
        by_column[static_cast<size_t>(r) * target.columns + j] +=
            p * columns[static_cast<size_t>(c) * target.columns + j];
      }
    }
  }
  std::vector<double> counts(target.cells(), 0.0);
  for (int r = 0; r < source.rows; ++r) {
    for (int i = 0; i < target.rows; ++i) {
      const double f = rows[static_cast<size_t>(r) * target.rows + i];
      if (f == 0) continue;
      for (int j = 0; j < target.columns; ++j) {
        counts[static_cast<size_t>(i) * target.columns + j] +=
            total * f * by_column[static_cast<size_t>(r) * target.columns + j];
      }
    }
  }
  return counts;
}

void CheckCoefficients(const char* where, int degree, std::span<const double> coeffs) {
  if (coeffs.size() != static_cast<size_t>(BasisCount(degree))) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string(where) + ": " + std::to_string(coeffs.size()) +
                    " coefficients for degree " + std::to_string(degree));
  }
  for (size_t i = 0; i < coeffs.size(); ++i) {
    if (!std::isfinite(coeffs[i])) {
      throw Error(ErrorCode::kInvalidArgument,
                  std::string(where) + ": coefficient " + std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace shs::peers
