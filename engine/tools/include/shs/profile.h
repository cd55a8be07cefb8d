// Named points on the speed/accuracy trade (README, "The trade"): small JSON files in
// profiles/ that set the knobs of a bake and of sampling, so that a user picks "fast" or
// "exact" instead of five numbers. Every field is optional; options given explicitly win.
//
//   {
//     "description": "...",
//     "candidates": 65536,          // per lobe, for bake
//     "generator": "counter",       // counter | xorshift-jump | xorshift-step
//     "mode": "mixture",            // mixture | exact
//     "prune": 0.01,                // Density's pruning threshold, [0, 1)
//     "exhaustion": "wrap"          // wrap | extend | fail
//   }
//
// One flat object of these keys (no comments in the files), strings and numbers only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "shs/density.h"
#include "shs/export.h"
#include "shs/rng.h"
#include "shs/sampler.h"

namespace shs {

struct SHS_API Profile {
  std::string name, description;
  std::optional<uint64_t> candidates;
  std::optional<GeneratorKind> generator;
  std::optional<SampleMode> mode;
  std::optional<double> prune;
  std::optional<Exhaustion> exhaustion;
};

// Parses a profile's text; throws shs::Error (kInvalidArgument) naming `source` and the key or
// position of anything wrong: not one flat object, an unknown or repeated key, a bad value.
SHS_API Profile ParseProfile(const std::string& text, const std::string& source);

// A name ("fast") is looked up as NAME.json in `directory`; anything with a '/' or ending in
// .json is a path. Throws kIo naming the file when it cannot be read.
SHS_API Profile LoadProfile(const std::string& name_or_path, const std::string& directory);

}  // namespace shs
