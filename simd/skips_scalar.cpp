// The scalar twin of skips-inl.h.
#include "simd/skips.h"

namespace shs::simd {

size_t SkipRunScalar(const uint8_t* p, size_t n, uint64_t* sum) {
  uint64_t total = 0;
  size_t r = 0;
  for (; r < n && p[r] != 255; ++r) total += p[r];
  *sum = total;
  return r;
}

}  // namespace shs::simd
