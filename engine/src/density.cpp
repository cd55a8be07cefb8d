#include "shs/density.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "quadrature.h"
#include "shs/error.h"
#include "shs/lobes.h"
#include "simd/basis.h"
#include "validate.h"

namespace shs {

const char* SampleModeName(SampleMode mode) {
  switch (mode) {
    case SampleMode::kMixture:
      return "mixture";
    case SampleMode::kExact:
      return "exact";
    case SampleMode::kPaper:
      return "paper";
  }
  return "unknown";
}

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// f at fixed cos(theta) as a trigonometric polynomial in phi:
// a[0] + sum_m a[m] cos(m phi) + b[m] sin(m phi).
struct Trig {
  std::vector<double> a, b;

  double operator()(double phi) const {
    double slope;
    return ValueAndSlope(phi, slope);
  }

  // T(phi) and T'(phi), one pass over the harmonics.
  double ValueAndSlope(double phi, double& slope) const {
    double value = a[0], c = 1, s = 0;
    slope = 0;
    const double c1 = std::cos(phi), s1 = std::sin(phi);
    for (size_t m = 1; m < a.size(); ++m) {
      const double next_c = c * c1 - s * s1;
      s = s * c1 + c * s1;
      c = next_c;
      value += a[m] * c + b[m] * s;
      slope += static_cast<double>(m) * (b[m] * c - a[m] * s);
    }
    return value;
  }

  // An antiderivative (sin and cos of m phi by the same rotation recurrence).
  double Integral(double phi) const {
    double value = a[0] * phi, c = 1, s = 0;
    const double c1 = std::cos(phi), s1 = std::sin(phi);
    for (size_t m = 1; m < a.size(); ++m) {
      const double next_c = c * c1 - s * s1;
      s = s * c1 + c * s1;
      c = next_c;
      value += (a[m] * s - b[m] * c) / static_cast<double>(m);
    }
    return value;
  }
};

// Integral over [0, 2 pi) of max(T, 0), from T's values on an even grid (to bracket its
// roots) and its antiderivative (exact between roots).
double PositivePartOverPhi(const Trig& t, std::span<const double> grid_values) {
  const size_t n = grid_values.size();
  std::vector<double> roots;
  for (size_t j = 0; j < n; ++j) {
    const double v0 = grid_values[j], v1 = grid_values[(j + 1) % n];
    if ((v0 > 0) == (v1 > 0)) continue;
    // Newton's method inside the bracket, bisecting whenever a step would leave it or
    // shrink it too little: quadratic near a simple root (5 or 6 steps to 1e-15 instead of
    // bisection's 50), never worse than bisection.
    double lo = kTwoPi * j / n, hi = kTwoPi * (j + 1) / n, x = 0.5 * (lo + hi);
    const bool rising = v0 <= 0;
    for (int i = 0; i < 100 && hi - lo > 1e-15; ++i) {
      double slope;
      const double f = t.ValueAndSlope(x, slope);
      if (f == 0) {
        lo = hi = x;
        break;
      }
      ((f > 0) == rising ? hi : lo) = x;
      const double newton = x - f / slope;
      const bool inside = slope != 0 && newton > lo && newton < hi;
      const double step = std::fabs(newton - x);
      x = inside && step < 0.25 * (hi - lo) ? newton : 0.5 * (lo + hi);
      if (inside && step < 1e-16 * (1 + std::fabs(x))) break;
    }
    roots.push_back(lo == hi ? lo : x);
  }
  if (roots.empty()) return grid_values[0] > 0 ? kTwoPi * t.a[0] : 0.0;
  // Each interval's sign from its midpoint (robust to a root the grid did not bracket); the
  // antiderivative at each root once, gaining 2 pi a_0 per turn.
  double total = 0;
  std::vector<double> integral(roots.size());
  for (size_t i = 0; i < roots.size(); ++i) integral[i] = t.Integral(roots[i]);
  for (size_t i = 0; i < roots.size(); ++i) {
    const bool last = i + 1 == roots.size();
    const double end = last ? roots[0] + kTwoPi : roots[i + 1];
    if (t(0.5 * (roots[i] + end)) <= 0) continue;
    total += (last ? integral[0] + kTwoPi * t.a[0] : integral[i + 1]) - integral[i];
  }
  return total;
}

}  // namespace

