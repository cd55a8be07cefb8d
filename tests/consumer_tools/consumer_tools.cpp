// Projects a constant map and a real OpenEXR one, parses a coefficient vector and computes a
// p-value through the installed shs::tools, and checks what comes back.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "shs/coefficients.h"
#include "shs/error.h"
#include "shs/image.h"
#include "shs/project.h"
#include "shs/stats.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  // A constant map of 1 projects to c_0 = sqrt(4 pi) and nothing else (shs/project.h).
  const std::vector<float> ones(8 * 4, 1.0f);
  const auto c = shs::ProjectEquirect(shs::Domain::kSphere, 1, 8, 4, ones);
  if (std::fabs(c[0] - std::sqrt(4 * std::numbers::pi)) > 1e-12) return 1;
  if (shs::CoefficientDegree(shs::ParseCoefficients("1, 0 0 0", "text").size()) != 1) return 1;
  if (shs::ChiSquarePValue(0, 3) != 1) return 1;
  try {
    const shs::Image map = shs::LoadImage(argv[1]);
    const auto luminance = shs::ImageChannel(map, shs::Channel::kLuminance);
    const auto projected =
        shs::ProjectEquirect(shs::Domain::kSphere, 2, map.width, map.height, luminance);
    std::printf("consumer_tools: %d x %d map, c_0 %.6g\n", map.width, map.height, projected[0]);
  } catch (const shs::Error& e) {
    std::fprintf(stderr, "consumer_tools: %s\n", e.what());
    return 1;
  }
  return 0;
}
