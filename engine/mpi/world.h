// What shs-mpi needs of MPI, in one place: the ranks, the few collectives the drivers use, a
// failure on any rank turned into the same error on all of them, and one output file that
// every rank writes into at its own offsets (MPI-IO) and that appears only when all succeeded.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace shs::mpi {

// A failure on some rank, as every rank sees it: the lowest failing rank's message.
class RankFailure : public std::runtime_error {
 public:
  RankFailure(int rank, const std::string& message, bool usage)
      : std::runtime_error(message), rank_(rank), usage_(usage) {}
  int rank() const { return rank_; }
  bool usage() const { return usage_; }  // a usage error (exit code 2)

 private:
  int rank_;
  bool usage_;
};

class World {
 public:
  World() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Runs `step` on every rank; if it threw on any, throws RankFailure on all (so that no rank
  // goes on into a collective that a failed one will never reach).
  void Agree(const std::function<void()>& step) const;

  // Element-wise over the ranks: values becomes the sum over lower ranks (rank 0: zeros);
  // returns nothing, `total` (same size) gets the sum over all ranks.
  void ExclusiveScan(std::span<uint64_t> values, std::span<uint64_t> total) const;
  uint64_t ExclusiveScan(uint64_t value, uint64_t* total) const;
  double Max(double value) const;
  // Every rank's bytes on rank 0, in rank order (other ranks: empty).
  std::vector<std::vector<uint8_t>> Gather(std::vector<uint8_t> mine) const;
  // `text` as rank `from` has it, on every rank.
  std::string Broadcast(std::string text, int from = 0) const;

 private:
  int rank_ = 0, size_ = 1;
};

// From here on, a SIGTERM or SIGINT (mpirun stopping the run because a rank died, or a user's
// Ctrl-C) deletes the unfinished output of a SharedFile and exits; rank 0 says so, in one line.
void InstallStopHandler(bool root);
void UninstallStopHandler();

// One output file written by all ranks: a temporary name next to `path` (rank 0's choice),
// opened by all; WriteAt, called by all ranks together, writes each rank's bytes at its offset;
// Commit syncs, closes and renames it to `path` once every rank has written; destroyed uncommitted,
// it is deleted.
class SharedFile {
 public:
  SharedFile(const World& world, const std::string& path);
  ~SharedFile();
  SharedFile(const SharedFile&) = delete;
  SharedFile& operator=(const SharedFile&) = delete;

  void WriteAt(uint64_t offset, std::span<const char> bytes);
  void Commit();
  const std::string& temporary() const { return temporary_; }

 private:
  const World& world_;
  std::string path_, temporary_;
  MPI_File file_ = MPI_FILE_NULL;
  bool committed_ = false;
};

}  // namespace shs::mpi
