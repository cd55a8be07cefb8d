// libFuzzer target: ParseCoefficients on arbitrary text.
//
// Bad text must end in shs::Error; any other exception or a crash aborts, and so does a
// parsed vector that is not (L+1)^2 finite values or that does not read back the same when
// written out with 17 significant digits (the form SaveCoefficients writes).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz.h"
#include "shs/basis.h"
#include "shs/coefficients.h"
#include "shs/error.h"

namespace {

using shs::fuzz::Require;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    std::vector<double> coeffs;
    try {
      coeffs = shs::ParseCoefficients(text, "fuzz");
    } catch (const shs::Error&) {
      return 0;  // the expected outcome for bad text
    }
    const int degree = shs::CoefficientDegree(coeffs.size());
    Require(degree >= 0 && static_cast<size_t>(shs::BasisCount(degree)) == coeffs.size(),
            "the count is not (L+1)^2");
    for (double c : coeffs) Require(std::isfinite(c), "a coefficient is not finite");
    // Written out as SaveCoefficients does, the values read back exactly.
    std::string written;
    char buffer[32];
    for (double c : coeffs) {
      std::snprintf(buffer, sizeof buffer, "%.17g\n", c);
      written += buffer;
    }
    const std::vector<double> again = shs::ParseCoefficients(written, "written");
    Require(again == coeffs, "the values do not read back");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_coefficients: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
