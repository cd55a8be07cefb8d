#include "replay/candidates.h"

#include <cmath>

#include "simd/lobe.h"

namespace shs::detail {

bool LobeTest::Accepts(double u, double v, double r) const {
  double y;
  if (kernel_ != nullptr) {
    y = (*kernel_)(1 - 2 * u);
  } else {
    simd::EvalLobeScalar(hemisphere_, l_, m_, 1, &u, &v, &y);
  }
  return r * bound_ < sign_ * y;
}

void LobeTest::AcceptBatch(size_t n, const double* u, const double* v, const double* r,
                           uint32_t base, std::vector<uint32_t>& accepted) const {
  constexpr size_t kMost = 1024;
  double y[kMost];
  for (size_t begin = 0; begin < n; begin += kMost) {
    const size_t count = std::min(kMost, n - begin);
    const double *ub = u + begin, *vb = v + begin, *rb = r + begin;
    if (kernel_ != nullptr) {
      // Plain arithmetic already: no SIMD result to second-guess.
      double z[kMost];
      for (size_t k = 0; k < count; ++k) z[k] = 1 - 2 * ub[k];
      kernel_->Evaluate(count, z, y);
      for (size_t k = 0; k < count; ++k) {
        if (rb[k] * bound_ < y[k]) accepted.push_back(base + static_cast<uint32_t>(begin + k));
      }
      continue;
    }
    simd::EvalLobe(hemisphere_, l_, m_, count, ub, vb, y);
    for (size_t k = 0; k < count; ++k) {
      const double threshold = rb[k] * bound_;
      const double value = sign_ * y[k];
      const bool accept = std::fabs(value - threshold) <= 1e-12 * bound_
                              ? Accepts(ub[k], vb[k], rb[k])
                              : threshold < value;
      if (accept) accepted.push_back(base + static_cast<uint32_t>(begin + k));
    }
  }
}

}  // namespace shs::detail
