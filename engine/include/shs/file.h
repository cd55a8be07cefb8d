// Files that appear whole or not at all: written under a temporary name in the target's
// directory, flushed to disk, then renamed over the target (rename is atomic on POSIX).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

#include "shs/export.h"

namespace shs {

class SHS_API AtomicFile {
 public:
  // Opens the temporary file; throws shs::Error (kIo) naming the path and the reason.
  explicit AtomicFile(std::string path);
  // Removes the temporary file unless Commit() succeeded.
  ~AtomicFile();

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const void* data, size_t size);
  // For formatted output; errors are caught at Commit().
  std::FILE* stream() { return file_; }
  // Flushes, fsyncs, closes and renames into place; throws kIo on any failure, leaving any
  // previous file under the path untouched.
  void Commit();

  const std::string& path() const { return path_; }

 private:
  std::string path_, temporary_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace shs
