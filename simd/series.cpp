// Dynamic dispatch for the order series (series-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/series.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include "hwy/highway.h"
#include "simd/series-inl.h"
#include "simd/series.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE double EvalOrderSeriesF64(bool hemisphere, int degree, const double* series, double x,
                                       double y, double z) {
  return EvalOrderSeriesImpl(hemisphere, degree, series, x, y, z);
}

HWY_NOINLINE void EvalOrderLobesF64(bool hemisphere, int degree, const double* lobes, double x,
                                    double y, double z, double* f, double* g) {
  EvalOrderLobesImpl(hemisphere, degree, lobes, x, y, z, f, g);
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(EvalOrderSeriesF64);
HWY_EXPORT(EvalOrderLobesF64);

void EvalOrderLobes(bool hemisphere, int degree, const double* lobes, double x, double y, double z,
                    double* f, double* g) {
  HWY_DYNAMIC_DISPATCH(EvalOrderLobesF64)(hemisphere, degree, lobes, x, y, z, f, g);
}

double EvalOrderSeries(bool hemisphere, int degree, const double* series, double x, double y,
                       double z) {
  return HWY_DYNAMIC_DISPATCH(EvalOrderSeriesF64)(hemisphere, degree, series, x, y, z);
}

// The table's entry for the chosen target; the first call of each function picks the target,
// so that the entry read is not the trampoline that does so.
OrderSeriesFunction DispatchedOrderSeries() {
  static const double kOne[kSeriesLanes] = {1};
  (void)EvalOrderSeries(false, 0, kOne, 0, 0, 1);
  return HWY_DISPATCH_TABLE(EvalOrderSeriesF64)[hwy::GetChosenTarget().GetIndex()];
}

OrderLobesFunction DispatchedOrderLobes() {
  static const double kOne[6 * kSeriesLanes] = {1};
  double f, g;
  EvalOrderLobes(false, 0, kOne, 0, 0, 1, &f, &g);
  return HWY_DISPATCH_TABLE(EvalOrderLobesF64)[hwy::GetChosenTarget().GetIndex()];
}

}  // namespace shs::simd
#endif  // HWY_ONCE
