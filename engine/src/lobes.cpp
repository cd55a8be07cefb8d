#include "shs/lobes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "lobes_detail.h"
#include "numerics/quadrature.h"
#include "parallel.h"
#include "shs/error.h"
#include "simd/recurrence.h"
#include "validate.h"

namespace shs {
namespace detail {
namespace {

// Pbar_l^m(cos theta) = Q_l^m(cos theta) sin^m(theta), with Q from the shared recurrence
// tables (which fold sqrt(2) into m > 0).
class LegendreFunction {
 public:
  LegendreFunction(int l, int m)
      : l_(l),
        m_(m),
        rec_(simd::RecurrenceFor<double>(l)),
        norm_(m > 0 ? 1 / std::numbers::sqrt2 : 1) {}

  double operator()(double theta) const {
    const double c = std::cos(theta), s = std::sin(theta);
    size_t tri = simd::TriangleIndex(m_, m_);
    double q1 = rec_.a[tri], q2 = 0;
    for (int k = m_ + 1; k <= l_; ++k) {
      tri += static_cast<size_t>(k);
      const double q = rec_.a[tri] * c * q1 - rec_.ab[tri] * q2;
      q2 = q1;
      q1 = q;
    }
    return norm_ * q1 * std::pow(s, m_);
  }

 private:
  int l_, m_;
  simd::Recurrence<double> rec_;
  double norm_;
};

// A root of f in [lo, hi] given a sign change, to the resolution of double.
double RefineRoot(const LegendreFunction& f, double lo, double hi, double f_lo) {
  for (int i = 0; i < 64 && hi - lo > 1e-16; ++i) {
    const double mid = 0.5 * (lo + hi), f_mid = f(mid);
    if (f_mid == 0) return mid;
    if ((f_mid > 0) == (f_lo > 0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Largest value of sign * f on [lo, hi], where it is unimodal (between two roots).
double MaximizeOn(const LegendreFunction& f, double sign, double lo, double hi) {
  constexpr double kInvPhi = 0.6180339887498949;
  double a = lo, b = hi;
  double x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
  double f1 = sign * f(x1), f2 = sign * f(x2);
  for (int i = 0; i < 200 && b - a > 1e-14; ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInvPhi * (b - a);
      f2 = sign * f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kInvPhi * (b - a);
      f1 = sign * f(x1);
    }
  }
  return std::max({f1, f2, sign * f(lo), sign * f(hi)});
}

// f on a grid of theta in [0, pi] eight times finer than the spacing of its l - m roots.
struct LegendreGrid {
  std::vector<double> theta, value;
};

LegendreGrid SampleOnGrid(const LegendreFunction& f, int l) {
  const double pi = std::numbers::pi;
  const int grid = 8 * (l + 1);
  LegendreGrid g{std::vector<double>(static_cast<size_t>(grid) + 1), {}};
  g.value.resize(g.theta.size());
  for (int j = 0; j <= grid; ++j) {
    g.theta[j] = pi * j / grid;
    g.value[j] = f(g.theta[j]);
  }
  return g;
}

// 0, the roots of f bracketed by the grid, refined, and pi: the bounds of the intervals on
// which f keeps one sign.
std::vector<double> IntervalBounds(const LegendreFunction& f, int m, const LegendreGrid& g) {
  const std::vector<double>& theta = g.theta;
  const std::vector<double>& value = g.value;
  const int grid = static_cast<int>(theta.size()) - 1;
  // For m > 0 the end points are zeros of sin^m, not roots to bracket.
  const int first = m > 0 ? 1 : 0, last = m > 0 ? grid - 1 : grid;
  std::vector<double> bounds = {0.0};
  for (int j = first; j <= last; ++j) {
    // An exact zero is a root only between values of opposite signs: near the poles sin^m
    // underflows to zero at high m.
    if (value[j] == 0 && j > 0 && j < grid && value[j - 1] * value[j + 1] < 0) {
      bounds.push_back(theta[j]);
    } else if (j < last && value[j] * value[j + 1] < 0) {
      bounds.push_back(RefineRoot(f, theta[j], theta[j + 1], value[j]));
    }
  }
  bounds.push_back(std::numbers::pi);
  return bounds;
}

// The integral of f(theta) sin(theta) dtheta over [lo, hi], by `rule` on pieces at most
// `max_piece` wide.
double IntegrateOn(const LegendreFunction& f, double lo, double hi, const GaussLegendreRule& rule,
                   double max_piece) {
  const double width = hi - lo;
  const int pieces = std::max(1, static_cast<int>(std::ceil(width / max_piece)));
  double integral = 0;
  for (int piece = 0; piece < pieces; ++piece) {
    const double half = 0.5 * width / pieces;
    const double mid = lo + (2 * piece + 1) * half;
    double sum = 0;
    for (size_t q = 0; q < rule.nodes.size(); ++q) {
      const double t = mid + half * rule.nodes[q];
      sum += rule.weights[q] * f(t) * std::sin(t);
    }
    integral += sum * half;
  }
  return integral;
}

// The maxima of each sign: refines the intervals whose grid values come within 25% of the
// best of their sign (a grid eight times finer than the roots is within 2% of every extremum).
void FindMaxima(const LegendreFunction& f, const LegendreGrid& g, const std::vector<double>& bounds,
                const std::vector<double>& interval_sign, LegendreMoments& moments) {
  const size_t intervals = bounds.size() - 1;
  std::vector<double> interval_grid_max(intervals, 0.0);
  double grid_best[2] = {0, 0};
  for (size_t j = 0, k = 0; j < g.theta.size(); ++j) {
    while (k + 1 < intervals && g.theta[j] > bounds[k + 1]) ++k;
    const double v = interval_sign[k] * g.value[j];
    interval_grid_max[k] = std::max(interval_grid_max[k], v);
    double& best = grid_best[interval_sign[k] > 0 ? 0 : 1];
    best = std::max(best, v);
  }
  for (size_t k = 0; k < intervals; ++k) {
    const int which = interval_sign[k] > 0 ? 0 : 1;
    if (interval_grid_max[k] <= 0 || interval_grid_max[k] < 0.75 * grid_best[which]) continue;
    double& best = which == 0 ? moments.positive_max : moments.negative_max;
    best = std::max(best, MaximizeOn(f, interval_sign[k], bounds[k], bounds[k + 1]));
  }
}

}  // namespace

LegendreMoments ComputeLegendreMoments(int l, int m, int quadrature_points) {
  const LegendreFunction f(l, m);
  const LegendreGrid g = SampleOnGrid(f, l);
  const std::vector<double> bounds = IntervalBounds(f, m, g);

  LegendreMoments moments;
  moments.roots = static_cast<int>(bounds.size()) - 2;

  // The integrand of dx = sin(theta) dtheta keeps one sign on each interval. Intervals wider
  // than the root spacing (towards the poles, and the whole of a sectoral m = l function,
  // whose sin^(l+1) peak is only 1/sqrt(l) wide) are split into pieces of that width.
  const GaussLegendreRule rule = GaussLegendre(quadrature_points);
  const double max_piece = std::numbers::pi / (l + 1);
  std::vector<double> interval_sign(bounds.size() - 1);
  for (size_t k = 0; k + 1 < bounds.size(); ++k) {
    const double integral = IntegrateOn(f, bounds[k], bounds[k + 1], rule, max_piece);
    interval_sign[k] = f(0.5 * (bounds[k] + bounds[k + 1])) >= 0 ? 1 : -1;
    (interval_sign[k] > 0 ? moments.positive_integral : moments.negative_integral) +=
        std::fabs(integral);
  }

  FindMaxima(f, g, bounds, interval_sign, moments);
  return moments;
}

namespace {

// The 1-D moments of every (l, m >= 0) up to the largest degree asked for so far, in
// triangular order; shared by both domains, which differ only by constant factors.
class MomentCache {
 public:
  static MomentCache& Instance() {
    static MomentCache cache;
    return cache;
  }

  std::vector<LegendreMoments> Get(int degree) {
    std::lock_guard<std::mutex> lock(mutex_);
    Extend(degree);
    return {moments_.begin(),
            moments_.begin() + static_cast<ptrdiff_t>(simd::TriangleIndex(degree, degree) + 1)};
  }

  // One (l, m): from the table if it reaches l, else computed alone and kept, so that a few
  // lobes of high degree cost a few moments rather than all O(l^2) of them.
  LegendreMoments Get(int l, int m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (l <= computed_) return moments_[simd::TriangleIndex(l, m)];
    auto [it, inserted] = single_.try_emplace({l, m});
    if (inserted) {
      it->second = ComputeLegendreMoments(l, m, kQuadraturePoints);
      if (it->second.roots != l - m) {
        const int roots = it->second.roots;
        single_.erase(it);
        throw Error(ErrorCode::kInternal, "GetLobeMoments: found " + std::to_string(roots) +
                                              " roots of Pbar_" + std::to_string(l) + "^" +
                                              std::to_string(m));
      }
    }
    return it->second;
  }

 private:
  static constexpr int kQuadraturePoints = 24;

  void Extend(int degree) {
    if (degree <= computed_) return;
    const size_t begin = moments_.size(), end = simd::TriangleIndex(degree, degree) + 1;
    moments_.resize(end);
    std::vector<std::pair<int, int>> todo;
    for (int l = computed_ + 1; l <= degree; ++l) {
      for (int m = 0; m <= l; ++m) todo.emplace_back(l, m);
    }
    detail::ParallelFor(size_t{0}, todo.size(), [&](size_t k) {
      const auto [l, m] = todo[k];
      moments_[simd::TriangleIndex(l, m)] = ComputeLegendreMoments(l, m, kQuadraturePoints);
    });
    for (size_t k = begin; k < end; ++k) {
      if (moments_[k].roots != todo[k - begin].first - todo[k - begin].second) {
        moments_.resize(begin);
        throw Error(ErrorCode::kInternal,
                    "GetLobeMoments: found " + std::to_string(moments_[k].roots) +
                        " roots of Pbar_" + std::to_string(todo[k - begin].first) + "^" +
                        std::to_string(todo[k - begin].second));
      }
    }
    computed_ = degree;
  }

  std::mutex mutex_;
  std::vector<LegendreMoments> moments_;
  int computed_ = -1;
  std::map<std::pair<int, int>, LegendreMoments> single_;
};

// Domain constants (engine/DESIGN.md section 1): the azimuthal factor of m != 0 integrates to 2 per
// sign and peaks at 1; m = 0 has none (2 pi). HSH carry sqrt(2) more normalization and
// dz = dx / 2.
LobeMoments ToLobe(Domain domain, int m, const LegendreMoments& p) {
  const double sqrt2 = std::numbers::sqrt2, pi = std::numbers::pi;
  const double pad = 1 + kLobeBoundPadding;
  LobeMoments lobe;
  if (m == 0) {
    const double mass_scale = domain == Domain::kSphere ? 2 * pi : pi * sqrt2;
    const double bound_scale = domain == Domain::kSphere ? 1 : sqrt2;
    lobe.mass[0] = mass_scale * p.positive_integral;
    lobe.mass[1] = mass_scale * p.negative_integral;
    lobe.bound[0] = bound_scale * p.positive_max * pad;
    lobe.bound[1] = bound_scale * p.negative_max * pad;
  } else {
    const double mass_scale = domain == Domain::kSphere ? 2 * sqrt2 : 2;
    const double bound_scale = domain == Domain::kSphere ? sqrt2 : 2;
    const double integral = p.positive_integral + p.negative_integral;
    const double peak = std::max(p.positive_max, p.negative_max);
    lobe.mass[0] = lobe.mass[1] = mass_scale * integral;
    lobe.bound[0] = lobe.bound[1] = bound_scale * peak * pad;
  }
  return lobe;
}

void CheckLobeDegree(const char* where, int degree) {
  CheckDegree(where, degree, kMaxLobeDegree, "lobe moments");
}

}  // namespace
}  // namespace detail

LobeMoments GetLobeMoments(Domain domain, int l, int m) {
  constexpr const char* kWhere = "GetLobeMoments";
  detail::CheckLobeDegree(kWhere, l);
  if (m < -l || m > l) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "order m = " + std::to_string(m) + " is outside [-" + std::to_string(l) + ", " +
                     std::to_string(l) + "]");
  }
  const int am = std::abs(m);
  return detail::ToLobe(domain, am, detail::MomentCache::Instance().Get(l, am));
}

std::vector<LobeMoments> GetLobeMoments(Domain domain, int degree) {
  detail::CheckLobeDegree("GetLobeMoments", degree);
  const std::vector<detail::LegendreMoments> moments = detail::MomentCache::Instance().Get(degree);
  std::vector<LobeMoments> lobes(static_cast<size_t>(BasisCount(degree)));
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) {
      const int am = std::abs(m);
      lobes[static_cast<size_t>(BasisIndex(l, m))] =
          detail::ToLobe(domain, am, moments[simd::TriangleIndex(l, am)]);
    }
  }
  return lobes;
}

}  // namespace shs
