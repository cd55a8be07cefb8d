// Argument checks shared by the public entry points: each throws shs::Error with a message
// that names the function and the offending value.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <string>

#include "shs/basis.h"
#include "shs/error.h"
#include "simd/basis.h"

namespace shs::detail {

template <typename T>
constexpr const char* TypeName() {
  if constexpr (sizeof(T) == sizeof(float)) return "float";
  if constexpr (sizeof(T) == sizeof(double)) return "double";
  return "long double";
}

// Shortest text that reads back as the same value, for error messages.
template <typename T>
std::string Format(T value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17Lg", static_cast<long double>(value));
  return buffer;
}

[[noreturn]] inline void Fail(ErrorCode code, const char* where, const std::string& what) {
  throw Error(code, std::string(where) + ": " + what);
}

inline void CheckDegree(const char* where, int degree, int max_degree, const char* type) {
  if (degree < 0 || degree > max_degree) {
    Fail(ErrorCode::kInvalidArgument, where,
         "degree " + std::to_string(degree) + " is outside [0, " + std::to_string(max_degree) +
             "] for " + type);
  }
}

inline void CheckSize(const char* where, const char* what, size_t size, size_t needed) {
  if (size < needed) {
    Fail(ErrorCode::kInvalidArgument, where,
         std::string(what) + " holds " + std::to_string(size) + " values, needs " +
             std::to_string(needed));
  }
}

// A coefficient vector must have exactly (degree+1)^2 finite entries.
template <typename T>
void CheckCoefficients(const char* where, int degree, std::span<const T> coeffs) {
  const size_t needed = static_cast<size_t>(BasisCount(degree));
  if (coeffs.size() != needed) {
    Fail(ErrorCode::kInvalidArgument, where,
         std::to_string(coeffs.size()) + " coefficients given, degree " + std::to_string(degree) +
             " needs " + std::to_string(needed));
  }
  for (size_t i = 0; i < needed; ++i) {
    if (!std::isfinite(coeffs[i])) {
      Fail(ErrorCode::kInvalidArgument, where,
           "coefficient " + std::to_string(i) + " is " + Format(coeffs[i]));
    }
  }
}

// |Y_l^m| <= sqrt((2l+1) / area) by Unsold's identity, so sum_i |c_i| sqrt((2l+1) / area)
// bounds every partial sum of f and g. Below T's largest value nothing can overflow, and so
// no infinity (or inf - inf = NaN) can leave an evaluation.
template <typename T>
void CheckSumsFit(const char* where, Domain domain, int degree, std::span<const T> coeffs) {
  double bound = 0;
  for (int l = 0; l <= degree; ++l) {
    double band = 0;
    for (int m = -l; m <= l; ++m) band += std::fabs(static_cast<double>(coeffs[BasisIndex(l, m)]));
    bound += band * std::sqrt((2 * l + 1) / DomainArea(domain));
  }
  if (!(bound < 0.5 * static_cast<double>(std::numeric_limits<T>::max()))) {
    Fail(ErrorCode::kInvalidArgument, where,
         "coefficients so large that sum |c_i| max|Y_i| = " + Format(bound) + " overflows " +
             TypeName<T>());
  }
}

// DensityOptions::caller_ns and PlanOptions::caller_ns: finite and >= 0.
inline void CheckCallerNs(const char* where, double caller_ns) {
  if (!(caller_ns >= 0 && caller_ns < 1e300)) {
    Fail(ErrorCode::kInvalidArgument, where,
         "caller cost " + Format(caller_ns) + " ns is not a finite non-negative number");
  }
}

// Equal lengths, and every direction finite and of unit length (to kUnitTolerance).
template <typename T>
void CheckDirections(const char* where, const DirectionBatch<T>& w) {
  const size_t n = w.x.size();
  if (w.y.size() != n || w.z.size() != n) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string(where) + ": direction arrays differ in length (x " + std::to_string(n) +
                    ", y " + std::to_string(w.y.size()) + ", z " + std::to_string(w.z.size()) +
                    ")");
  }
  const size_t bad =
      simd::FindBadDirection<T>(n, w.x.data(), w.y.data(), w.z.data(), kUnitTolerance<T>);
  if (bad < n) {
    throw Error(ErrorCode::kInvalidArgument, std::string(where) + ": direction " +
                                                 std::to_string(bad) + " (" + Format(w.x[bad]) +
                                                 ", " + Format(w.y[bad]) + ", " + Format(w.z[bad]) +
                                                 ") is not a finite unit vector");
  }
}

// One direction: the same test and message as CheckDirections for a batch of one. The message
// is built out of line, so that the test inlines into per-direction callers.
template <typename T>
[[noreturn, gnu::noinline, gnu::cold]] void FailDirection(const char* where, const Vector3<T>& w) {
  throw Error(ErrorCode::kInvalidArgument, std::string(where) + ": direction 0 (" + Format(w.x) +
                                               ", " + Format(w.y) + ", " + Format(w.z) +
                                               ") is not a finite unit vector");
}
template <typename T>
inline void CheckDirection(const char* where, const Vector3<T>& w) {
  if (simd::IsUnitDirection(w.x, w.y, w.z, kUnitTolerance<T>)) [[likely]]
    return;
  FailDirection(where, w);
}

}  // namespace shs::detail
