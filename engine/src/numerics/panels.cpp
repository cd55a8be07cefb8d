#include "numerics/panels.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shs::numerics {
namespace {

// The most graded cuts beside a kink (3^40 spans any gap from the 1e-9 twins merge).
constexpr int kGrading = 40;

// (2k + 1) P_k at the rule's nodes, k-major: against node values times weights these give
// the Legendre coefficients of the integrand over the piece.
std::vector<double> LegendreTable(const detail::GaussLegendreRule& rule) {
  const size_t n = rule.nodes.size();
  std::vector<double> out(n * n, 0.0);
  for (size_t q = 0; q < n; ++q) {
    double p0 = 0, p1 = 1;
    for (size_t k = 0; k < n; ++k) {
      out[n * k + q] = (2 * k + 1) * p1;
      const double p2 = ((2 * k + 1) * rule.nodes[q] * p1 - k * p0) / (k + 1);
      p0 = p1;
      p1 = p2;
    }
  }
  return out;
}

}  // namespace

Panels::Panels(int degree)
    : panels_(8 * (degree + 1)),
      rule_(detail::GaussLegendre(6)),
      kink_rule_(detail::GaussLegendre(12)),
      legendre_(LegendreTable(rule_)),
      kink_legendre_(LegendreTable(kink_rule_)) {}

bool Panels::Layout(const std::vector<double>& kinks, Circles& circles) {
  std::vector<Stretch> layout = Between(Merge(Grade(Cuts(kinks))));
  const std::vector<Node> fresh = Place(layout);
  if (circles.budget() > 0 && circles.work() + fresh.size() > 2 * circles.budget()) return false;
  std::vector<double> us(fresh.size());
  for (size_t k = 0; k < fresh.size(); ++k) us[k] = fresh[k].first;
  const size_t base = nodes_.size();
  circles.MeasureAll(us, nodes_);
  for (size_t k = 0; k < fresh.size(); ++k) {
    nodes_[base + k].weight = fresh[k].second * circles.Jacobian(us[k]);
  }
  stretches_ = std::move(layout);
  return true;
}

// The panel bounds (one giving way to a kink within a quarter panel), the kinks and the
// halvings, sorted.
std::vector<Panels::Cut> Panels::Cuts(const std::vector<double>& kinks) const {
  const double width = std::numbers::pi / panels_;
  std::vector<Cut> cuts;
  size_t next_kink = 0;
  for (int p = 0; p <= panels_; ++p) {
    const double bound = p == panels_ ? std::numbers::pi : width * p;
    while (next_kink < kinks.size() && kinks[next_kink] < bound) {
      cuts.push_back({kinks[next_kink++], true});
    }
    const bool near_before =
        !cuts.empty() && cuts.back().second && bound - cuts.back().first < 0.25 * width;
    const bool near_after = next_kink < kinks.size() && kinks[next_kink] - bound < 0.25 * width;
    if (p == 0 || p == panels_ || !(near_before || near_after)) cuts.push_back({bound, false});
  }
  for (double split : splits_) cuts.push_back({split, false});
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

// Next to a kink with another close by (delta away, as at a small island), cuts graded away
// from it (delta, 3 delta, 9 delta, ...), since the rule there also sees that one just beyond
// its end.
std::vector<Panels::Cut> Panels::Grade(const std::vector<Cut>& cuts) {
  std::vector<Cut> graded;
  for (size_t i = 0; i < cuts.size(); ++i) {
    const double here = cuts[i].first;
    const bool inner = cuts[i].second && i > 0 && i + 1 < cuts.size();
    if (inner && cuts[i + 1].second) {
      const double delta = cuts[i + 1].first - here, room = here - cuts[i - 1].first;
      for (int k = 0; k < kGrading && delta * std::pow(3.0, k) < room; ++k) {
        graded.push_back({here - delta * std::pow(3.0, k), false});
      }
    }
    graded.push_back(cuts[i]);
    if (inner && cuts[i - 1].second) {
      const double delta = here - cuts[i - 1].first, room = cuts[i + 1].first - here;
      for (int k = 0; k < kGrading && delta * std::pow(3.0, k) < room; ++k) {
        graded.push_back({here + delta * std::pow(3.0, k), false});
      }
    }
  }
  std::sort(graded.begin(), graded.end());
  return graded;
}

// A cut that is no kink gives way to any cut within 1e-9.
std::vector<Panels::Cut> Panels::Merge(const std::vector<Cut>& graded) {
  std::vector<Cut> cuts;
  for (size_t i = 0; i < graded.size(); ++i) {
    const bool close_before = !cuts.empty() && graded[i].first - cuts.back().first < 1e-9;
    const bool close_after = i + 1 < graded.size() && graded[i + 1].first - graded[i].first < 1e-9;
    if (!graded[i].second && (close_before || (close_after && graded[i + 1].second))) continue;
    if (graded[i].second && close_before && !cuts.back().second) cuts.pop_back();
    cuts.push_back(graded[i]);
  }
  return cuts;
}

std::vector<Stretch> Panels::Between(const std::vector<Cut>& cuts) {
  std::vector<Stretch> layout;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const Stretch s{cuts[i].first, cuts[i + 1].first, cuts[i].second, cuts[i + 1].second};
    if (s.hi > s.lo) layout.push_back(s);
  }
  return layout;
}

