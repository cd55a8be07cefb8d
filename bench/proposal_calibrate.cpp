#include "proposal_calibrate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "peers/densities.h"
#include "proposal/bound_grid.h"
#include "proposal/choice.h"
#include "proposal/kernel_grid.h"
#include "proposal/proposal.h"
#include "shs/basis.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/sampler.h"

namespace shs {
namespace {

constexpr int kDegrees[] = {4, 8, 12, 16, 20, 24};
constexpr int kRepeats = 7;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <typename F>
double MedianSeconds(F&& f, int inner) {
  std::vector<double> t;
  for (int r = 0; r < kRepeats; ++r) {
    const double start = Now();
    for (int i = 0; i < inner; ++i) f();
    t.push_back((Now() - start) / inner);
  }
  std::ranges::sort(t);
  return t[kRepeats / 2];
}

// Nanoseconds per mixture-mode float sample (one draw each, f and g evaluated for the pdf).
double DrawNs(const std::shared_ptr<const SequenceSet>& set, const std::vector<double>& c,
              Proposal proposal) {
  const Density density(set, c, SampleMode::kMixture, 0, proposal);
  Sampler sampler(set, 1);
  std::vector<DirectionSample<float>> out(4096);
  return 1e9 / 4096 * MedianSeconds([&] { sampler.Sample<float>(density, out); }, 64);
}

// Nanoseconds per exact-mode draw of float samples with pdfs, many samples a call (so that the
// first round's margin, which the model adds apart, is a small share).
double ExactDrawNs(const std::shared_ptr<const SequenceSet>& set, const std::vector<double>& c,
                   Proposal proposal = Proposal::kLobes) {
  const Density density(set, c, SampleMode::kExact, 0, proposal);
  Sampler sampler(set, 1);
  std::vector<DirectionSample<float>> out(4096);
  sampler.Sample<float>(density, out);  // Z+, for the pdfs, outside the timing
  const uint64_t before = sampler.counters().draws;
  const double seconds = MedianSeconds([&] { sampler.Sample<float>(density, out); }, 8);
  const double calls = 1 + kRepeats * 8;  // the warm-up's draws are in `before`
  const double per_call = static_cast<double>(sampler.counters().draws - before) / (calls - 1);
  return 1e9 * seconds / per_call;
}

// Nanoseconds of a Density's construction (no Z+).
double SetupNs(const std::shared_ptr<const SequenceSet>& set, const std::vector<double>& c,
               Proposal proposal, SampleMode mode = SampleMode::kMixture) {
  return 1e9 * MedianSeconds([&] { const Density d(set, c, mode, 0, proposal); }, 8);
}

// Least squares y = a + b x.
void Fit(const std::vector<double>& x, const std::vector<double>& y, double& a, double& b) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  }
  b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  a = (sy - b * sx) / n;
}

