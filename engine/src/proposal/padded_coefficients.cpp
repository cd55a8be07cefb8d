// The one-direction tables of PaddedCoefficients, built on first need.
#include <algorithm>
#include <atomic>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "proposal/proposal.h"
#include "simd/basis.h"
#include "simd/series.h"

namespace shs::detail {

// Moves happen before the object is shared: plain loads and stores, no read-modify-writes.
void PaddedCoefficients::MoveLazy(Lazy& to, Lazy& from) {
  const Table* table = from.table.load(std::memory_order_relaxed);
  from.table.store(nullptr, std::memory_order_relaxed);
  Free(to.table.load(std::memory_order_relaxed));
  to.table.store(table, std::memory_order_relaxed);
  to.calls.store(from.calls.load(std::memory_order_relaxed), std::memory_order_relaxed);
}

PaddedCoefficients::PaddedCoefficients(PaddedCoefficients&& other) noexcept
    : values_(std::move(other.values_)),
      size_(other.size_),
      hemisphere_(other.hemisphere_),
      degree_(other.degree_) {
  MoveLazy(series_, other.series_);
  MoveLazy(lobes_, other.lobes_);
}

PaddedCoefficients& PaddedCoefficients::operator=(PaddedCoefficients&& other) noexcept {
  if (this != &other) {
    values_ = std::move(other.values_);
    size_ = other.size_;
    hemisphere_ = other.hemisphere_;
    degree_ = other.degree_;
    MoveLazy(series_, other.series_);
    MoveLazy(lobes_, other.lobes_);
  }
  return *this;
}

void PaddedCoefficients::Free(const Table* table) {
  static_assert(std::is_trivially_destructible_v<Table>);
  if (table != nullptr) {
    ::operator delete (const_cast<Table*>(table), std::align_val_t{alignof(Table)});
  }
}

void PaddedCoefficients::Assign(std::span<const double> values, size_t size, bool hemisphere,
                                int degree) {
  const size_t pad = simd::kOneDirectionPadding, n = std::min(values.size(), size);
  values_.assign(size + 2 * pad, 0.0);
  std::copy(values.begin(), values.begin() + static_cast<ptrdiff_t>(n), values_.begin() + pad);
  size_ = size;
  hemisphere_ = hemisphere;
  degree_ = degree;
}

PaddedCoefficients::~PaddedCoefficients() {
  Free(series_.table.load());
  Free(lobes_.table.load());
}

// Counts the calls of a missing table, and builds it once they pay for it (null before, or
// past kMaxSeriesDegree). A thread that loses the race to install it uses the winner's, which
// equals its own.
const PaddedCoefficients::Table* PaddedCoefficients::Build(Lazy& lazy, bool lobes) const {
  if (degree_ > simd::kMaxSeriesDegree ||
      lazy.calls.fetch_add(1, std::memory_order_relaxed) + 1 < kTableAfter) {
    return nullptr;
  }
  const bool low = degree_ <= simd::kMaxLowDegree;
  const size_t size = low     ? simd::kLowDegreeSize
                      : lobes ? simd::OrderLobesSize(degree_)
                              : simd::OrderSeriesSize(degree_);
  // Table is trivially destructible: its storage and its values' are released together.
  void* storage =
      ::operator new (sizeof(Table) + size * sizeof(double), std::align_val_t{alignof(Table)});
  auto* fresh = new (storage) Table{lobes ? nullptr : simd::DispatchedOrderSeries(degree_),
                                    lobes ? simd::DispatchedOrderLobes(degree_) : nullptr};
  if (low) {
    simd::MakeLowDegree(hemisphere_, degree_, data(), fresh->values());
  } else if (lobes) {
    simd::MakeOrderLobes(hemisphere_, degree_, data(), fresh->values());
  } else {
    simd::MakeOrderSeries(hemisphere_, degree_, data(), fresh->values());
  }
  const Table* table = nullptr;
  if (lazy.table.compare_exchange_strong(table, fresh, std::memory_order_acq_rel)) return fresh;
  Free(fresh);
  return table;
}

double PaddedCoefficients::SlowF(const Vector3d& w) const {
  if (Build(series_, false) != nullptr) return F(w);
  double f;
  simd::EvalDensityOne(hemisphere_, degree_, data(), nullptr, w.x, w.y, w.z, &f, nullptr);
  return f;
}

simd::LobesFG PaddedCoefficients::SlowLobesFG(const Vector3d& w) const {
  if (Build(lobes_, true) != nullptr) return LobesFG(w);
  simd::LobesFG fg;
  simd::EvalDensityOne(hemisphere_, degree_, data(), nullptr, w.x, w.y, w.z, &fg.f, &fg.g);
  return fg;
}

}  // namespace shs::detail
