#include "shs/profile.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "shs/error.h"

namespace shs {
namespace {

// A reader for one flat JSON object of string and number values.
class FlatJson {
 public:
  FlatJson(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(ErrorCode::kInvalidArgument,
                source_ + ": " + what + " (at byte " + std::to_string(at_) + ")");
  }
  void Skip() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  bool Take(char c) {
    Skip();
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  void Expect(char c) {
    if (!Take(c)) Fail(std::string("expected '") + c + "'");
  }
  bool AtString() {
    Skip();
    return at_ < text_.size() && text_[at_] == '"';
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (at_ < text_.size() && text_[at_] != '"') {
      if (text_[at_] == '\\') {
        if (++at_ >= text_.size()) break;
        const char e = text_[at_];
        if (e != '"' && e != '\\' && e != '/') Fail("unsupported escape in a string");
      }
      out += text_[at_++];
    }
    Expect('"');
    return out;
  }
  double Number() {
    Skip();
    const char* begin = text_.c_str() + at_;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(value)) Fail("expected a finite number");
    at_ += static_cast<size_t>(end - begin);
    return value;
  }
  void End() {
    Skip();
    if (at_ != text_.size()) Fail("text after the object");
  }

 private:
  const std::string& text_;
  const std::string& source_;
  size_t at_ = 0;
};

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
  std::set<std::string> seen;
  json.Expect('{');
  if (!json.Take('}')) {
    do {
      const std::string key = json.String();
      json.Expect(':');
      if (!seen.insert(key).second) json.Fail("\"" + key + "\" appears twice");
      ReadField(json, key, p);
    } while (json.Take(','));
    json.Expect('}');
  }
  json.End();
  return p;
}

Profile LoadProfile(const std::string& name_or_path, const std::string& directory) {
  const bool path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".json");
  const std::string file = path ? name_or_path : directory + "/" + name_or_path + ".json";
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kIo, "cannot read profile '" + file + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  Profile p = ParseProfile(text.str(), file);
  p.name = name_or_path;
  return p;
}

}  // namespace shs
