// Dynamic dispatch for the tent draws (tent-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/tent.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/tent-inl.h"
#include "simd/tent.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void TentSamplesF32(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                                 const uint32_t* picked, const uint64_t* a, const uint64_t* b,
                                 float* x, float* y, float* z, float* g) {
  TentSamplesImpl(hemisphere, hashed, grid, n, picked, a, b, x, y, z, g);
}
HWY_NOINLINE void TentSamplesF64(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                                 const uint32_t* picked, const uint64_t* a, const uint64_t* b,
                                 double* x, double* y, double* z, double* g) {
  TentSamplesImpl(hemisphere, hashed, grid, n, picked, a, b, x, y, z, g);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(TentSamplesF32);
HWY_EXPORT(TentSamplesF64);

template <>
void TentSamples<float>(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                        const uint32_t* picked, const uint64_t* a, const uint64_t* b, float* x,
                        float* y, float* z, float* g) {
  HWY_DYNAMIC_DISPATCH(TentSamplesF32)(hemisphere, hashed, grid, n, picked, a, b, x, y, z, g);
}
template <>
void TentSamples<double>(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                         const uint32_t* picked, const uint64_t* a, const uint64_t* b, double* x,
                         double* y, double* z, double* g) {
  HWY_DYNAMIC_DISPATCH(TentSamplesF64)(hemisphere, hashed, grid, n, picked, a, b, x, y, z, g);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
