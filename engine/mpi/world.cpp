#include "world.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "command.h"
#include "shs/error.h"

namespace shs::mpi {
namespace {

// The temporary file to delete when mpirun stops this rank with a signal (a rank died or the run
// was cancelled): async-signal-safe unlink of a fixed buffer.
char stop_path[4096];
bool stop_root = false;

extern "C" void Stop(int signal) {
  if (stop_path[0] != '\0') unlink(stop_path);
  if (stop_root) {
    constexpr char kMessage[] =
        "shs: error: stopped by a signal (a rank failed or the run was cancelled); nothing was "
        "written\n";
    const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    (void)ignored;
  }
  _exit(128 + signal);
}

std::string MpiMessage(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  return std::string(text, static_cast<size_t>(length));
}

void CheckIo(int code, const std::string& what) {
  if (code != MPI_SUCCESS) throw Error(ErrorCode::kIo, what + ": " + MpiMessage(code));
}

}  // namespace

void InstallStopHandler(bool root) {
  stop_root = root;
  std::signal(SIGTERM, Stop);
  std::signal(SIGINT, Stop);
}

void UninstallStopHandler() {
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
}

void World::Agree(const std::function<void()>& step) const {
  std::string message;
  int kind = 0;  // 0 none, 1 an error, 2 a usage error
  try {
    step();
  } catch (const cli::UsageError& e) {
    message = e.what();
    kind = 2;
  } catch (const std::exception& e) {
    message = e.what();
    kind = 1;
  }
  const int mine = kind != 0 ? rank_ : size_;
  int lowest = size_;
  MPI_Allreduce(&mine, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (lowest == size_) return;
  MPI_Bcast(&kind, 1, MPI_INT, lowest, MPI_COMM_WORLD);
  throw RankFailure(lowest, Broadcast(message, lowest), kind == 2);
}

void World::ExclusiveScan(std::span<uint64_t> values, std::span<uint64_t> total) const {
  std::vector<uint64_t> below(values.size(), 0);
  const int n = static_cast<int>(values.size());
  MPI_Allreduce(values.data(), total.data(), n, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  MPI_Exscan(values.data(), below.data(), n, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  if (rank_ == 0) std::fill(below.begin(), below.end(), 0);  // Exscan leaves rank 0's undefined
  std::copy(below.begin(), below.end(), values.begin());
}

uint64_t World::ExclusiveScan(uint64_t value, uint64_t* total) const {
  uint64_t total_value = 0;
  ExclusiveScan({&value, 1}, {&total_value, 1});
  if (total != nullptr) *total = total_value;
  return value;
}

double World::Max(double value) const {
  double most = value;
  MPI_Allreduce(&value, &most, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return most;
}

std::vector<std::vector<uint8_t>> World::Gather(std::vector<uint8_t> mine) const {
  constexpr size_t kPiece = size_t{1} << 30;  // MPI counts are int
  std::vector<std::vector<uint8_t>> all;
  if (!root()) {
    uint64_t length = mine.size();
    MPI_Send(&length, 1, MPI_UINT64_T, 0, 0, MPI_COMM_WORLD);
    for (size_t done = 0; done < mine.size(); done += kPiece) {
      MPI_Send(mine.data() + done, static_cast<int>(std::min(kPiece, mine.size() - done)), MPI_BYTE,
               0, 1, MPI_COMM_WORLD);
    }
    return all;
  }
  all.resize(static_cast<size_t>(size_));
  all[0] = std::move(mine);
  for (int r = 1; r < size_; ++r) {
    uint64_t length = 0;
    MPI_Recv(&length, 1, MPI_UINT64_T, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    all[r].resize(length);
    for (size_t done = 0; done < length; done += kPiece) {
      MPI_Recv(all[r].data() + done, static_cast<int>(std::min<uint64_t>(kPiece, length - done)),
               MPI_BYTE, r, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
  }
  return all;
}

std::string World::Broadcast(std::string text, int from) const {
  uint64_t length = text.size();
  MPI_Bcast(&length, 1, MPI_UINT64_T, from, MPI_COMM_WORLD);
  text.resize(length);
  MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, from, MPI_COMM_WORLD);
  return text;
}

SharedFile::SharedFile(const World& world, const std::string& path) : world_(world), path_(path) {
  temporary_ = world.Broadcast(world.root() ? path + ".tmp-" + std::to_string(getpid()) : "");
  if (temporary_.size() >= sizeof stop_path) {
    throw Error(ErrorCode::kInvalidArgument, "output path '" + path + "' is too long");
  }
  std::memcpy(stop_path, temporary_.c_str(), temporary_.size() + 1);
  int code = MPI_File_open(MPI_COMM_WORLD, temporary_.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY,
                           MPI_INFO_NULL, &file_);
  world.Agree([&] { CheckIo(code, "cannot create '" + temporary_ + "'"); });
  code = MPI_File_set_size(file_, 0);
  try {
    world.Agree([&] { CheckIo(code, "cannot truncate '" + temporary_ + "'"); });
  } catch (...) {  // no destructor runs for a constructor that throws
    MPI_File_close(&file_);
    if (world.root()) std::remove(temporary_.c_str());
    throw;
  }
}

SharedFile::~SharedFile() {
  if (file_ != MPI_FILE_NULL) MPI_File_close(&file_);  // every rank unwinds here together
  if (!committed_ && world_.root()) std::remove(temporary_.c_str());
  stop_path[0] = '\0';
}

void SharedFile::WriteAt(uint64_t offset, std::span<const char> bytes) {
  // Collective, so that MPI-IO may order the ranks' writes: concurrent independent writes to one
  // file contend for it. One call per rank, so a round's bytes must fit an int.
  if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw Error(ErrorCode::kInternal, "a round of " + std::to_string(bytes.size()) + " bytes");
  }
  MPI_Status status;
  CheckIo(MPI_File_write_at_all(file_, static_cast<MPI_Offset>(offset), bytes.data(),
                                static_cast<int>(bytes.size()), MPI_BYTE, &status),
          "writing '" + temporary_ + "'");
}

void SharedFile::Commit() {
  int code = MPI_File_sync(file_);
  world_.Agree([&] { CheckIo(code, "flushing '" + temporary_ + "'"); });
  code = MPI_File_close(&file_);
  world_.Agree([&] { CheckIo(code, "closing '" + temporary_ + "'"); });
  world_.Agree([&] {
    if (world_.root() && std::rename(temporary_.c_str(), path_.c_str()) != 0) {
      throw Error(ErrorCode::kIo,
                  "cannot rename '" + temporary_ + "' to '" + path_ + "': " + std::strerror(errno));
    }
  });
  committed_ = true;
}

}  // namespace shs::mpi
