// `shs sample`'s csv lines (cli::FormatSamples): what printf's %.9g writes, for any double the
// samples can hold, and the same bytes whether the lines are formatted on one thread or many.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sample_options.h"
#include "shs/rng.h"

namespace shs {
namespace {

std::string Printf(const std::vector<DirectionSample<double>>& samples) {
  std::string out;
  char line[128];
  for (const auto& s : samples) {
    const int n = std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g\n", s.x, s.y, s.z, s.pdf);
    out.append(line, static_cast<size_t>(n));
  }
  return out;
}

// "" where a == b, else their first differing lines (EXPECT_EQ would diff megabytes).
std::string FirstDifference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  size_t at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
  const size_t line = a.rfind('\n', at == 0 ? 0 : at - 1);
  const size_t from = line == std::string::npos ? 0 : line + 1;
  return "at byte " + std::to_string(at) + ": '" + a.substr(from, 64) + "' against '" +
         b.substr(from, 64) + "'";
}

// Doubles of every sign and binary exponent (denormals included), and the edges of %.9g:
// zeros, the switch to exponent form (1e-5, 1e9), and values that round up a digit.
std::vector<DirectionSample<double>> Values(size_t count) {
  std::vector<double> v = {0.0,          -0.0,    1.0,         -1.0,         0.1,           1e-5,
                           9.99999e-5,   1e9,     999999999.5, 9.9999999995, 0.99999999995, DBL_MIN,
                           DBL_TRUE_MIN, DBL_MAX, -DBL_MAX,    1e-310,       123456789.0};
  CounterRng rng(17, 0);
  while (v.size() < 4 * count) {
    const double mantissa = 1 + UnitDouble(rng.Next());
    const int exponent = static_cast<int>(rng.Next() % 2098) - 1074;
    v.push_back((rng.Next() & 1 ? -1 : 1) * std::ldexp(mantissa, exponent));
  }
  std::vector<DirectionSample<double>> samples(count);
  for (size_t i = 0; i < count; ++i)
    samples[i] = {v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]};
  return samples;
}

TEST(FormatSamples, CsvIsPrintfsPercentNineG) {
  const auto samples = Values(100000);
  std::string out;
  cli::FormatSamples("csv", samples, out);
  EXPECT_EQ(FirstDifference(out, Printf(samples)), "");
}

TEST(FormatSamples, CsvOnThreadsIsTheSameBytesAppended) {
  const auto samples = Values(50001);  // pieces of 8192 lines and a short last one
  const std::string expected = "header\n" + Printf(samples);
  for (const int threads : {1, 2, 3, 0}) {
    std::string out = "header\n";
    cli::FormatSamples("csv", samples, out, threads);
    EXPECT_EQ(FirstDifference(out, expected), "") << threads << " threads";
  }
}

}  // namespace
}  // namespace shs
