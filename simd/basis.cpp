// Dynamic dispatch for the basis routines: compiles basis-inl.h and basis_one-inl.h once per
// Highway target and exports one entry per routine and lane type; the wrappers below pick the
// best target at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/basis.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/basis-inl.h"
#include "simd/basis.h"
#include "simd/basis_one-inl.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE void EvalBasisF32(bool hemisphere, int degree, size_t n, const float* x,
                               const float* y, const float* z, float* out, size_t stride) {
  EvalBasisImpl(hemisphere, degree, n, x, y, z, out, stride);
}
HWY_NOINLINE void EvalBasisF64(bool hemisphere, int degree, size_t n, const double* x,
                               const double* y, const double* z, double* out, size_t stride) {
  EvalBasisImpl(hemisphere, degree, n, x, y, z, out, stride);
}
HWY_NOINLINE void EvalDensityProposalF32(bool hemisphere, int degree, const float* coeffs, size_t n,
                                         const float* x, const float* y, const float* z, float* f,
                                         float* g) {
  EvalDensityProposalImpl(hemisphere, degree, coeffs, n, x, y, z, f, g);
}
HWY_NOINLINE void EvalDensityProposalF64(bool hemisphere, int degree, const double* coeffs,
                                         size_t n, const double* x, const double* y,
                                         const double* z, double* f, double* g) {
  EvalDensityProposalImpl(hemisphere, degree, coeffs, n, x, y, z, f, g);
}
HWY_NOINLINE void EvalDensityF32(bool hemisphere, int degree, const float* columns, size_t n,
                                 const float* x, const float* y, const float* z, float* f) {
  EvalDensityImpl(hemisphere, degree, columns, n, x, y, z, f);
}
HWY_NOINLINE void EvalDensityF64(bool hemisphere, int degree, const double* columns, size_t n,
                                 const double* x, const double* y, const double* z, double* f) {
  EvalDensityImpl(hemisphere, degree, columns, n, x, y, z, f);
}
HWY_NOINLINE void EvalDensityMixtureF32(bool hemisphere, int degree, const float* coeffs,
                                        const float* proposal, size_t n, const float* x,
                                        const float* y, const float* z, float* f, float* g) {
  EvalDensityMixtureImpl(hemisphere, degree, coeffs, proposal, n, x, y, z, f, g);
}
HWY_NOINLINE void EvalDensityMixtureF64(bool hemisphere, int degree, const double* coeffs,
                                        const double* proposal, size_t n, const double* x,
                                        const double* y, const double* z, double* f, double* g) {
  EvalDensityMixtureImpl(hemisphere, degree, coeffs, proposal, n, x, y, z, f, g);
}
HWY_NOINLINE void EvalDensityOneF64(bool hemisphere, int degree, const double* coeffs,
                                    const double* proposal, double x, double y, double z, double* f,
                                    double* g) {
  EvalDensityOneImpl(hemisphere, degree, coeffs, proposal, x, y, z, f, g);
}
HWY_NOINLINE size_t FindBadDirectionF32(size_t n, const float* x, const float* y, const float* z,
                                        float tolerance) {
  return FindBadDirectionImpl(n, x, y, z, tolerance);
}
HWY_NOINLINE size_t FindBadDirectionF64(size_t n, const double* x, const double* y, const double* z,
                                        double tolerance) {
  return FindBadDirectionImpl(n, x, y, z, tolerance);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(EvalBasisF32);
HWY_EXPORT(EvalBasisF64);
HWY_EXPORT(EvalDensityProposalF32);
HWY_EXPORT(EvalDensityProposalF64);
HWY_EXPORT(EvalDensityF32);
HWY_EXPORT(EvalDensityF64);
HWY_EXPORT(EvalDensityMixtureF32);
HWY_EXPORT(EvalDensityMixtureF64);
HWY_EXPORT(EvalDensityOneF64);
HWY_EXPORT(FindBadDirectionF32);
HWY_EXPORT(FindBadDirectionF64);

template <>
void EvalBasis<float>(bool hemisphere, int degree, size_t n, const float* x, const float* y,
                      const float* z, float* out, size_t stride) {
  HWY_DYNAMIC_DISPATCH(EvalBasisF32)(hemisphere, degree, n, x, y, z, out, stride);
}
template <>
void EvalBasis<double>(bool hemisphere, int degree, size_t n, const double* x, const double* y,
                       const double* z, double* out, size_t stride) {
  HWY_DYNAMIC_DISPATCH(EvalBasisF64)(hemisphere, degree, n, x, y, z, out, stride);
}
template <>
void EvalDensity<float>(bool hemisphere, int degree, const float* columns, size_t n, const float* x,
                        const float* y, const float* z, float* f) {
  HWY_DYNAMIC_DISPATCH(EvalDensityF32)(hemisphere, degree, columns, n, x, y, z, f);
}
template <>
void EvalDensity<double>(bool hemisphere, int degree, const double* columns, size_t n,
                         const double* x, const double* y, const double* z, double* f) {
  HWY_DYNAMIC_DISPATCH(EvalDensityF64)(hemisphere, degree, columns, n, x, y, z, f);
}
template <>
void EvalDensityProposal<float>(bool hemisphere, int degree, const float* coeffs, size_t n,
                                const float* x, const float* y, const float* z, float* f,
                                float* g) {
  HWY_DYNAMIC_DISPATCH(EvalDensityProposalF32)(hemisphere, degree, coeffs, n, x, y, z, f, g);
}
template <>
void EvalDensityProposal<double>(bool hemisphere, int degree, const double* coeffs, size_t n,
                                 const double* x, const double* y, const double* z, double* f,
                                 double* g) {
  HWY_DYNAMIC_DISPATCH(EvalDensityProposalF64)(hemisphere, degree, coeffs, n, x, y, z, f, g);
}
template <>
void EvalDensityMixture<float>(bool hemisphere, int degree, const float* coeffs,
                               const float* proposal, size_t n, const float* x, const float* y,
                               const float* z, float* f, float* g) {
  HWY_DYNAMIC_DISPATCH(EvalDensityMixtureF32)
  (hemisphere, degree, coeffs, proposal, n, x, y, z, f, g);
}
template <>
void EvalDensityMixture<double>(bool hemisphere, int degree, const double* coeffs,
                                const double* proposal, size_t n, const double* x, const double* y,
                                const double* z, double* f, double* g) {
  HWY_DYNAMIC_DISPATCH(EvalDensityMixtureF64)
  (hemisphere, degree, coeffs, proposal, n, x, y, z, f, g);
}
void EvalDensityOne(bool hemisphere, int degree, const double* coeffs, const double* proposal,
                    double x, double y, double z, double* f, double* g) {
  HWY_DYNAMIC_DISPATCH(EvalDensityOneF64)(hemisphere, degree, coeffs, proposal, x, y, z, f, g);
}
template <>
size_t FindBadDirection<float>(size_t n, const float* x, const float* y, const float* z,
                               float tolerance) {
  return HWY_DYNAMIC_DISPATCH(FindBadDirectionF32)(n, x, y, z, tolerance);
}
template <>
size_t FindBadDirection<double>(size_t n, const double* x, const double* y, const double* z,
                                double tolerance) {
  return HWY_DYNAMIC_DISPATCH(FindBadDirectionF64)(n, x, y, z, tolerance);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
