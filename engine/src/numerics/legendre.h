// Fully normalized associated Legendre functions, the polar-form core of the reference.
#pragma once

#include <cmath>
#include <numbers>

namespace shs::detail {

// Writes Pbar_l^m(cos t) for l = m .. degree into out[l - m], where
//   Pbar_l^m = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m,  P_m^m = (2m-1)!! sin^m t  (no (-1)^m),
// given cos t as sign (1 - u), u = 1 - |cos t| >= 0, and s = sin t >= 0, each computed by the
// caller as accurately as it can (u and s from the small quantity near a pole).
//
// Holmes & Featherstone (2002): the sectoral start is a running product of
// sqrt((2k+1)/(2k)) s, and the column follows
//   Pbar_{m+1}^m = sqrt(2m+3) c Pbar_m^m,
//   Pbar_l^m = a (c Pbar_{l-1}^m - b Pbar_{l-2}^m),
//   a = sqrt((4l^2-1)/(l^2-m^2)),  b = sqrt(((l-1)^2-m^2)/(4(l-1)^2-1)),
// so no factorial is ever formed. The product c q is formed as sign (q - u q): near a pole
// c itself would round to an ulp that s does not know about, and the Legendre functions at
// |c| ~ 1 amplify that to l^2 ulp (Unsold's identity would show it). s^m underflows near the poles
// at high m although the column grows back as l rises, so values carry a separate power-of-two
// exponent (`scale`, always <= 0) that is folded back only when a value is written.
template <typename T>
void LegendreColumn(int m, int degree, T sign, T u, T s, T* out) {
  constexpr int kStep = 256;  // rescale by 2^256 whenever a value leaves [2^-256, 2^256]
  const T tiny = std::ldexp(T{1}, -kStep), huge = std::ldexp(T{1}, kStep);
  int scale = 0;
  T pmm = 1 / std::sqrt(4 * std::numbers::pi_v<T>);
  for (int k = 1; k <= m; ++k) {
    pmm *= std::sqrt((2 * k + T{1}) / (2 * k)) * s;
    if (pmm != 0 && std::fabs(pmm) < tiny) {
      pmm *= huge;
      scale -= kStep;
    }
  }
  out[0] = std::ldexp(pmm, scale);
  if (degree == m) return;
  const auto times_c = [&](T q) { return sign * (q - u * q); };
  T q2 = pmm, q1 = std::sqrt(2 * m + T{3}) * times_c(pmm);
  out[1] = std::ldexp(q1, scale);
  const T m2 = static_cast<T>(m) * m;
  for (int l = m + 2; l <= degree; ++l) {
    const T l2 = static_cast<T>(l) * l, lm1 = static_cast<T>(l - 1);
    const T a = std::sqrt((4 * l2 - 1) / (l2 - m2));
    const T b = std::sqrt((lm1 * lm1 - m2) / (4 * lm1 * lm1 - 1));
    const T q = a * (times_c(q1) - b * q2);
    q2 = q1;
    q1 = q;
    if (scale < 0 && std::fabs(q1) > huge) {
      q1 *= tiny;
      q2 *= tiny;
      scale += kStep;
    }
    out[l - m] = std::ldexp(q1, scale);
  }
}

}  // namespace shs::detail
