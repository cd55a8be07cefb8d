// simd/targets.h: restricting dispatch to one target (Highway's per-target fixture) runs
// that target.
#include <gtest/gtest.h>

#include "hwy/targets.h"
#include "hwy/tests/hwy_gtest.h"
#include "simd/targets.h"

namespace shs {
namespace {

// Highway's per-target fixture: one instance per target compiled and supported, each
// restricting dynamic dispatch to its target for the duration of the test.
class DispatchTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(DispatchTarget);

TEST_P(DispatchTarget, DispatchRunsThisTarget) {
  EXPECT_STREQ(simd::DispatchedTargetName(), hwy::TargetName(GetParam()));
}

}  // namespace
}  // namespace shs
