// The batch hashes of simd/hash.h on every compiled target against rng.h's Mix64, their scalar
// twin: of given words (out of place and in place), and of consecutive counters.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/rng.h"
#include "simd/hash.h"

namespace shs {
namespace {

class HashTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(HashTarget);

TEST_P(HashTarget, Mix64BatchIsMix64) {
  std::mt19937_64 rng(5);
  for (size_t n : {size_t{1}, size_t{7}, size_t{64}, size_t{333}}) {
    std::vector<uint64_t> in(n), out(n);
    for (uint64_t& w : in) w = rng();
    simd::Mix64Batch(n, in.data(), out.data());
    for (size_t k = 0; k < n; ++k) ASSERT_EQ(out[k], Mix64(in[k]));
    simd::Mix64Batch(n, in.data(), in.data());  // in place
    ASSERT_EQ(in, out);
  }
}

TEST_P(HashTarget, Mix64SequenceIsMix64OfCounters) {
  std::mt19937_64 rng(6);
  for (size_t n : {size_t{0}, size_t{1}, size_t{7}, size_t{8}, size_t{64}, size_t{1023}}) {
    // Steps that wrap past 2^64 within a vector, the gamma the streams use, and zero.
    for (const uint64_t step : {uint64_t{0}, uint64_t{1}, kGoldenGamma, ~uint64_t{0}}) {
      const uint64_t base = rng();
      std::vector<uint64_t> out(n + 1, 7);  // one word past the end, left alone
      simd::Mix64Sequence(n, base, step, out.data());
      for (size_t k = 0; k < n; ++k) ASSERT_EQ(out[k], Mix64(base + k * step)) << n << " " << k;
      ASSERT_EQ(out[n], 7u);
    }
  }
}

}  // namespace
}  // namespace shs
