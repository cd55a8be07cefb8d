#include "shs/file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "shs/error.h"

namespace shs {
namespace {

[[noreturn]] void FailIo(const std::string& what, const std::string& path, int error) {
  throw Error(ErrorCode::kIo, what + " '" + path + "': " + std::strerror(error));
}

std::string TemporaryName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + name + ".tmp-" + std::to_string(getpid()) + "-" +
         std::to_string(counter.fetch_add(1));
}

}  // namespace

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temporary_(TemporaryName(path_)) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) FailIo("cannot create a temporary file for", path_, errno);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) std::remove(temporary_.c_str());
}

void AtomicFile::Write(const void* data, size_t size) {
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) FailIo("cannot write", path_, errno);
}

void AtomicFile::Commit() {
  if (std::fflush(file_) != 0 || std::ferror(file_)) FailIo("cannot write", path_, errno);
  if (fsync(fileno(file_)) != 0) FailIo("cannot flush", path_, errno);
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0) FailIo("cannot close", path_, errno);
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
    FailIo("cannot rename onto", path_, errno);
  committed_ = true;
}

}  // namespace shs
