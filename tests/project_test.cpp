// Projection of environment maps: analytic maps recover their coefficients, real maps agree
// with a brute-force projection, and bad images are refused by name.
#include "shs/project.h"

#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include "shs/error.h"
#include "support.h"

namespace shs {
namespace {

constexpr double kPi = std::numbers::pi;

// A map's values at pixel centres (in theta and phi).
template <class F>
std::vector<float> Map(int width, int height, F&& f) {
  std::vector<float> v(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double theta = kPi * (y + 0.5) / height, phi = 2 * kPi * (x + 0.5) / width;
      v[static_cast<size_t>(y) * width + x] = static_cast<float>(f(Vector3d{
          std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)}));
    }
  }
  return v;
}

TEST(Project, ConstantMapIsExact) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int height : {64, 63}) {  // 63: a row across the horizon
      const std::vector<float> one(static_cast<size_t>(2 * height) * height, 1.0f);
      const auto c = ProjectEquirect(domain, 4, 2 * height, height, one);
      EXPECT_NEAR(c[0], std::sqrt(DomainArea(domain)), 1e-12) << DomainName(domain);
      for (size_t i = 1; i < c.size(); ++i) EXPECT_NEAR(c[i], 0, 1e-12) << i;
      EXPECT_LT(ProjectionError(domain, 4, c, 2 * height, height, one), 1e-12);
    }
  }
}

// A single basis function, sampled at pixel centres, comes back as itself: the step
// approximation costs O(pixel^2).
TEST(Project, SingleBasisFunctionComesBack) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int i : {1, 3, 5, 8, 15, 24}) {
      const int degree = 4, width = 512, height = 256;
      const auto map = Map(width, height, [&](const Vector3d& w) {
        std::vector<double> y(25);
        EvalBasis<double>(domain, degree, w, y);
        return y[i];
      });
      const auto c = ProjectEquirect(domain, degree, width, height, map);
      for (size_t k = 0; k < c.size(); ++k) {
        EXPECT_NEAR(c[k], k == static_cast<size_t>(i) ? 1.0 : 0.0, 2e-4)
            << DomainName(domain) << " Y_" << i << " coefficient " << k;
      }
    }
  }
}

// max(0, z) has zonal coefficients 2 pi int_0^1 t P_l(t) dt sqrt((2l+1) / 4 pi): sqrt(pi) / 2
// (l = 0), sqrt(pi / 3) (l = 1), sqrt(5 pi) / 8 (l = 2), 0 (l = 3).
TEST(Project, ClampedCosineMatchesItsClosedForm) {
  const int width = 1024, height = 512;
  const auto map = Map(width, height, [](const Vector3d& w) { return std::max(0.0, w.z); });
  const auto c = ProjectEquirect(Domain::kSphere, 3, width, height, map);
  EXPECT_NEAR(c[0], std::sqrt(kPi) / 2, 1e-5);
  EXPECT_NEAR(c[2], std::sqrt(kPi / 3), 1e-5);
  EXPECT_NEAR(c[6], std::sqrt(5 * kPi) / 8, 1e-5);
  EXPECT_NEAR(c[12], 0, 1e-5);
  for (int i : {1, 3, 4, 5, 7, 8, 9, 10, 11, 13, 14, 15}) EXPECT_NEAR(c[i], 0, 1e-6) << i;
}

void WriteExr(const std::string& path, int width, int height, const std::vector<float>& v) {
  Imf::Array2D<Imf::Rgba> pixels(height, width);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float value = v[static_cast<size_t>(y) * width + x];
      pixels[y][x] = Imf::Rgba(value, 2 * value, 0.5f * value, 1);
    }
  }
  Imf::RgbaOutputFile file(path.c_str(), width, height, Imf::WRITE_RGBA);
  file.setFrameBuffer(&pixels[0][0], 1, static_cast<size_t>(width));
  file.writePixels(height);
}

TEST(Project, ReadsOpenExrChannels) {
  const int width = 256, height = 128;
  const auto map = Map(width, height, [](const Vector3d& w) { return 1 + 0.5 * w.x; });
  const std::string path = test::TempPath("map.exr");
  WriteExr(path, width, height, map);
  const Image image = LoadImage(path);
  ASSERT_EQ(image.width, width);
  ASSERT_EQ(image.height, height);
  const auto red =
      ProjectEquirect(Domain::kSphere, 2, width, height, ImageChannel(image, Channel::kRed));
  const auto lum =
      ProjectEquirect(Domain::kSphere, 2, width, height, ImageChannel(image, Channel::kLuminance));
  // Half floats: 1e-3 relative.
  EXPECT_NEAR(red[0], std::sqrt(4 * kPi), 4e-3);
  EXPECT_NEAR(red[3], 0.5 * std::sqrt(4 * kPi / 3), 4e-3);
  EXPECT_NEAR(lum[0], (0.2126 + 2 * 0.7152 + 0.5 * 0.0722) * red[0], 1e-3);
  std::remove(path.c_str());
}

