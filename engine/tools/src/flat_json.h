// A reader for the small JSON files of the tools (profiles, proposal costs): one flat object of
// string and number values.
#pragma once

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "shs/error.h"

namespace shs {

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

  // The object's fields in order, each value read by field(key); a key given twice fails.
  template <typename Field>
  void ReadObject(Field&& field) {
    std::set<std::string> seen;
    Expect('{');
    if (!Take('}')) {
      do {
        const std::string key = String();
        Expect(':');
        if (!seen.insert(key).second) Fail("\"" + key + "\" appears twice");
        field(key);
      } while (Take(','));
      Expect('}');
    }
    End();
  }

 private:
  const std::string& text_;
  const std::string& source_;
  size_t at_ = 0;
};

// The whole of a file, or kIo naming it and `what` it is.
inline std::string ReadText(const std::string& file, const char* what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kIo,
                std::string("cannot read ") + what + " '" + file + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace shs
