// The skip-byte scan of simd/skips.h on every compiled target against its scalar twin: runs
// of every length and alignment, escapes (255) at every position, and sums that overflow a
// byte and a 16-bit lane.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/rng.h"
#include "simd/skips.h"

namespace shs {
namespace {

class SkipsTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(SkipsTarget);

TEST_P(SkipsTarget, SkipRunMatchesScalarTwin) {
  CounterRng rng(5, 0);
  std::vector<uint8_t> bytes(4096 + 128);  // room for every offset below
  for (uint8_t& b : bytes) b = static_cast<uint8_t>(rng.Next() % 255);  // no escapes
  for (size_t offset = 0; offset < 67; ++offset) {
    for (size_t n : {size_t{0}, size_t{1}, size_t{15}, size_t{63}, size_t{64}, size_t{65},
                     size_t{300}, size_t{4096}}) {
      uint64_t sum = 1, twin = 2;
      ASSERT_EQ(simd::SkipRun(bytes.data() + offset, n, &sum), n);
      ASSERT_EQ(simd::SkipRunScalar(bytes.data() + offset, n, &twin), n);
      ASSERT_EQ(sum, twin) << offset << " " << n;
    }
  }
  // An escape at every position stops the run there, and only bytes before it count.
  for (size_t at = 0; at < 200; ++at) {
    std::vector<uint8_t> escaped(bytes.begin(), bytes.begin() + 256);
    escaped[at] = 255;
    if (at + 7 < escaped.size()) escaped[at + 7] = 255;
    uint64_t sum = 0, twin = 0;
    ASSERT_EQ(simd::SkipRun(escaped.data(), escaped.size(), &sum), at);
    ASSERT_EQ(simd::SkipRunScalar(escaped.data(), escaped.size(), &twin), at);
    ASSERT_EQ(sum, twin) << at;
  }
  // All 254s: the sum of 4096 of them needs more than 16 bits.
  std::vector<uint8_t> high(4096, 254);
  uint64_t sum = 0;
  ASSERT_EQ(simd::SkipRun(high.data(), high.size(), &sum), high.size());
  EXPECT_EQ(sum, 254u * 4096u);
}

}  // namespace
}  // namespace shs
