#include "shs/basis.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "numerics/legendre.h"
#include "shs/error.h"
#include "simd/basis.h"
#include "simd/targets.h"
#include "validate.h"

namespace shs {

double DomainArea(Domain domain) {
  return domain == Domain::kHemisphere ? 2 * std::numbers::pi : 4 * std::numbers::pi;
}

namespace {

// The argument of the Legendre functions, cos t = sign (1 - u), and sin t, from the
// direction's cos t and 1 - cos t (each accurate where it is small). Hemisphere: the
// argument is cos t' = 2 cos t - 1, so 1 - cos t' = 2 (1 - cos t) and 1 + cos t' = 2 cos t.
template <typename T>
struct LegendreArgument {
  T sign, u, s;
};

template <typename T>
LegendreArgument<T> SphereArgument(T cos_t, T one_minus_cos_t, T one_plus_cos_t, T sin_t) {
  if (cos_t >= 0) return {T{1}, one_minus_cos_t, sin_t};
  return {T{-1}, one_plus_cos_t, sin_t};
}

template <typename T>
LegendreArgument<T> HemisphereArgument(T cos_t, T one_minus_cos_t) {
  const T s = 2 * std::sqrt(cos_t * one_minus_cos_t);
  if (cos_t >= T(0.5)) return {T{1}, 2 * one_minus_cos_t, s};
  return {T{-1}, 2 * cos_t, s};
}

// Fills out[] from the Legendre argument and the azimuth phi. The recurrences run in long
// double (x87's 64-bit significand on x86) whatever T is: near a pole the Legendre
// functions differ from their pole values by l^2 (1 - |cos t|) / 2, a change below one
// double ulp per step of the recurrence that double arithmetic would round away.
using Wide = long double;

template <typename T>
void ReferenceFromArgument(Domain domain, int degree, const LegendreArgument<Wide>& arg, Wide phi,
                           std::span<T> out) {
  const Wide norm = domain == Domain::kHemisphere ? std::numbers::sqrt2_v<Wide> : Wide{1};
  std::vector<Wide> column(static_cast<size_t>(degree) + 1);
  for (int m = 0; m <= degree; ++m) {
    detail::LegendreColumn<Wide>(m, degree, arg.sign, arg.u, arg.s, column.data());
    if (m == 0) {
      for (int l = 0; l <= degree; ++l) out[BasisIndex(l, 0)] = static_cast<T>(norm * column[l]);
      continue;
    }
    const Wide cos_m = std::cos(m * phi) * norm * std::numbers::sqrt2_v<Wide>;
    const Wide sin_m = std::sin(m * phi) * norm * std::numbers::sqrt2_v<Wide>;
    for (int l = m; l <= degree; ++l) {
      out[BasisIndex(l, m)] = static_cast<T>(cos_m * column[l - m]);
      out[BasisIndex(l, -m)] = static_cast<T>(sin_m * column[l - m]);
    }
  }
}

template <typename T>
void CheckReference(const char* where, int degree, size_t out_size) {
  detail::CheckDegree(where, degree, kMaxDegree<double>, detail::TypeName<T>());
  detail::CheckSize(where, "out", out_size, static_cast<size_t>(BasisCount(degree)));
}

}  // namespace

template <typename T>
void EvalBasisReference(Domain domain, int degree, T theta, T phi, std::span<T> out) {
  constexpr const char* kWhere = "EvalBasisReference";
  CheckReference<T>(kWhere, degree, out.size());
  if (!std::isfinite(theta) || !std::isfinite(phi)) {
    detail::Fail(
        ErrorCode::kInvalidArgument, kWhere,
        "angles (" + detail::Format(theta) + ", " + detail::Format(phi) + ") are not finite");
  }
  const Wide t = theta, cos_t = std::cos(t), sin_half = std::sin(t / 2), cos_half = std::cos(t / 2);
  const Wide one_minus = 2 * sin_half * sin_half;
  const LegendreArgument<Wide> arg =
      domain == Domain::kHemisphere
          ? (cos_t > 0 ? HemisphereArgument<Wide>(cos_t, one_minus)
                       : HemisphereArgument<Wide>(0, 1))  // below the horizon: the rim
          : SphereArgument<Wide>(cos_t, one_minus, 2 * cos_half * cos_half, std::fabs(std::sin(t)));
  ReferenceFromArgument<T>(domain, degree, arg, phi, out);
}

template <typename T>
void EvalBasisReference(Domain domain, int degree, const Vector3<T>& w, std::span<T> out) {
  constexpr const char* kWhere = "EvalBasisReference";
  CheckReference<T>(kWhere, degree, out.size());
  if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "direction (" + detail::Format(w.x) + ", " + detail::Format(w.y) + ", " +
                     detail::Format(w.z) + ") is not finite");
  }
  // Straight from the components, never through theta: cos(fl(pi/2)) is 6e-17, not 0, and
  // the hemisphere's sqrt(cos t) would turn that into 1e-8 on the rim. The direction is
  // normalized, so the reference is the value at w / |w|.
  const Wide x = w.x, y = w.y, z = w.z;
  const Wide rho = std::hypot(x, y), phi = std::atan2(y, x);
  const Wide r = std::hypot(rho, z), cos_t = z / r, sin_t = rho / r;
  // 1 -+ cos t from sin^2 t where it is small.
  const Wide one_minus = cos_t > 0 ? sin_t * sin_t / (1 + cos_t) : 1 - cos_t;
  const Wide one_plus = cos_t < 0 ? sin_t * sin_t / (1 - cos_t) : 1 + cos_t;
  const LegendreArgument<Wide> arg = domain == Domain::kHemisphere
                                         ? (cos_t > 0 ? HemisphereArgument<Wide>(cos_t, one_minus)
                                                      : HemisphereArgument<Wide>(0, 1))
                                         : SphereArgument<Wide>(cos_t, one_minus, one_plus, sin_t);
  ReferenceFromArgument<T>(domain, degree, arg, phi, out);
}

