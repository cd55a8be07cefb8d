// Helpers for tests that sample densities: draws from one stream, their chi-square test
// against the target or the proposal, and bit-for-bit comparison.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/stats.h"

namespace shs::test {

template <typename T>
std::vector<DirectionSample<T>> Draw(const Density& density, size_t n, uint64_t stream,
                                     SamplerOptions options = {}) {
  Sampler sampler(density.set_ptr(), stream, options);
  std::vector<DirectionSample<T>> out(n);
  sampler.Sample<T>(density, out);
  return out;
}

// n samples from each of `parts` partitions of one stream, as a renderer's tiles take them,
// all together.
template <typename T>
std::vector<DirectionSample<T>> DrawPartitions(const Density& density, uint32_t parts, size_t n,
                                               uint64_t stream) {
  std::vector<DirectionSample<T>> all;
  for (uint32_t part = 0; part < parts; ++part) {
    SamplerOptions o;
    o.partition = StreamPartition{part, parts};
    const auto samples = Draw<T>(density, n, stream, o);
    all.insert(all.end(), samples.begin(), samples.end());
  }
  return all;
}

// The chi-square p-value of samples against the target (f+ / Z+) or the proposal (g / W).
template <typename T>
double PValue(const Density& density, const std::vector<DirectionSample<T>>& samples,
              bool against_proposal, int rows = 16, int columns = 32) {
  std::vector<Vector3d> w;
  w.reserve(samples.size());
  for (const auto& s : samples) w.push_back({s.x, s.y, s.z});
  const DirectionGrid grid{density.domain(), rows, columns};
  const auto expected = ExpectedCounts(
      grid,
      [&](size_t n, const double* x, const double* y, const double* z, double* out) {
        if (against_proposal) {
          density.ProposalPDF({x, n}, {y, n}, {z, n}, {out, n});
        } else {
          density.TargetPDF({x, n}, {y, n}, {z, n}, {out, n});
        }
      },
      double(w.size()));
  return PearsonChiSquare(Histogram(grid, w), expected).p_value;
}

template <typename T>
bool Same(const std::vector<DirectionSample<T>>& a, const std::vector<DirectionSample<T>>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].x != b[k].x || a[k].y != b[k].y || a[k].z != b[k].z || a[k].pdf != b[k].pdf) {
      return false;
    }
  }
  return true;
}

// Samples whose direction (x, y, z, exactly) equals an earlier one's.
template <typename T>
size_t Repeats(const std::vector<DirectionSample<T>>& samples) {
  std::vector<std::array<T, 3>> w;
  w.reserve(samples.size());
  for (const auto& s : samples) w.push_back({s.x, s.y, s.z});
  std::sort(w.begin(), w.end());
  size_t repeats = 0;
  for (size_t k = 1; k < w.size(); ++k) repeats += w[k] == w[k - 1];
  return repeats;
}

}  // namespace shs::test
