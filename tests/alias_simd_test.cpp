// The alias picks of simd/alias.h on every compiled target against their scalar twin: tables
// of sizes that are and are not powers of two, every batch length up to a few vectors (the
// scalar tail), and the words at the ends of the range (slot count - 1, low half 0 and 2^32 - 1).
#include <gtest/gtest.h>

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

TEST_P(AliasTarget, DivideByMatchesScalarDivision) {
  CounterRng rng(12, 0);
  for (double divisor : {3.0, 0.1, 7e-300, 1e300, -2.5}) {
    std::vector<double> values(67), twin(67);
    for (size_t k = 0; k < values.size(); ++k) {
      values[k] = UnitDouble(rng.Next()) * (k % 3 == 0 ? 1e-300 : k % 3 == 1 ? 1.0 : 1e300);
      twin[k] = values[k] / divisor;
    }
    for (size_t n : {size_t{0}, size_t{1}, size_t{9}, size_t{67}}) {
      std::vector<double> v(values);
      simd::DivideBy(n, v.data(), divisor);
      for (size_t k = 0; k < v.size(); ++k) {
        ASSERT_EQ(v[k], k < n ? twin[k] : values[k]) << "divisor " << divisor << " k " << k;
      }
    }
  }
}

}  // namespace
}  // namespace shs