template <typename T>
void EvalBasis(Domain domain, int degree, const Vector3<T>& w, std::span<T> out) {
  constexpr const char* kWhere = "EvalBasis";
  detail::CheckDegree(kWhere, degree, kMaxDegree<T>, detail::TypeName<T>());
  detail::CheckSize(kWhere, "out", out.size(), static_cast<size_t>(BasisCount(degree)));
  detail::CheckDirections<T>(kWhere, {{&w.x, 1}, {&w.y, 1}, {&w.z, 1}});
  simd::EvalBasisScalar<T>(domain == Domain::kHemisphere, degree, w.x, w.y, w.z, out.data());
}

template <typename T>
void EvalBasisBatch(Domain domain, int degree, const DirectionBatch<T>& w, std::span<T> out,
                    size_t stride) {
  constexpr const char* kWhere = "EvalBasisBatch";
  detail::CheckDegree(kWhere, degree, kMaxDegree<T>, detail::TypeName<T>());
  detail::CheckDirections<T>(kWhere, w);
  if (stride < w.size()) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "stride " + std::to_string(stride) + " is below the batch size " +
                     std::to_string(w.size()));
  }
  const size_t rows = static_cast<size_t>(BasisCount(degree));
  if (w.size() > 0) detail::CheckSize(kWhere, "out", out.size(), (rows - 1) * stride + w.size());
  simd::EvalBasis<T>(domain == Domain::kHemisphere, degree, w.size(), w.x.data(), w.y.data(),
                     w.z.data(), out.data(), stride);
}

template <typename T>
void EvalBasisBatch(Domain domain, int degree, const DirectionBatch<T>& w, std::span<T> out) {
  EvalBasisBatch<T>(domain, degree, w, out, w.size());
}

template <typename T>
void EvalDensityProposal(Domain domain, int degree, std::span<const T> coeffs,
                         const DirectionBatch<T>& w, std::span<T> f, std::span<T> g) {
  constexpr const char* kWhere = "EvalDensityProposal";
  detail::CheckDegree(kWhere, degree, kMaxDegree<T>, detail::TypeName<T>());
  detail::CheckCoefficients(kWhere, degree, coeffs);
  detail::CheckSumsFit(kWhere, domain, degree, coeffs);
  detail::CheckDirections<T>(kWhere, w);
  detail::CheckSize(kWhere, "f", f.size(), w.size());
  detail::CheckSize(kWhere, "g", g.size(), w.size());
  simd::EvalDensityProposal<T>(domain == Domain::kHemisphere, degree, coeffs.data(), w.size(),
                               w.x.data(), w.y.data(), w.z.data(), f.data(), g.data());
}

const char* SimdTargetName() { return simd::DispatchedTargetName(); }

template void EvalBasisReference<double>(Domain, int, double, double, std::span<double>);
template void EvalBasisReference<long double>(Domain, int, long double, long double,
                                              std::span<long double>);
template void EvalBasisReference<double>(Domain, int, const Vector3<double>&, std::span<double>);
template void EvalBasisReference<long double>(Domain, int, const Vector3<long double>&,
                                              std::span<long double>);
template void EvalBasis<float>(Domain, int, const Vector3f&, std::span<float>);
template void EvalBasis<double>(Domain, int, const Vector3d&, std::span<double>);
template void EvalBasisBatch<float>(Domain, int, const DirectionBatch<float>&, std::span<float>);
template void EvalBasisBatch<double>(Domain, int, const DirectionBatch<double>&, std::span<double>);
template void EvalBasisBatch<float>(Domain, int, const DirectionBatch<float>&, std::span<float>,
                                    size_t);
template void EvalBasisBatch<double>(Domain, int, const DirectionBatch<double>&, std::span<double>,
                                     size_t);
template void EvalDensityProposal<float>(Domain, int, std::span<const float>,
                                         const DirectionBatch<float>&, std::span<float>,
                                         std::span<float>);
template void EvalDensityProposal<double>(Domain, int, std::span<const double>,
                                          const DirectionBatch<double>&, std::span<double>,
                                          std::span<double>);

}  // namespace shs