void Write(const std::string& path, const ProposalCosts& c) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "{\n  \"description\": \"proposal_bench --calibrate, SIMD target " << SimdTargetName()
        << "\",\n";
    out.precision(6);
    out << "  \"draw_ns\": " << c.draw_ns << ",\n  \"basis_ns\": " << c.basis_ns
        << ",\n  \"kernel_draw_ns\": " << c.kernel_draw_ns << ",\n  \"setup_ns\": " << c.setup_ns
        << ",\n  \"setup_unit_ns\": " << c.setup_unit_ns
        << ",\n  \"tent_draw_ns\": " << c.tent_draw_ns
        << ",\n  \"tent_setup_ns\": " << c.tent_setup_ns
        << ",\n  \"tent_setup_unit_ns\": " << c.tent_setup_unit_ns
        << ",\n  \"exact_draw_ns\": " << c.exact_draw_ns
        << ",\n  \"bound_draw_ns\": " << c.bound_draw_ns
        << ",\n  \"bound_setup_ns\": " << c.bound_setup_ns
        << ",\n  \"bound_setup_unit_ns\": " << c.bound_setup_unit_ns << "\n}\n";
    if (!out) throw Error(ErrorCode::kIo, "calibrate: cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

int Calibrate(const std::string& path,
              std::shared_ptr<const SequenceSet> (*kernel_set)(int degree)) {
  std::vector<double> basis, lobe_ns, kernel_basis, kernel_ns, units, setup_ns;
  std::vector<double> tent_ns, tent_units, tent_setup_ns, exact_extra;
  std::vector<double> bound_ns, bound_units, bound_setup_ns;
  for (int degree : kDegrees) {
    const auto set = kernel_set(degree);
    const std::vector<double> c = peers::RandomCoefficients(degree, 100, 0.6);
    const detail::KernelGrid& grid = detail::GetKernelTable(degree).grid;
    basis.push_back(BasisCount(degree));
    lobe_ns.push_back(DrawNs(set, c, Proposal::kLobes));
    kernel_basis.push_back(BasisCount(grid.kernel().degree()));
    kernel_ns.push_back(DrawNs(set, c, Proposal::kKernels));
    units.push_back(detail::KernelSetupUnits(grid));
    setup_ns.push_back(SetupNs(set, c, Proposal::kKernels) - SetupNs(set, c, Proposal::kLobes));
    tent_ns.push_back(DrawNs(set, c, Proposal::kTent));
    tent_units.push_back(detail::TentSetupUnits(degree, detail::DefaultTentRings(degree)));
    tent_setup_ns.push_back(SetupNs(set, c, Proposal::kTent) - SetupNs(set, c, Proposal::kLobes));
    const double exact_ns = ExactDrawNs(set, c);
    exact_extra.push_back(exact_ns - lobe_ns.back());
    bound_ns.push_back(ExactDrawNs(set, c, Proposal::kBound));
    bound_units.push_back(detail::BoundSetupUnits(degree, detail::DefaultBoundRings(degree)));
    bound_setup_ns.push_back(SetupNs(set, c, Proposal::kBound, SampleMode::kExact) -
                             SetupNs(set, c, Proposal::kLobes, SampleMode::kExact));
    std::printf(
        "L = %2d: lobe draw %.1f ns (exact mode %.1f), kernel draw %.1f ns, kernel setup %.1f us, "
        "tent draw %.1f ns, tent setup %.1f us, bound draw %.1f ns, bound setup %.1f us\n",
        degree, lobe_ns.back(), exact_ns, kernel_ns.back(), 1e-3 * setup_ns.back(), tent_ns.back(),
        1e-3 * tent_setup_ns.back(), bound_ns.back(), 1e-3 * bound_setup_ns.back());
  }
  ProposalCosts c;
  Fit(basis, lobe_ns, c.draw_ns, c.basis_ns);
  // A kernel draw's extra over a lobe draw of the kernel's degree: the median residual.
  std::vector<double> extra;
  for (size_t i = 0; i < kernel_ns.size(); ++i) {
    extra.push_back(kernel_ns[i] - (c.draw_ns + c.basis_ns * kernel_basis[i]));
  }
  std::ranges::sort(extra);
  c.kernel_draw_ns = std::max(0.0, extra[extra.size() / 2]);
  Fit(units, setup_ns, c.setup_ns, c.setup_unit_ns);
  // The tent's draw costs the same at every degree (its pdf is four node values): the median.
  std::ranges::sort(tent_ns);
  c.tent_draw_ns = std::max(1.0, tent_ns[tent_ns.size() / 2]);
  Fit(tent_units, tent_setup_ns, c.tent_setup_ns, c.tent_setup_unit_ns);
  c.tent_setup_ns = std::max(c.tent_setup_ns, 0.0);
  c.tent_setup_unit_ns = std::max(c.tent_setup_unit_ns, 0.0);
  // Exact mode's draw beyond mixture mode's at the same degree (about the same at every
  // degree): the median difference.
  std::ranges::sort(exact_extra);
  c.exact_draw_ns = std::max(0.0, exact_extra[exact_extra.size() / 2]);
  // The bound's draw beyond its f (the same at every degree): the median residual.
  std::vector<double> bound_extra;
  for (size_t i = 0; i < bound_ns.size(); ++i) {
    bound_extra.push_back(bound_ns[i] - detail::BoundFNs(c, kDegrees[i]));
  }
  std::ranges::sort(bound_extra);
  c.bound_draw_ns = std::max(1.0, bound_extra[bound_extra.size() / 2]);
  // Its setup in proportion to the units: the median ratio. Fresh allocations' page faults
  // scatter these setups by up to 3x between neighbouring degrees, and a line's intercept
  // fitted that scatter, not the fixed cost.
  std::vector<double> per_unit;
  for (size_t i = 0; i < bound_units.size(); ++i) {
    per_unit.push_back(bound_setup_ns[i] / bound_units[i]);
  }
  std::ranges::sort(per_unit);
  c.bound_setup_ns = 0;
  c.bound_setup_unit_ns = std::max(0.0, per_unit[per_unit.size() / 2]);
  c.draw_ns = std::max(c.draw_ns, 1.0);
  c.basis_ns = std::max(c.basis_ns, 0.0);
  c.setup_ns = std::max(c.setup_ns, 0.0);
  c.setup_unit_ns = std::max(c.setup_unit_ns, 0.0);
  SetProposalCosts(c);  // validates
  Write(path, c);
  std::printf(
      "wrote %s: draw %.3g + %.3g (M+1)^2 ns, kernel draw +%.3g ns, setup %.3g + %.3g "
      "per unit ns; tent draw %.3g ns, setup %.3g + %.3g per unit ns; exact-mode draw +%.3g ns; "
      "bound draw %.3g ns, setup %.3g + %.3g per unit ns\n",
      path.c_str(), c.draw_ns, c.basis_ns, c.kernel_draw_ns, c.setup_ns, c.setup_unit_ns,
      c.tent_draw_ns, c.tent_setup_ns, c.tent_setup_unit_ns, c.exact_draw_ns, c.bound_draw_ns,
      c.bound_setup_ns, c.bound_setup_unit_ns);
  return 0;
}

}  // namespace shs
