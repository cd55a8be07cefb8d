// IntegratePositivePart: the circles, kinks and panels driven to a converged rule in theta.
#include "shs/positive_part.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "numerics/circles.h"
#include "numerics/kinks.h"
#include "numerics/panels.h"
#include "validate.h"

namespace shs {
namespace numerics {
namespace {

// The most circles measured, as a multiple of the first layout's nodes (see Integrate).
constexpr size_t kBudget = 16;

// Z+ as the integral over theta (the HSH argument's angle on the hemisphere) of F(theta).
// Circles start on the first layout's panels. Neighbouring circles whose positive sets differ,
// or whose near-zero extrema do not pair up, bracket a kink; stretches are then cut at kinks
// and halved where their rule looks unconverged, and the circles measured anew, until neither
// finds more.
class PositivePart {
 public:
  PositivePart(Domain domain, int degree, std::span<const double> coeffs)
      : circles_(domain, degree, coeffs), panels_(degree), kinks_(circles_) {}

  // Bounded work: at most 40 rounds, and circles measured (kinks located, nodes laid out) up
  // to kBudget times the first layout's nodes; with the budget spent, kinks not yet located
  // are cut at their brackets' midpoints and the last complete layout gives Z+, a Gauss rule
  // over panels no coarser than the first.
  double Integrate() {
    // The poles (or pole and rim) are circles too, so that caps there are seen.
    ends_[0] = circles_.MeasureAt(0);
    ends_[1] = circles_.MeasureAt(std::numbers::pi);
    panels_.Layout(kinks_.sorted(), circles_);
    const double coarse = panels_.Total();
    circles_.set_budget(kBudget * panels_.nodes().size());
    for (int round = 0; round < 40 && !circles_.Spent() && (FindKinks() || panels_.Refine());
         ++round) {
      if (!panels_.Layout(kinks_.sorted(), circles_)) break;
    }
    const double total = panels_.Total();
    return std::isfinite(total) ? total : coarse;
  }

 private:
  bool FindKinks() {
    const bool found = kinks_.Find(Walk());
    fresh_from_ = panels_.nodes().size();
    fresh_ends_ = false;
    return found;
  }

  // The circles ascending in theta, each marked fresh if no walk has seen it; those on which
  // f vanishes are skipped.
  std::vector<Visit> Walk() const {
    std::vector<Visit> walk;
    const auto visit = [&](const Circle& c, bool fresh) {
      if (c.count != 0 || c.sign != 0) walk.push_back({&c, fresh});
    };
    visit(ends_[0], fresh_ends_);
    const std::vector<Circle>& nodes = panels_.nodes();
    for (const Stretch& s : panels_.stretches()) {
      for (uint32_t k = s.first; k < s.first + s.count; ++k) visit(nodes[k], k >= fresh_from_);
    }
    visit(ends_[1], fresh_ends_);
    return walk;
  }

  Circles circles_;
  Panels panels_;
  Kinks kinks_;
  Circle ends_[2];
  size_t fresh_from_ = 0;  // nodes from here, and ends_ if fresh_ends_, are new to the walk
  bool fresh_ends_ = true;
};

}  // namespace
}  // namespace numerics

double IntegratePositivePart(Domain domain, int degree, std::span<const double> coeffs) {
  constexpr const char* kWhere = "IntegratePositivePart";
  detail::CheckDegree(kWhere, degree, kMaxDegree<double>, "double");
  detail::CheckCoefficients(kWhere, degree, coeffs);
  // Z+ scales with f: work at max |c| = 1, so that thresholds neither overflow nor underflow.
  double largest = 0;
  for (double c : coeffs) largest = std::max(largest, std::fabs(c));
  if (largest == 0) return 0;
  std::vector<double> scaled(coeffs.begin(), coeffs.end());
  for (double& c : scaled) c /= largest;
  return numerics::PositivePart(domain, degree, scaled).Integrate() * largest;
}

}  // namespace shs
