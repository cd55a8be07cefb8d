// The batch hash of simd/hash.h on every compiled target against rng.h's Mix64, its scalar
// twin, out of place and in place.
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

}  // namespace
}  // namespace shs
