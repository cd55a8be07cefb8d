// Dynamic dispatch for the candidate directions (directions-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/directions.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/directions-inl.h"
#include "simd/directions.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void CandidateDirectionsF32(bool hemisphere, bool hashed, size_t n, const uint64_t* a,
                                         const uint64_t* b, float* x, float* y, float* z) {
  CandidateDirectionsImpl(hemisphere, hashed, n, a, b, x, y, z);
}
HWY_NOINLINE void CandidateDirectionsF64(bool hemisphere, bool hashed, size_t n, const uint64_t* a,
                                         const uint64_t* b, double* x, double* y, double* z) {
  CandidateDirectionsImpl(hemisphere, hashed, n, a, b, x, y, z);
}
HWY_NOINLINE void CandidateDirectionsInterleavedF32(bool hemisphere, bool hashed, size_t n,
                                                    const uint64_t* a, const uint64_t* b,
                                                    float* xyz) {
  CandidateDirectionsInterleavedImpl(hemisphere, hashed, n, a, b, xyz);
}
HWY_NOINLINE void CandidateDirectionsInterleavedF64(bool hemisphere, bool hashed, size_t n,
                                                    const uint64_t* a, const uint64_t* b,
                                                    double* xyz) {
  CandidateDirectionsInterleavedImpl(hemisphere, hashed, n, a, b, xyz);
}

HWY_NOINLINE void MapDirectionsF32(bool hemisphere, size_t n, const double* u, const double* v,
                                   float* x, float* y, float* z) {
  MapDirectionsImpl(hemisphere, n, u, v, x, y, z);
}
HWY_NOINLINE void MapDirectionsF64(bool hemisphere, size_t n, const double* u, const double* v,
                                   double* x, double* y, double* z) {
  MapDirectionsImpl(hemisphere, n, u, v, x, y, z);
}
HWY_NOINLINE void InterleaveDirectionsF32(size_t n, const float* x, const float* y, const float* z,
                                          float* xyz) {
  InterleaveDirectionsImpl(n, x, y, z, xyz);
}
HWY_NOINLINE void InterleaveDirectionsF64(size_t n, const double* x, const double* y,
                                          const double* z, double* xyz) {
  InterleaveDirectionsImpl(n, x, y, z, xyz);
}
}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(CandidateDirectionsF32);
HWY_EXPORT(CandidateDirectionsF64);
HWY_EXPORT(CandidateDirectionsInterleavedF32);
HWY_EXPORT(CandidateDirectionsInterleavedF64);
HWY_EXPORT(InterleaveDirectionsF32);
HWY_EXPORT(InterleaveDirectionsF64);
HWY_EXPORT(MapDirectionsF32);
HWY_EXPORT(MapDirectionsF64);
template <>
void MapDirections<float>(bool hemisphere, size_t n, const double* u, const double* v, float* x,
                          float* y, float* z) {
  HWY_DYNAMIC_DISPATCH(MapDirectionsF32)(hemisphere, n, u, v, x, y, z);
}
template <>
void MapDirections<double>(bool hemisphere, size_t n, const double* u, const double* v, double* x,
                           double* y, double* z) {
  HWY_DYNAMIC_DISPATCH(MapDirectionsF64)(hemisphere, n, u, v, x, y, z);
}

template <>
void CandidateDirectionsInterleaved<float>(bool hemisphere, bool hashed, size_t n,
                                           const uint64_t* a, const uint64_t* b, float* xyz) {
  HWY_DYNAMIC_DISPATCH(CandidateDirectionsInterleavedF32)(hemisphere, hashed, n, a, b, xyz);
}
template <>
void CandidateDirectionsInterleaved<double>(bool hemisphere, bool hashed, size_t n,
                                            const uint64_t* a, const uint64_t* b, double* xyz) {
  HWY_DYNAMIC_DISPATCH(CandidateDirectionsInterleavedF64)(hemisphere, hashed, n, a, b, xyz);
}

template <>
void CandidateDirections<float>(bool hemisphere, bool hashed, size_t n, const uint64_t* a,
                                const uint64_t* b, float* x, float* y, float* z) {
  HWY_DYNAMIC_DISPATCH(CandidateDirectionsF32)(hemisphere, hashed, n, a, b, x, y, z);
}
template <>
void CandidateDirections<double>(bool hemisphere, bool hashed, size_t n, const uint64_t* a,
                                 const uint64_t* b, double* x, double* y, double* z) {
  HWY_DYNAMIC_DISPATCH(CandidateDirectionsF64)(hemisphere, hashed, n, a, b, x, y, z);
}

template <>
void InterleaveDirections<float>(size_t n, const float* x, const float* y, const float* z,
                                 float* xyz) {
  HWY_DYNAMIC_DISPATCH(InterleaveDirectionsF32)(n, x, y, z, xyz);
}
template <>
void InterleaveDirections<double>(size_t n, const double* x, const double* y, const double* z,
                                  double* xyz) {
  HWY_DYNAMIC_DISPATCH(InterleaveDirectionsF64)(n, x, y, z, xyz);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
