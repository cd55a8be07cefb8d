// The alias picks of simd/alias.h on every compiled target against their scalar twin: tables
// of sizes that are and are not powers of two, every batch length up to a few vectors (the
// scalar tail), and the words at the ends of the range (slot count - 1, low half 0 and 2^32 - 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/rng.h"
#include "simd/alias.h"

namespace shs {
namespace {

class AliasTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(AliasTarget);

TEST_P(AliasTarget, PicksMatchTheScalarTwin) {
  CounterRng rng(11, 0);
  for (uint64_t count : {1u, 2u, 3u, 7u, 64u, 1000u, 65537u}) {
    std::vector<uint32_t> thresholds(count), aliases(count);
    for (uint64_t j = 0; j < count; ++j) {
      const uint64_t r = rng.Next();
      // Some slots keep their entry always (threshold 2^32 - 1) or never (0).
      thresholds[j] = j % 5 == 0 ? 0u : j % 5 == 1 ? 0xFFFFFFFFu : static_cast<uint32_t>(r);
      aliases[j] = static_cast<uint32_t>((r >> 32) % count);
    }
    std::vector<uint64_t> words(300);
    for (uint64_t& w : words) w = rng.Next();
    words[0] = ~0ull;
    words[1] = 0;
    words[2] = 0xFFFFFFFF00000000ull;
    words[3] = 0x00000000FFFFFFFFull;
    for (size_t n = 0; n <= words.size(); n += n < 40 ? 1 : 37) {
      std::vector<uint32_t> entries(n + 1, 0xDEADBEEF);
      simd::AliasPickBatch(thresholds.data(), aliases.data(), count, n, words.data(),
                           entries.data());
      for (size_t k = 0; k < n; ++k) {
        ASSERT_EQ(entries[k],
                  simd::AliasPickScalar(thresholds.data(), aliases.data(), count, words[k]))
            << "count " << count << " n " << n << " k " << k;
      }
      ASSERT_EQ(entries[n], 0xDEADBEEF) << "wrote past n = " << n;
    }
  }
}

// The shares and the split of a table's build, on every target, against the twin: weights
// spread over many decades, entries exactly at and a unit below a whole slot, lengths with and
// without a tail, and nothing written past n.
TEST_P(AliasTarget, AliasSharesMatchTwin) {
  CounterRng rng(12, 0);
  // A power of 2, so that the products below are exact.
  constexpr double kScale = 0x1p20;
  for (size_t n : {size_t{0}, size_t{1}, size_t{9}, size_t{67}, size_t{312}}) {
    std::vector<double> weights(n);
    for (size_t k = 0; k < n; ++k) {
      weights[k] = UnitDouble(rng.Next()) * (k % 3 == 0 ? 1e-300 : k % 3 == 1 ? 1.0 : 1e4);
    }
    if (n > 4) weights[3] = 0x1p12, weights[4] = (0x1p32 - 1) / kScale;
    std::vector<int64_t> shares(n), twin_shares(n);
    std::vector<uint32_t> smalls(n + 1, 0xDEADBEEF), larges(n + 1, 0xDEADBEEF);
    std::vector<uint32_t> twin_smalls(n), twin_larges(n);
    const size_t small =
        simd::AliasShares(n, weights.data(), kScale, shares.data(), smalls.data(), larges.data());
    const size_t twin_small = simd::AliasSharesScalar(n, weights.data(), kScale, twin_shares.data(),
                                                      twin_smalls.data(), twin_larges.data());
    ASSERT_EQ(small, twin_small) << "n " << n;
    EXPECT_EQ(shares, twin_shares) << "n " << n;
    for (size_t k = 0; k < small; ++k) ASSERT_EQ(smalls[k], twin_smalls[k]) << "small " << k;
    for (size_t k = 0; k < n - small; ++k) ASSERT_EQ(larges[k], twin_larges[k]) << "large " << k;
    EXPECT_EQ(smalls[n], 0xDEADBEEF) << "wrote past n = " << n;
    EXPECT_EQ(larges[n], 0xDEADBEEF) << "wrote past n = " << n;
    if (n > 4) {
      EXPECT_EQ(shares[3], int64_t{1} << 32);
      EXPECT_EQ(shares[4], (int64_t{1} << 32) - 1);
      EXPECT_EQ(std::count(larges.begin(), larges.begin() + (n - small), 3u), 1);
      EXPECT_EQ(std::count(smalls.begin(), smalls.begin() + small, 4u), 1);
    }
  }
}

}  // namespace
}  // namespace shs
