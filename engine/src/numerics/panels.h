// The rule in theta: Gauss panels cut at F's kinks and graded towards them, halved where their
// Legendre coefficients decay too slowly (engine/DESIGN.md section 10).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "numerics/circles.h"
#include "numerics/quadrature.h"

namespace shs::numerics {

// A stretch of theta between cuts, some of them kinks of F. With no kink it takes a 6-point
// Gauss rule; towards a kink at an end the 12-point rule mapped u = u* + (width) t^2, which
// makes F - smooth ~ |u - u*|^(3/2) (a root pair born) or ~ |u - u*| (the whole circle changing
// sign) analytic in t; kinked at both ends, it is halved first.
struct Stretch {
  double lo, hi;
  bool kink_lo, kink_hi;
  uint32_t first = 0, count = 0;  // its nodes, in Panels::nodes()
  bool operator==(const Stretch& o) const {
    return lo == o.lo && hi == o.hi && kink_lo == o.kink_lo && kink_hi == o.kink_hi;
  }
};

// Z+ as the integral over theta in [0, pi] of F, by Gauss rules on stretches that start as
// 8 (L + 1) even panels.
class Panels {
 public:
  explicit Panels(int degree);

  // Stretches from the panel bounds, the kinks (sorted) and the halvings, their new nodes
  // measured; the nodes of unchanged stretches are kept. Returns false, changing nothing,
  // where the new nodes would overrun circles' budget twice over (the first layout always
  // goes).
  bool Layout(const std::vector<double>& kinks, Circles& circles);
  // Marks stretches whose rule looks unconverged for halving; returns whether it marked any.
  bool Refine();
  // Z+ by the rule of the last layout.
  double Total() const;

  const std::vector<Stretch>& stretches() const { return stretches_; }
  // Every node measured, each stretch's sorted by u.
  const std::vector<Circle>& nodes() const { return nodes_; }

 private:
  using Cut = std::pair<double, bool>;     // (u, is a kink)
  using Node = std::pair<double, double>;  // (u, weight)

  std::vector<Cut> Cuts(const std::vector<double>& kinks) const;
  static std::vector<Cut> Grade(const std::vector<Cut>& cuts);
  static std::vector<Cut> Merge(const std::vector<Cut>& graded);
  static std::vector<Stretch> Between(const std::vector<Cut>& cuts);
  std::vector<Node> Place(std::vector<Stretch>& layout) const;
  void Nodes(const Stretch& s, std::vector<Node>& out) const;
  double Error(const Stretch& s, double& noise) const;
  bool Wide(size_t i) const;

  int panels_;
  detail::GaussLegendreRule rule_, kink_rule_;
  std::vector<double> legendre_, kink_legendre_;
  std::vector<Circle> nodes_;
  std::vector<Stretch> stretches_;
  std::vector<double> splits_;
};

}  // namespace shs::numerics
