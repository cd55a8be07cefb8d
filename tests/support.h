// Helpers shared by the tests: directions, error metrics and Pearson's chi-square test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "shs/basis.h"
#include "shs/error.h"

namespace shs::test {

// Every chi-square test in the suite rejects at alpha = 0.01 / kChiSquareTests (Bonferroni,
// engine/DESIGN.md section 6): 10 of the generators, 8 of stored lobes, 28 of samplers, 12 of the
// benchmarks' peers, 22 of the extremes, 25 of the bound proposal. Raise it when adding one.
inline constexpr int kChiSquareTests = 105;
inline constexpr double kChiSquareAlpha = 0.01 / kChiSquareTests;

// `run` must throw shs::Error of `code` whose message contains `says`.
template <typename Run>
void ExpectError(ErrorCode code, const std::string& says, Run&& run) {
  try {
    run();
    ADD_FAILURE() << "no error; expected one saying \"" << says << "\"";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

// A path in the temporary directory for this test and process alone: CTest runs the tests
// of a file, and other builds' tests, in parallel.
inline std::string TempPath(const std::string& name) {
  const auto* test = testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          ("shs_" + std::string(test ? test->name() : "none") + "_" + std::to_string(getpid()) +
           "_" + name))
      .string();
}

// Uniform directions over the domain from a fixed seed, plus the awkward ones: both poles,
// within 1e-8 of a pole, on (and just above) the rim, and |z| a rounding error above 1.
inline std::vector<Vector3d> TestDirections(Domain domain, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vector3d> w;
  const auto polar = [](double theta, double phi) {
    return Vector3d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                    std::cos(theta)};
  };
  const double half_pi = std::numbers::pi / 2;
  for (double theta : {0.0, 1e-8, 1e-4, half_pi - 1e-9, half_pi}) w.push_back(polar(theta, 0.7));
  if (domain == Domain::kSphere) {
    for (double theta : {std::numbers::pi, std::numbers::pi - 1e-8, 2.0}) {
      w.push_back(polar(theta, -2.1));
    }
  }
  w.push_back({0, 0, std::nextafter(1.0, 2.0)});
  while (static_cast<int>(w.size()) < count) {
    const double z = domain == Domain::kSphere ? 1 - 2 * u(rng) : 1 - u(rng);
    const double phi = 2 * std::numbers::pi * u(rng), s = std::sqrt(std::max(0.0, 1 - z * z));
    w.push_back({s * std::cos(phi), s * std::sin(phi), z});
  }
  return w;
}

// RMS value of band l over the domain, the scale all basis errors are measured against.
inline double BandScale(Domain domain, int l) {
  return std::sqrt((2 * l + 1) / DomainArea(domain));
}

// Structure-of-arrays copy in T.
template <typename T>
struct SoA {
  std::vector<T> x, y, z;
  explicit SoA(std::span<const Vector3d> w) {
    for (const Vector3d& v : w) {
      x.push_back(static_cast<T>(v.x));
      y.push_back(static_cast<T>(v.y));
      z.push_back(static_cast<T>(v.z));
    }
  }
  DirectionBatch<T> batch() const { return {x, y, z}; }
};

// The evaluators of shs/basis.h, so that one test can hold all of them to one standard.
enum class Evaluator {
  kReferenceDouble,
  kReferenceLongDouble,
  kScalarFloat,
  kScalarDouble,
  kBatchFloat,
  kBatchDouble,
};

const char* EvaluatorName(Evaluator evaluator);

// values[k * (degree+1)^2 + i] = Y_i(w_k), in double whatever the evaluator computed in.
std::vector<double> EvaluateBasis(Evaluator evaluator, Domain domain, int degree,
                                  std::span<const Vector3d> w);

}  // namespace shs::test