// The nodes of each stretch: those of an unchanged one kept, new ones (returned) to go to the
// end of nodes_, in layout order, each stretch's sorted by u.
std::vector<Panels::Node> Panels::Place(std::vector<Stretch>& layout) const {
  size_t old = 0;
  std::vector<Node> fresh;
  uint32_t next = static_cast<uint32_t>(nodes_.size());
  for (Stretch& s : layout) {
    while (old < stretches_.size() && stretches_[old].lo < s.lo) ++old;
    if (old < stretches_.size() && stretches_[old] == s) {
      s.first = stretches_[old].first;
      s.count = stretches_[old].count;
      continue;
    }
    const size_t before = fresh.size();
    Nodes(s, fresh);
    std::sort(fresh.begin() + static_cast<std::ptrdiff_t>(before), fresh.end());
    s.first = next;
    s.count = static_cast<uint32_t>(fresh.size() - before);
    next += s.count;
  }
  return fresh;
}

// Gauss nodes (u, weight) of a stretch, mapped towards its kinked ends.
void Panels::Nodes(const Stretch& s, std::vector<Node>& out) const {
  const auto piece = [&](double lo, double hi, int toward) {  // -1: lo, +1: hi, 0: neither
    const double width = hi - lo;
    const detail::GaussLegendreRule& rule = toward == 0 ? rule_ : kink_rule_;
    for (size_t q = 0; q < rule.nodes.size(); ++q) {
      const double t = 0.5 * (rule.nodes[q] + 1), w = 0.5 * rule.weights[q];
      if (toward == 0) out.push_back({lo + width * t, width * w});
      if (toward < 0) out.push_back({lo + width * t * t, 2 * width * t * w});
      if (toward > 0) out.push_back({hi - width * t * t, 2 * width * t * w});
    }
  };
  if (s.kink_lo && s.kink_hi) {
    const double mid = 0.5 * (s.lo + s.hi);
    piece(s.lo, mid, -1);
    piece(mid, s.hi, 1);
  } else {
    piece(s.lo, s.hi, s.kink_lo ? -1 : s.kink_hi ? 1 : 0);
  }
}

double Panels::Total() const {
  double total = 0;
  for (const Stretch& s : stretches_) {
    for (uint32_t k = s.first; k < s.first + s.count; ++k) {
      total += nodes_[k].weight * nodes_[k].positive;
    }
  }
  return total;
}

// F is analytic between kinks, but a root sweeping past a near-degenerate point of f (f and
// f_phi both small) puts a singularity of F close to the real line: the rule's error is
// estimated on each stretch, against 1e-12 of Z+ and above rounding.
bool Panels::Refine() {
  const double tolerance = 1e-12 * std::fabs(Total());
  bool split = false;
  for (size_t i = 0; i < stretches_.size(); ++i) {
    const Stretch& s = stretches_[i];
    if (!(s.hi - s.lo > 1e-9)) continue;
    double noise = 0;
    const double worst = Error(s, noise);
    if ((worst > tolerance && worst > 4 * noise) || Wide(i)) {
      splits_.push_back(0.5 * (s.lo + s.hi));
      split = true;
    }
  }
  std::sort(splits_.begin(), splits_.end());
  return split;
}

// The rule's error on a stretch, from the last four Legendre coefficients c of each piece: max
// |c_{n-2,n-1}| times the square of their decay (c_{n-1} / c_{n-3} or c_{n-2} / c_{n-4}); noise
// gains the rounding in it.
double Panels::Error(const Stretch& s, double& noise) const {
  const bool kinked = s.kink_lo || s.kink_hi;
  const uint32_t n = static_cast<uint32_t>((kinked ? kink_rule_ : rule_).nodes.size());
  const std::vector<double>& legendre = kinked ? kink_legendre_ : legendre_;
  double worst = 0;
  for (uint32_t piece = s.first; piece + n <= s.first + s.count; piece += n) {
    double c[4];
    for (uint32_t k = 0; k < 4; ++k) {
      c[k] = 0;
      for (uint32_t q = 0; q < n; ++q) {
        const Circle& node = nodes_[piece + q];
        c[k] += legendre[n * (n - 4 + k) + q] * node.weight * node.positive;
      }
    }
    for (uint32_t q = 0; q < n; ++q) {
      noise += 2 * n * std::fabs(nodes_[piece + q].weight) * nodes_[piece + q].noise;
    }
    const double high = std::max(std::fabs(c[2]), std::fabs(c[3]));
    const double decay = std::min(
        1.0, std::max(std::fabs(c[3]) / std::fabs(c[1]), std::fabs(c[2]) / std::fabs(c[0])));
    worst = std::max(worst, high * decay * decay);
  }
  return worst;
}

// A stretch more than 4 times as wide as a neighbour (across a cut that is no kink): it sees
// whatever made that one small, just beyond its end.
bool Panels::Wide(size_t i) const {
  const Stretch& s = stretches_[i];
  const double width = s.hi - s.lo;
  return (i > 0 && !s.kink_lo && width > 4 * (s.lo - stretches_[i - 1].lo)) ||
         (i + 1 < stretches_.size() && !s.kink_hi && width > 4 * (stretches_[i + 1].hi - s.hi));
}

}  // namespace shs::numerics