double IntegratePositivePart(Domain domain, int degree, std::span<const double> coeffs) {
  constexpr const char* kWhere = "IntegratePositivePart";
  detail::CheckDegree(kWhere, degree, kMaxDegree<double>, "double");
  detail::CheckCoefficients(kWhere, degree, coeffs);
  const int panels = 8 * (degree + 1), per_panel = 6, grid = 8 * (degree + 1);
  const auto rule = detail::GaussLegendre(per_panel);
  const double z_lo = domain == Domain::kSphere ? -1.0 : 0.0, width = (1 - z_lo) / panels;
  // Radial parts at phi = 0: Y_{l,|m|}(z, 0) for every node.
  std::vector<double> z, weight, x, y;
  for (int p = 0; p < panels; ++p) {
    for (int q = 0; q < per_panel; ++q) {
      const double zz = z_lo + width * (p + 0.5 * (rule.nodes[q] + 1));
      z.push_back(zz);
      weight.push_back(0.5 * width * rule.weights[q]);
      x.push_back(std::sqrt(std::max(0.0, 1 - zz * zz)));
      y.push_back(0);
    }
  }
  const size_t n = z.size(), count = static_cast<size_t>(BasisCount(degree));
  std::vector<double> radial(count * n);
  simd::EvalBasis<double>(domain == Domain::kHemisphere, degree, n, x.data(), y.data(), z.data(),
                          radial.data(), n);
  // cos(m phi_j) and sin(m phi_j), m-major so that the grid's values accumulate a harmonic
  // at a time over contiguous j (a loop the compiler vectorizes).
  std::vector<double> cos_table(static_cast<size_t>(grid) * (degree + 1));
  std::vector<double> sin_table(cos_table.size());
  for (int m = 0; m <= degree; ++m) {
    for (int j = 0; j < grid; ++j) {
      cos_table[static_cast<size_t>(m) * grid + j] = std::cos(kTwoPi * j * m / grid);
      sin_table[static_cast<size_t>(m) * grid + j] = std::sin(kTwoPi * j * m / grid);
    }
  }
  Trig t{std::vector<double>(degree + 1), std::vector<double>(degree + 1)};
  std::vector<double> values(static_cast<size_t>(grid));
  double total = 0;
  for (size_t k = 0; k < n; ++k) {
    std::fill(t.a.begin(), t.a.end(), 0.0);
    std::fill(t.b.begin(), t.b.end(), 0.0);
    for (int l = 0; l <= degree; ++l) {
      for (int m = 0; m <= l; ++m) {
        const double r = radial[static_cast<size_t>(BasisIndex(l, m)) * n + k];
        t.a[m] += coeffs[BasisIndex(l, m)] * r;
        if (m > 0) t.b[m] += coeffs[BasisIndex(l, -m)] * r;
      }
    }
    std::fill(values.begin(), values.end(), t.a[0]);
    for (int m = 1; m <= degree; ++m) {
      const double* c = &cos_table[static_cast<size_t>(m) * grid];
      const double* s = &sin_table[static_cast<size_t>(m) * grid];
      const double am = t.a[m], bm = t.b[m];
      for (int j = 0; j < grid; ++j) values[j] += am * c[j] + bm * s[j];
    }
    total += weight[k] * PositivePartOverPhi(t, values);
  }
  return total;
}

