// The row combination of simd/rows.h on every compiled target against its scalar twin, bit
// for bit, and against explicit sums.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "simd/rows.h"
#include "simd/targets.h"

namespace shs {
namespace {

class RowsTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(RowsTarget);

// The kernel-mixture grid's transforms: every column of w^T A, for shapes with and without a tail
// of columns past the last whole vector, bit for bit as the twin rounds it.
TEST_P(RowsTarget, RowCombinationMatchesTwinAndExplicitSums) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (size_t rows : {size_t{1}, size_t{3}, size_t{50}}) {
    for (size_t cols : {size_t{1}, size_t{7}, size_t{8}, size_t{49}, size_t{50}, size_t{67}}) {
      std::vector<double> w(rows), table(rows * cols);
      for (double& v : w) v = uniform(rng);
      for (double& v : table) v = uniform(rng);
      std::vector<double> out(cols + 1, 7.0), twin(cols);
      simd::RowCombination(rows, cols, w.data(), table.data(), out.data());
      simd::RowCombinationScalar(rows, cols, w.data(), table.data(), twin.data(),
                                 simd::DispatchedRounding());
      EXPECT_EQ(out[cols], 7.0) << "nothing written past the row";
      for (size_t c = 0; c < cols; ++c) {
        double sum = 0, scale = 0;
        for (size_t r = 0; r < rows; ++r) {
          sum += w[r] * table[r * cols + c];
          scale += std::fabs(w[r] * table[r * cols + c]);
        }
        ASSERT_EQ(out[c], twin[c]) << rows << " x " << cols << " column " << c;
        ASSERT_NEAR(out[c], sum, 1e-14 * scale) << rows << " x " << cols << " column " << c;
      }
    }
  }
}

}  // namespace
}  // namespace shs
