// libFuzzer target: ParseProfile on arbitrary text.
//
// Bad text must end in shs::Error; any other exception or a crash aborts, and so does a
// parsed profile holding a value outside the range its format documents (shs/profile.h).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "fuzz.h"
#include "shs/error.h"
#include "shs/profile.h"

namespace {

using shs::fuzz::Require;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    shs::Profile p;
    try {
      p = shs::ParseProfile(text, "fuzz");
    } catch (const shs::Error&) {
      return 0;  // the expected outcome for bad text
    }
    Require(p.name.empty(), "ParseProfile set a name (LoadProfile's job)");
    if (p.candidates) {
      Require(*p.candidates >= 1 && *p.candidates <= uint64_t{1} << 39,
              "candidates outside [1, 2^39]");
    }
    if (p.prune) {
      Require(std::isfinite(*p.prune) && *p.prune >= 0 && *p.prune < 1, "prune outside [0, 1)");
    }
    if (p.generator) {
      Require(*p.generator == shs::GeneratorKind::kCounter ||
                  *p.generator == shs::GeneratorKind::kXorshiftJump ||
                  *p.generator == shs::GeneratorKind::kXorshiftStep,
              "unknown generator");
    }
    if (p.mode) {
      Require(*p.mode == shs::SampleMode::kMixture || *p.mode == shs::SampleMode::kExact,
              "mode neither mixture nor exact");
    }
    if (p.exhaustion) {
      Require(*p.exhaustion == shs::Exhaustion::kWrap ||
                  *p.exhaustion == shs::Exhaustion::kExtend ||
                  *p.exhaustion == shs::Exhaustion::kFail,
              "unknown exhaustion policy");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_profile: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
