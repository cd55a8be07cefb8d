// Errors thrown at the public API boundary of shs.
#pragma once

#include <stdexcept>
#include <string>

#include "shs/export.h"

namespace shs {

// What went wrong, for callers that branch on it; the message says where and with which value.
enum class ErrorCode {
  kInvalidArgument,  // a value outside its documented range (degree, size, NaN input, ...)
  kUnsupported,      // valid in principle but beyond what this build supports
  kIo,               // the operating system refused a read or a write
  kCorrupt,          // a file or buffer failed its own consistency checks
  kExhausted,        // a lobe's stored samples ran out under the `fail` policy
  kCancelled,        // the caller asked a long operation (a bake) to stop
  kInternal,         // a broken invariant inside shs: a bug, please report it
};

SHS_API const char* ErrorCodeName(ErrorCode code);

// Every public entry point validates its arguments and throws this, with a message that names
// the function and the offending value ("EvalBasis: degree 1200 exceeds the maximum 1000").
class SHS_API Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace shs
