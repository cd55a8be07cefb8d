// Scene files: both forms round-trip, stream one vector at a time, and every kind of damage
// (flipped bytes, truncation, a foreign file, bad numbers, wrong counts) is refused by name.
#include "shs/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "shs/coefficients.h"
#include "shs/error.h"
#include "support.h"

namespace shs {
namespace {

std::vector<std::vector<double>> Vectors(int degree, int count) {
  std::vector<std::vector<double>> v;
  v.reserve(count);
  for (int k = 0; k < count; ++k) v.push_back(peers::RandomCoefficients(degree, 100 + k));
  v[0][1] = 1e-300;  // extremes survive both forms
  v[0][2] = -1.2345678901234567e300;
  return v;
}

void Write(const std::string& path, SceneFormat format, int degree,
           const std::vector<std::vector<double>>& vectors) {
  SceneWriter writer(path, Domain::kHemisphere, degree, format);
  for (const auto& v : vectors) writer.Add(v);
  writer.Commit();
}

std::string ErrorOf(const std::string& path) {
  try {
    SceneReader reader = SceneReader::Open(path);
    std::vector<double> v;
    while (reader.Next(v)) {
    }
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, RoundTripsInBothForms) {
  const auto vectors = Vectors(3, 7);
  for (SceneFormat format : {SceneFormat::kBinary, SceneFormat::kText}) {
    const std::string path = test::TempPath(format == SceneFormat::kBinary ? "rt.bin" : "rt.txt");
    Write(path, format, 3, vectors);
    SceneReader reader = SceneReader::Open(path);
    EXPECT_EQ(reader.domain(), Domain::kHemisphere);
    EXPECT_EQ(reader.degree(), 3);
    EXPECT_EQ(reader.count(), format == SceneFormat::kBinary ? 7 : -1);
    std::vector<double> v;
    for (const auto& expected : vectors) {
      ASSERT_TRUE(reader.Next(v));
      EXPECT_EQ(v, expected);  // bit for bit: %.17g text reads back exactly
    }
    EXPECT_FALSE(reader.Next(v));
    EXPECT_EQ(reader.count(), 7);
    std::remove(path.c_str());
  }
}

TEST(Scene, EveryFlippedByteIsRefused) {
  const std::string path = test::TempPath("flip.bin");
  Write(path, SceneFormat::kBinary, 2, Vectors(2, 3));
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> good((std::istreambuf_iterator<char>(in)), {});
  in.close();
  ASSERT_EQ(good.size(), 64u + 3 * (9 * 8 + 8));
  for (size_t byte = 0; byte < good.size(); ++byte) {
    if (byte >= 40 && byte < 64) continue;  // the header's zero padding carries nothing
    std::vector<char> bad = good;
    bad[byte] ^= 0x10;
    std::ofstream(path, std::ios::binary)
        .write(bad.data(), static_cast<std::streamsize>(bad.size()));
    EXPECT_NE(ErrorOf(path), "") << "byte " << byte;
  }
  std::ofstream(path, std::ios::binary)
      .write(good.data(), static_cast<std::streamsize>(good.size() - 1));
  EXPECT_NE(ErrorOf(path).find("bytes, but the header promises 3 vectors"), std::string::npos)
      << ErrorOf(path);
  std::remove(path.c_str());
}

// Found by fuzz_coefficients: a NUL inside a number ended it early ("1\0garbage" read as 1).
TEST(Coefficients, ANulInsideANumberIsRefused) {
  using namespace std::string_literals;
  EXPECT_THROW(ParseCoefficients("1\0garbage"s, "nul"), Error);
  EXPECT_EQ(ParseCoefficients("1 0.5, -2 3\n"s, "fine").size(), 4u);
}

TEST(Scene, BadTextIsRefusedByLine) {
  const std::string path = test::TempPath("bad.txt");
  const auto check = [&](const std::string& text, const std::string& message) {
    std::ofstream(path) << text;
    EXPECT_NE(ErrorOf(path).find(message), std::string::npos) << ErrorOf(path);
  };
  check("shs-scene sphere 1\n1 0 0 0\n1 0 nan 0\n", ":3: 'nan' is not a finite number");
  check("shs-scene sphere 1\n# comment\n\n1 0 0\n", ":4: 3 numbers is not");
  check("shs-scene sphere 1\n1 0 0 0 0 0 0 0 0\n", ":2: 9 coefficients, degree 1 needs 4");
  check("shs-scene cube 1\n", "unknown domain 'cube'");
  check("x,y,z\n0,0,1\n", "neither a binary scene nor a text one");
  EXPECT_NE(ErrorOf(test::TempPath("missing")).find("cannot open"), std::string::npos);
  std::remove(path.c_str());
}

TEST(Scene, WriterValidatesAndLeavesNothingUncommitted) {
  const std::string path = test::TempPath("uncommitted.bin");
  std::remove(path.c_str());
  {
    SceneWriter writer(path, Domain::kSphere, 1);
    EXPECT_THROW(writer.Add(std::vector<double>(5, 1.0)), Error);
    EXPECT_THROW(writer.Add(std::vector<double>{1, std::nan(""), 0, 0}), Error);
    writer.Add(std::vector<double>{1, 0, 0, 0});
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(SceneWriter("/nonexistent-dir/s.bin", Domain::kSphere, 1), Error);
}

}  // namespace
}  // namespace shs
