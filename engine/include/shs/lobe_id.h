// Which lobe: a basis function's index and a sign, its name in messages, and the lobe
// selections a bake takes.
#pragma once

#include <string>
#include <vector>

#include "shs/export.h"
#include "shs/lobes.h"

namespace shs {

// Y_i^s: basis index i = l(l+1) + m and a sign.
struct SHS_API LobeId {
  int index = 0;
  Sign sign = Sign::kPositive;

  friend bool operator==(const LobeId&, const LobeId&) = default;
};

// "Y_2^-1+" style name, for messages.
SHS_API std::string LobeName(LobeId lobe);

// Every lobe of degree <= `degree` that exists (Y_0^0 has no negative lobe).
SHS_API std::vector<LobeId> AllLobes(int degree);

// Parses a lobe selection: "all", or comma-separated items, each a band "l", a band range
// "l1-l2", a basis function "l:m", or one of its lobes "l:m+" / "l:m-". Bands and functions
// bring both signs. Every item must lie within `degree`; duplicates are merged.
SHS_API std::vector<LobeId> ParseLobeSpec(const std::string& spec, int degree);

}  // namespace shs
