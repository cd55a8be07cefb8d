#include "shs/profile.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "flat_json.h"
#include "shs/error.h"

namespace shs {
namespace {

template <typename E>
E Choice(FlatJson& json, const std::string& key, const std::string& value,
         std::initializer_list<E> options, const char* (*name)(E)) {
  for (E e : options) {
    if (value == name(e)) return e;
  }
  json.Fail("\"" + key + "\": unknown value \"" + value + "\"");
}

// generator, mode or exhaustion: a string naming one of the enum's values.
void ReadChoice(FlatJson& json, const std::string& key, Profile& p) {
  if (!json.AtString()) json.Fail("\"" + key + "\" takes a string");
  const std::string value = json.String();
  if (key == "generator") {
    p.generator = Choice(
        json, key, value,
        {GeneratorKind::kCounter, GeneratorKind::kXorshiftJump, GeneratorKind::kXorshiftStep},
        GeneratorKindName);
  } else if (key == "mode") {
    p.mode = Choice(json, key, value, {SampleMode::kMixture, SampleMode::kExact}, SampleModeName);
  } else {
    p.exhaustion =
        Choice(json, key, value, {Exhaustion::kWrap, Exhaustion::kExtend, Exhaustion::kFail},
               ExhaustionName);
  }
}

// The value of `key`, checked, into its field.
void ReadField(FlatJson& json, const std::string& key, Profile& p) {
  if (key == "description") {
    p.description = json.String();
  } else if (key == "candidates") {
    const double n = json.Number();
    if (n < 1 || n > 0x1p39 || n != std::floor(n)) {
      json.Fail("\"candidates\": " + std::to_string(n) + " is not an integer in [1, 2^39]");
    }
    p.candidates = static_cast<uint64_t>(n);
  } else if (key == "prune") {
    const double v = json.Number();
    if (!(v >= 0 && v < 1)) json.Fail("\"prune\": " + std::to_string(v) + " is outside [0, 1)");
    p.prune = v;
  } else if (key == "generator" || key == "mode" || key == "exhaustion") {
    ReadChoice(json, key, p);
  } else {
    json.Fail("unknown key \"" + key + "\"");
  }
}

}  // namespace

Profile ParseProfile(const std::string& text, const std::string& source) {
  FlatJson json(text, source);
  Profile p;
  json.ReadObject([&](const std::string& key) { ReadField(json, key, p); });
  return p;
}

Profile LoadProfile(const std::string& name_or_path, const std::string& directory) {
  const bool path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".json");
  const std::string file = path ? name_or_path : directory + "/" + name_or_path + ".json";
  Profile p = ParseProfile(ReadText(file, "profile"), file);
  p.name = name_or_path;
  return p;
}

}  // namespace shs
