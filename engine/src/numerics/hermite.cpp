#include "numerics/hermite.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace shs::numerics {

// p' = qa u^2 + qb u + g0, its roots by the stable quadratic formula.
int Hermite::Extrema(double* u) const {
  const double qa = 6 * (v0 - v1) + 3 * (g0 + g1), qb = 6 * (v1 - v0) - 4 * g0 - 2 * g1;
  const double disc = qb * qb - 4 * qa * g0;
  if (!(disc >= 0)) return 0;
  const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
  double roots[2] = {qa != 0 ? q / qa : -1.0, q != 0 ? g0 / q : -1.0};
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  int count = 0;
  for (double r : roots) {
    if (r > 0 && r < 1) u[count++] = r;
  }
  return count;
}

double Hermite::ExtremumValue() const {
  double u[2];
  const int n = Extrema(u);
  double best = n > 0 ? (*this)(u[0]) : (*this)(0.5);
  if (n == 2 && std::fabs((*this)(u[1])) < std::fabs(best)) best = (*this)(u[1]);
  return best;
}

double Hermite::Root() const {
  double u = v0 / (v0 - v1);
  for (int i = 0; i < 3; ++i) {
    const double u2 = u * u;
    const double slope =
        6 * (v0 - v1) * (u2 - u) + g0 * (3 * u2 - 4 * u + 1) + g1 * (3 * u2 - 2 * u);
    const double next = slope != 0 ? u - (*this)(u) / slope : -1;
    if (!(next > 0 && next < 1)) break;
    u = next;
  }
  return u;
}

bool Hermite::MayHidePair(double s, bool crossing, double tolerance) const {
  double extrema[2];
  if (Extrema(extrema) != 2) return false;
  const double at0 = s * (*this)(extrema[0]), at1 = s * (*this)(extrema[1]);
  if (crossing) return -at0 > -tolerance && -at1 < tolerance;
  return std::min(at0, at1) <= tolerance;
}

}  // namespace shs::numerics
