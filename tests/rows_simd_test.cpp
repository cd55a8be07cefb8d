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

// Many weight vectors against one table (the ring synthesis): blocks of four, three, two and one,
// strided weights, the same bits as the twin and as one combination per vector.
TEST_P(RowsTarget, RowCombinationsMatchTwinAndSingleCombinations) {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (size_t k : {size_t{1}, size_t{2}, size_t{3}, size_t{4}, size_t{7}, size_t{13}}) {
    for (size_t cols : {size_t{1}, size_t{8}, size_t{20}, size_t{24}, size_t{67}}) {
      const size_t rows = 17, w_stride = k + 3;
      std::vector<double> w(rows * w_stride), table(rows * cols);
      for (double& v : w) v = uniform(rng);
      for (double& v : table) v = uniform(rng);
      std::vector<double> out(k * cols + 1, 7.0), twin(k * cols), single(cols), column(rows);
      simd::RowCombinations(k, rows, cols, w.data(), w_stride, table.data(), out.data());
      simd::RowCombinationsScalar(k, rows, cols, w.data(), w_stride, table.data(), twin.data(),
                                  simd::DispatchedRounding());
      EXPECT_EQ(out[k * cols], 7.0) << "nothing written past the last row";
      for (size_t q = 0; q < k; ++q) {
        for (size_t r = 0; r < rows; ++r) column[r] = w[r * w_stride + q];
        simd::RowCombination(rows, cols, column.data(), table.data(), single.data());
        for (size_t c = 0; c < cols; ++c) {
          ASSERT_EQ(out[q * cols + c], twin[q * cols + c]) << k << " x " << cols << " at " << q;
          ASSERT_EQ(out[q * cols + c], single[c]) << k << " x " << cols << " at " << q;
        }
      }
    }
  }
}

}  // namespace
}  // namespace shs