Density::Density(std::shared_ptr<const SequenceSet> set, std::span<const double> coeffs,
                 SampleMode mode, double prune)
    : set_(std::move(set)), mode_(mode) {
  constexpr const char* kWhere = "Density";
  if (!set_) detail::Fail(ErrorCode::kInvalidArgument, kWhere, "no sequence set");
  if (mode != SampleMode::kMixture && mode != SampleMode::kExact && mode != SampleMode::kPaper) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown sample mode");
  }
  const int degree = set_->degree();
  if (coeffs.size() != static_cast<size_t>(BasisCount(degree))) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 std::to_string(coeffs.size()) + " coefficients given, the set's degree " +
                     std::to_string(degree) + " needs " + std::to_string(BasisCount(degree)));
  }
  detail::CheckCoefficients(kWhere, degree, coeffs);
  // Sampling is invariant to the scale of f, so the coefficients are kept scaled to
  // max |c| = 1: float paths neither overflow for 1e300 nor underflow for 1e-300.
  double largest = 0;
  for (double c : coeffs) largest = std::max(largest, std::fabs(c));
  if (largest == 0) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "all coefficients are zero: the density is nowhere positive");
  }
  coeffs_.resize(coeffs.size());
  coeffs_float_.resize(coeffs.size());
  for (size_t i = 0; i < coeffs.size(); ++i) {
    coeffs_[i] = coeffs[i] / largest;
    coeffs_float_[i] = static_cast<float>(coeffs_[i]);
  }
  scale_ = largest;
  if (!(prune >= 0 && prune < 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "prune threshold " + detail::Format(prune) + " is outside [0, 1)");
  }
  // A coefficient's lobe Y_i^{sign c_i}, if it has one (not for 0, nor for a negative c_0:
  // Y_0 is never negative), as a slot 2 i + sign.
  const auto lobe_slot = [&](size_t i) -> int {
    const double c = coeffs_[i];
    if (c == 0 || (i == 0 && c < 0)) return -1;
    return static_cast<int>(2 * i + (c > 0 ? 0 : 1));
  };
  if (prune > 0) {
    // Weights of every lobe, from the set or (for lobes it lacks) the moments, then the
    // coefficients of those below prune W set to zero: from here on f is the pruned density.
    std::vector<double> weight(coeffs.size(), 0.0);
    double total = 0;
    for (size_t i = 0; i < coeffs.size(); ++i) {
      const int slot = lobe_slot(i);
      if (slot < 0) continue;
      const int stored = set_->FindSlot(static_cast<size_t>(slot));
      const int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
      const Sign sign = slot % 2 == 0 ? Sign::kPositive : Sign::kNegative;
      const double mass =
          stored >= 0
              ? set_->StoredMass(static_cast<size_t>(stored))
              : GetLobeMoments(set_->domain(), l, static_cast<int>(i) - l * (l + 1)).Mass(sign);
      total += weight[i] = std::fabs(coeffs_[i]) * mass;
    }
    double dropped = 0;
    for (size_t i = 0; i < coeffs.size(); ++i) {
      if (weight[i] > 0 && weight[i] < prune * total) {
        dropped += weight[i];
        ++pruned_lobes_;
        coeffs_[i] = 0;
        coeffs_float_[i] = 0;
      }
    }
    pruned_fraction_ = total > 0 ? dropped / total : 0;
  }
  lobes_.reserve(coeffs.size());
  stored_.reserve(coeffs.size());
  for (int l = 0, i = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m, ++i) {
      const int slot = lobe_slot(static_cast<size_t>(i));
      if (slot < 0) continue;
      const double c = coeffs_[i];
      const int stored = set_->FindSlot(static_cast<size_t>(slot));
      if (stored < 0) {
        const LobeId id{i, c > 0 ? Sign::kPositive : Sign::kNegative};
        detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                     "coefficient " + std::to_string(i) + " (" + detail::Format(coeffs[i]) +
                         ") needs lobe " + LobeName(id) + ", which the set did not bake");
      }
      const auto k = static_cast<size_t>(stored);
      lobes_.push_back({static_cast<uint32_t>(stored), std::fabs(c) * set_->StoredMass(k),
                        c > 0 ? 1.0 : -1.0, l, m, set_->StoredBound(k)});
      stored_.push_back(static_cast<uint32_t>(stored));
      proposal_mass_ += lobes_.back().weight;
    }
  }
  if (lobes_.empty()) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "the density is nowhere positive: no coefficient has a positive lobe");
  }
  // W and the largest g, in the caller's scale, must be finite for ProposalMass, Evaluate and
  // EvaluateProposal to be (the samples and pdfs are scale-free and would be anyway).
  double peak = 0;
  for (const Lobe& lobe : lobes_)
    peak += std::fabs(coeffs_[BasisIndex(lobe.l, lobe.m)]) * lobe.bound;
  if (!std::isfinite(proposal_mass_ * scale_) || !std::isfinite(peak * scale_)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "coefficients up to " + detail::Format(scale_) +
                     " in magnitude make f overflow double (its bound is " + detail::Format(peak) +
                     " times that)");
  }
  // Vose's alias method, with one scratch allocation.
  const size_t n = lobes_.size();
  std::vector<double> scaled(n);
  std::vector<uint32_t> worklist(n);  // small ones from the front, large ones from the back
  size_t small = 0, large = n;
  for (size_t j = 0; j < n; ++j) {
    scaled[j] = lobes_[j].weight * static_cast<double>(n) / proposal_mass_;
    worklist[scaled[j] < 1 ? small++ : --large] = static_cast<uint32_t>(j);
  }
  alias_.resize(n);
  alias_threshold_.resize(n);
  for (size_t j = 0; j < n; ++j) {
    alias_[j] = static_cast<uint32_t>(j);
    alias_threshold_[j] = uint64_t{1} << 32;
  }
  // Pair each small slot with a large one, which gives it the rest of its share.
  size_t next_small = 0;
  while (next_small < small && large < n) {
    const uint32_t s = worklist[next_small++], g = worklist[large];
    alias_threshold_[s] = static_cast<uint64_t>(std::ldexp(scaled[s], 32));
    alias_[s] = g;
    scaled[g] -= 1 - scaled[s];
    if (scaled[g] < 1) {  // g turns small: it takes the next small position in line
      ++large;
      worklist[--next_small] = g;
    }
  }
  // Whatever remains keeps its slot: rounding left it at (almost exactly) 1.
  // With c_0 >= 0, f integrates to c_0 sqrt(area) >= 0 and is not identically 0, so it is
  // positive somewhere; only c_0 < 0 needs the integral to tell.
  if (mode_ == SampleMode::kExact || coeffs_[0] < 0) {
    positive_mass_ = IntegratePositivePart(set_->domain(), degree, coeffs_);
    if (!(positive_mass_ > 0)) {
      detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                   "the density is nowhere positive (the integral of max(f, 0) is 0)");
    }
  }
}

