#include "proposal/alias_table.h"

#include <cmath>
#include <string>

#include "shs/error.h"
#include "validate.h"

namespace shs::detail {

void AliasTable::Build(double total, const double* weights) {
  // Shares in fixed point, a slot being 2^32: the pairing's chain of subtractions is then one
  // integer operation per entry, not a floating-point add's latency, and exact. Small tables
  // keep the scratch on the stack.
  constexpr size_t kOnStack = 512;
  const size_t n = size();
  if (!(total > 0) || !std::isfinite(total)) {
    Fail(ErrorCode::kInvalidArgument, "AliasTable",
         "the weights sum to " + Format(total) + ", not a positive finite number");
  }
  double scale = static_cast<double>(n) * 0x1p32 / total;
  std::vector<double> normalized;
  if (!std::isfinite(scale)) {
    // A sum so small that n 2^32 / sum overflows: the shares from the weights over it.
    normalized.resize(n);
    for (size_t j = 0; j < n; ++j) normalized[j] = weights[j] / total;
    weights = normalized.data();
    scale = static_cast<double>(n) * 0x1p32;
  }
  // Larger ones keep it in the thread's scratch between tables, up to 2^20 entries: fresh pages
  // cost more than the pairing (a fault per 4 KiB, a third of a 16 k-entry table's build).
  constexpr size_t kKept = size_t{1} << 20;
  int64_t shares_stack[kOnStack];
  uint32_t lists_stack[2 * kOnStack];
  thread_local std::vector<int64_t> shares_kept;
  thread_local std::vector<uint32_t> lists_kept;
  std::vector<int64_t> shares_fresh;
  std::vector<uint32_t> lists_fresh;
  std::vector<int64_t>& shares_heap = n <= kKept ? shares_kept : shares_fresh;
  std::vector<uint32_t>& lists_heap = n <= kKept ? lists_kept : lists_fresh;
  if (n > kOnStack) {
    if (shares_heap.size() < n) shares_heap.resize(n);
    if (lists_heap.size() < 2 * n) lists_heap.resize(2 * n);
  }
  int64_t* shares = n > kOnStack ? shares_heap.data() : shares_stack;
  uint32_t* smalls = n > kOnStack ? lists_heap.data() : lists_stack;
  uint32_t* larges = smalls + n;
  // Rounded down: the shares' sum is at most n slots, short by under one unit per entry.
  const size_t small_count = simd::AliasShares(n, weights, scale, shares, smalls, larges);
  Pair(shares, smalls, small_count, larges);
}

void AliasTable::Pair(int64_t* shares, uint32_t* smalls, size_t small_count,
                      const uint32_t* larges) {
  constexpr int64_t kWhole = int64_t{1} << 32;
  const size_t n = size(), large_count = n - small_count;
  uint32_t* thresholds = bins_.data();
  uint32_t* aliases = thresholds + n;
  // The large entry g and its share stay in registers while small ones take from it; only
  // when it turns small does it go back in line (in the small position just used) and the
  // next large one come in.
  size_t next_small = 0, next_large = 0;
  if (small_count > 0 && large_count > 0) {
    uint32_t g = larges[0];
    int64_t share = shares[g];
    while (true) {
      const uint32_t s = smalls[next_small];
      thresholds[s] = static_cast<uint32_t>(shares[s]);
      aliases[s] = g;
      share -= kWhole - shares[s];
      if (share < kWhole) {
        shares[g] = share;
        smalls[next_small] = g;
        if (++next_large == large_count) break;
        g = larges[next_large];
        share = shares[g];
      } else if (++next_small == small_count) {
        shares[g] = share;
        break;
      }
    }
  }
  // Whatever remains keeps its slot whole (its own alias; the threshold is then moot): rounding
  // down left the smalls short by at most a unit per entry.
  for (size_t k = next_small; k < small_count; ++k) aliases[smalls[k]] = smalls[k];
  for (size_t k = next_large; k < large_count; ++k) aliases[larges[k]] = larges[k];
}

double AliasTable::PMF(uint32_t i) const {
  constexpr double kWord = 0x1p32;
  const uint32_t* thresholds = bins_.data();
  const uint32_t* aliases = thresholds + size();
  double share = 0;
  for (size_t j = 0; j < size(); ++j) {
    const bool whole = aliases[j] == j;
    if (j == i) share += whole ? 1 : thresholds[j] / kWord;
    if (!whole && aliases[j] == i) share += 1 - thresholds[j] / kWord;
  }
  return share / static_cast<double>(size());
}

}  // namespace shs::detail