// Debian's blender-data maps (CC0, 1024 x 512, DWAB): the projection agrees with a
// brute-force one (every pixel's centre value times its solid angle, summed in long double) to the
// midpoint rule's error, and reports its own error consistently. (Their L2 errors are large
// at low degree: a small hot sun holds most of the squared radiance.)
TEST(Project, BlenderMapsAgreeWithBruteForce) {
  const std::string dir = "/usr/share/blender/datafiles/studiolights/world";
  ASSERT_TRUE(std::filesystem::exists(dir + "/forest.exr"))
      << "install Debian's blender-data (the test command's .ci/build does)";
  for (const char* name : {"forest.exr", "sunset.exr", "interior.exr"}) {
    const Image image = LoadImage(dir + "/" + name);
    const std::vector<float> v = ImageChannel(image, Channel::kLuminance);
    const int degree = 6, n = BasisCount(degree);
    const auto c = ProjectEquirect(Domain::kSphere, degree, image.width, image.height, v);
    std::vector<long double> brute(n, 0);
    std::vector<double> y(n);
    for (int row = 0; row < image.height; ++row) {
      const long double t0 = kPi * row / image.height, t1 = kPi * (row + 1) / image.height;
      const long double omega = (std::cos(t0) - std::cos(t1)) * 2 * kPi / image.width;
      const long double theta = (t0 + t1) / 2;
      for (int x = 0; x < image.width; ++x) {
        const double phi = 2 * kPi * (x + 0.5) / image.width, t = static_cast<double>(theta);
        EvalBasis<double>(Domain::kSphere, degree,
                          {std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t)},
                          y);
        const long double value = v[static_cast<size_t>(row) * image.width + x] * omega;
        for (int i = 0; i < n; ++i) brute[i] += value * y[i];
      }
    }
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::fabs(static_cast<double>(brute[i])));
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(c[i], static_cast<double>(brute[i]), 2e-4 * scale)
          << name << " coefficient " << i;
    }
    const double error = ProjectionError(Domain::kSphere, degree, c, image.width, image.height, v);
    EXPECT_GT(error, 0);
    EXPECT_LT(error, 1);
  }
}

TEST(Project, ReadsRadianceHdr) {
  const int width = 64, height = 32;
  std::vector<float> rgb(3 * width * height);
  for (size_t k = 0; k < rgb.size(); ++k) rgb[k] = 0.25f + static_cast<float>(k % 7);
  const std::string path = test::TempPath("map.hdr");
  ASSERT_NE(stbi_write_hdr(path.c_str(), width, height, 3, rgb.data()), 0);
  const Image image = LoadImage(path);
  ASSERT_EQ(image.width, width);
  ASSERT_EQ(image.height, height);
  for (size_t k = 0; k < rgb.size(); ++k) ASSERT_NEAR(image.rgb[k], rgb[k], 0.01 * rgb[k]) << k;
  // Truncated: refused, not read as zeros.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  in.close();
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(LoadImage(path), Error);
  std::remove(path.c_str());
}

TEST(Project, BadImagesAreRefusedByName) {
  const std::string path = test::TempPath("bad.exr");
  const auto message = [&] {
    try {
      LoadImage(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::ofstream(path) << "P6\n2 2\n255\n";
  EXPECT_NE(message().find("not an OpenEXR or Radiance .hdr image"), std::string::npos)
      << message();
  std::ofstream(path, std::ios::binary) << "v/1\x01" << std::string(100, 'x');
  EXPECT_NE(message().find("image '" + path + "'"), std::string::npos) << message();
  std::ofstream(path, std::ios::binary) << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n";
  EXPECT_NE(message().find("image '" + path + "'"), std::string::npos) << message();
  // Headers claiming more pixels than any map has: refused before allocating.
  std::ofstream(path, std::ios::binary)
      << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1000000 +X 1000000\n";
  EXPECT_NE(message().find("at most 2^27 pixels"), std::string::npos) << message();
  std::ofstream(path, std::ios::binary) << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+X 2 -Y 2\n";
  EXPECT_NE(message().find("resolution line"), std::string::npos) << message();
  {
    Imf::Header header(65536, 65536);
    Imf::RgbaOutputFile file(path.c_str(), header, Imf::WRITE_RGB);
  }  // a header only: 2^32 pixels promised
  EXPECT_NE(message().find("at most 2^27 pixels"), std::string::npos) << message();
  // A real map cut short.
  std::ifstream in("/usr/share/blender/datafiles/studiolights/world/forest.exr", std::ios::binary);
  const std::string exr((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(path, std::ios::binary) << exr.substr(0, exr.size() * 2 / 3);
  EXPECT_NE(message().find("image '" + path + "'"), std::string::npos) << message();
  std::remove(path.c_str());
  EXPECT_NE(message().find("cannot open"), std::string::npos);
  std::vector<float> v(8, 1.0f);
  v[3] = std::nanf("");
  EXPECT_THROW(ProjectEquirect(Domain::kSphere, 2, 4, 2, v), Error);
  EXPECT_THROW(ProjectEquirect(Domain::kSphere, 2, 4, 3, v), Error);
}

}  // namespace
}  // namespace shs
