// Dynamic dispatch for the order series and lobes (series-inl.h), and their per-degree entries.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/series.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must come after foreach_target.h.
#include <utility>

#include "hwy/highway.h"
#include "simd/series-inl.h"
#include "simd/series.h"

HWY_BEFORE_NAMESPACE();
namespace shs::simd::HWY_NAMESPACE {

HWY_NOINLINE double EvalOrderSeriesF64(bool hemisphere, int degree, const double* series, double x,
                                       double y, double z) {
  return EvalOrderSeriesImpl(hemisphere, degree, series, x, y, z);
}

HWY_NOINLINE LobesFG EvalOrderLobesF64(bool hemisphere, int degree, const double* lobes, double x,
                                       double y, double z) {
  return EvalOrderLobesImpl(hemisphere, degree, lobes, x, y, z);
}

// One entry per degree of the power form: no switch on the degree, and each with only its own
// frame.
template <int kDegree>
HWY_NOINLINE double PowerSeriesF64(bool hemisphere, int /*degree*/, const double* series, double x,
                                   double y, double z) {
  return PowerSeries<kDegree>(hemisphere, series, x, y, z);
}

template <int kDegree>
HWY_NOINLINE LobesFG PowerLobesF64(bool hemisphere, int /*degree*/, const double* lobes, double x,
                                   double y, double z) {
  return PowerLobes<kDegree>(hemisphere, lobes, x, y, z);
}

template <size_t... kDegrees>
OrderSeriesFunction SeriesEntry(int degree, std::index_sequence<kDegrees...>) {
  constexpr OrderSeriesFunction kEntries[] = {&PowerSeriesF64<kDegrees>...};
  return kEntries[degree];
}

template <size_t... kDegrees>
OrderLobesFunction LobesEntry(int degree, std::index_sequence<kDegrees...>) {
  constexpr OrderLobesFunction kEntries[] = {&PowerLobesF64<kDegrees>...};
  return kEntries[degree];
}

using PowerDegrees = std::make_index_sequence<kMaxPowerDegree + 1>;

OrderSeriesFunction OrderSeriesFor(int degree) {
  return degree <= kMaxPowerDegree ? SeriesEntry(degree, PowerDegrees()) : &EvalOrderSeriesF64;
}

OrderLobesFunction OrderLobesFor(int degree) {
  return degree <= kMaxPowerDegree ? LobesEntry(degree, PowerDegrees()) : &EvalOrderLobesF64;
}

}  // namespace shs::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shs::simd {

HWY_EXPORT(EvalOrderSeriesF64);
HWY_EXPORT(EvalOrderLobesF64);
HWY_EXPORT(OrderSeriesFor);
HWY_EXPORT(OrderLobesFor);

LobesFG EvalOrderLobes(bool hemisphere, int degree, const double* lobes, double x, double y,
                       double z) {
  return HWY_DYNAMIC_DISPATCH(EvalOrderLobesF64)(hemisphere, degree, lobes, x, y, z);
}

double EvalOrderSeries(bool hemisphere, int degree, const double* series, double x, double y,
                       double z) {
  return HWY_DYNAMIC_DISPATCH(EvalOrderSeriesF64)(hemisphere, degree, series, x, y, z);
}

OrderSeriesFunction DispatchedOrderSeries(int degree) {
  return HWY_DYNAMIC_DISPATCH(OrderSeriesFor)(degree);
}

OrderLobesFunction DispatchedOrderLobes(int degree) {
  return HWY_DYNAMIC_DISPATCH(OrderLobesFor)(degree);
}

}  // namespace shs::simd
#endif  // HWY_ONCE
