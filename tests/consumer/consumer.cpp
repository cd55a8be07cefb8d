// Bakes a small set, samples a density through the C++ API and checks what comes back.
#include <cmath>
#include <cstdio>
#include <vector>

#include "shs/density.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

int main() {
  shs::BakeOptions options;
  options.degree = 2;
  options.candidates = 1 << 14;
  const auto set = shs::SequenceSet::Bake(options);
  const std::vector<double> coeffs{1.0, 0.2, 0.5, -0.1, 0, 0, 0.1, 0, 0};
  const shs::Density density(set, coeffs, shs::SampleMode::kExact);
  shs::Sampler sampler(set, 7);
  std::vector<shs::DirectionSample<float>> samples(1000);
  sampler.Sample<float>(density, samples);
  for (const auto& s : samples) {
    const double length = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
    if (std::fabs(length - 1) > 1e-5 || !(s.pdf > 0)) return 1;
  }
  // Errors cross the library boundary as shs::Error.
  try {
    const shs::Density bad(set, std::vector<double>(4, 1.0));
    return 1;
  } catch (const shs::Error& e) {
    if (e.code() != shs::ErrorCode::kInvalidArgument) return 1;
  }
  std::printf("consumer: %zu samples, Z+ %.6f\n", samples.size(), density.PositiveMass());
  return 0;
}