double Density::NormalizedPositiveMass() const {
  std::call_once(*positive_once_, [this] {
    if (positive_mass_ < 0)
      positive_mass_ = IntegratePositivePart(set_->domain(), degree(), coeffs_);
  });
  return positive_mass_;
}

namespace {

void EvaluateBoth(const Density& density, std::span<const double> coeffs, const Vector3d& w,
                  double& f, double& g) {
  const DirectionBatch<double> batch{{&w.x, 1}, {&w.y, 1}, {&w.z, 1}};
  EvalDensityProposal<double>(density.domain(), density.degree(), coeffs, batch, {&f, 1}, {&g, 1});
}

}  // namespace

double Density::Evaluate(const Vector3d& w) const {
  double f, g;
  EvaluateBoth(*this, coeffs_, w, f, g);
  return f * scale_;
}

double Density::EvaluateProposal(const Vector3d& w) const {
  double f, g;
  EvaluateBoth(*this, coeffs_, w, f, g);
  return g * scale_;
}

double Density::PDF(const Vector3d& w) const {
  if (domain() == Domain::kHemisphere && w.z < 0) return 0;
  double f, g;
  EvaluateBoth(*this, coeffs_, w, f, g);
  switch (mode_) {
    case SampleMode::kMixture:
      return g / proposal_mass_;
    case SampleMode::kExact:
      return std::max(f, 0.0) / positive_mass_;
    case SampleMode::kPaper:
      break;
  }
  throw Error(ErrorCode::kUnsupported,
              "Density::PDF: the paper's pdf depends on the basis function a sample came "
              "from, not on its direction alone");
}

void Density::TargetPDF(std::span<const double> x, std::span<const double> y,
                        std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvalDensityProposal<double>(domain(), degree(), coeffs_, {x, y, z}, f, g);
  detail::CheckSize("Density::TargetPDF", "out", out.size(), x.size());
  const double mass = NormalizedPositiveMass();
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    out[k] = hemisphere && z[k] < 0 ? 0.0 : std::max(f[k], 0.0) / mass;
  }
}

void Density::ProposalPDF(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<double> out) const {
  std::vector<double> f(x.size()), g(x.size());
  EvalDensityProposal<double>(domain(), degree(), coeffs_, {x, y, z}, f, g);
  detail::CheckSize("Density::ProposalPDF", "out", out.size(), x.size());
  const bool hemisphere = domain() == Domain::kHemisphere;
  for (size_t k = 0; k < x.size(); ++k) {
    out[k] = hemisphere && z[k] < 0 ? 0.0 : g[k] / proposal_mass_;
  }
}

}  // namespace shs
