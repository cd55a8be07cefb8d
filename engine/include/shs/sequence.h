// Baked sequence sets (engine/DESIGN.md section 3, Algorithm 1 corrected) and their file format.
//
// A lobe is a basis function and a sign, Y_i+ or Y_i-. Baking draws N candidates per lobe from
// the lobe's own candidate stream, accepts candidate j when r_j B < Y^s(w_j) with r_j from the
// lobe's own threshold stream and B the lobe's true bound, and keeps for every accepted
// candidate only the number of rejected ones before it: one byte 0..254, or 255 followed by
// a LEB128 varint of (gap - 255). Accepted candidates are i.i.d. with density Y^s / M. Every
// `checkpoint_interval` samples a checkpoint records where the stream stands (byte offset,
// candidate index, generator state), so a sampler can start anywhere at once.
//
// A set may also hold one more lobe, the zonal proposal kernel K(w . z) / int K of the
// kernel-mixture proposal (engine/DESIGN.md section 11, Proposal::kKernels in shs/density.h), baked
// the same way with uniform candidates on the sphere: a sampler draws it and rotates each sample to
// the centre it picked.
//
// The set is immutable: any number of threads read it without locks. In memory it is the file
// image itself (loaded sets are memory-mapped), so saving writes it out as it is.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"
#include "shs/lobe_id.h"
#include "shs/lobes.h"
#include "shs/rng.h"

namespace shs {

struct SHS_API BakeOptions {
  Domain domain = Domain::kSphere;
  int degree = 4;
  uint64_t candidates = uint64_t{1} << 20;  // per lobe
  uint64_t seed = 1;
  GeneratorKind generator = GeneratorKind::kCounter;
  std::vector<LobeId> lobes;  // empty: all lobes up to `degree`
  // Candidates of each of `lobes` (same length), for pools sized by where draws land (a
  // plan, shs/plan.h); empty: `candidates` for every lobe.
  std::vector<uint64_t> lobe_candidates;
  // Candidates of the zonal proposal kernel's lobe (0: none). Sphere only, degree <= 32. Its
  // acceptance is 1 / (n + 1)^2, n = ceil(degree / 2) (1/169 at degree 24), and every draw of
  // a kernel-mixture density comes from it: size it for all of them.
  uint64_t kernel_candidates = 0;
  int threads = 0;  // 0: as many as oneTBB offers
  uint32_t checkpoint_interval = 4096;
  // Called from worker threads with the fraction done; returning false cancels the bake,
  // which then throws shs::Error (kCancelled) and leaves nothing behind.
  std::function<bool(double)> progress;
};

enum class LobeKind : uint8_t {
  kBasis,   // Y_i^s, named by `id`
  kKernel,  // the zonal proposal kernel about +z; `id.index` is its root degree n
};

// What a stored lobe holds.
struct SHS_API StoredLobe {
  LobeId id;
  LobeKind kind = LobeKind::kBasis;
  double mass = 0, bound = 0;
  uint64_t candidates = 0;  // baked candidates
  uint64_t samples = 0;     // accepted ones
  uint64_t bytes = 0;       // their skip bytes, escapes included
};

// Where a replaying stream stands in a lobe: before sample `sample`, at skip byte `byte`,
// the next candidate being `candidate`; `state` is the xorshift candidate stream's state
// there (counter generators need none).
struct SHS_API LobeCursor {
  uint64_t byte = 0, candidate = 0, state = 0, sample = 0;
};

class SHS_API SequenceSet {
 public:
  // Bakes in parallel with oneTBB; the result is a pure function of the options other than
  // `threads` and `progress`: bit-identical for any thread count.
  static std::shared_ptr<const SequenceSet> Bake(const BakeOptions& options);

  // A bake split across processes (shs-mpi bake). Its jobs are the set's lobes in stored order
  // (the kernel's lobe last); BakeJobCandidates gives what each draws, to balance the split.
  // BakePart bakes jobs [first, first + count) into an opaque, checksummed byte string (on
  // options.threads, reporting options.progress for the part); JoinParts takes the parts of
  // one bake in job order, which must tile all jobs, and returns exactly the set Bake(options)
  // would. A damaged or foreign part throws shs::Error (kCorrupt).
  static std::vector<uint64_t> BakeJobCandidates(const BakeOptions& options);
  static std::vector<uint8_t> BakePart(const BakeOptions& options, size_t first, size_t count);
  static std::shared_ptr<const SequenceSet> JoinParts(const BakeOptions& options,
                                                      std::span<const std::vector<uint8_t>> parts);

  // Memory-maps and validates a .shseq file: header, sizes against the file size, checksum,
  // and a full decode of every lobe's skips against its counts and checkpoints. A damaged,
  // truncated, foreign or newer file throws shs::Error (kCorrupt / kUnsupported / kIo).
  static std::shared_ptr<const SequenceSet> Load(const std::string& path);
  // The same checks on a file image in memory.
  static std::shared_ptr<const SequenceSet> FromBytes(std::vector<uint8_t> bytes);

  // Writes to a temporary name in the same directory, flushes it to disk, then renames: a
  // crash never leaves a half-written file under `path`.
  void Save(const std::string& path) const;

  Domain domain() const;
  int degree() const;
  GeneratorKind generator() const;
  uint64_t seed() const;
  uint32_t checkpoint_interval() const;

  size_t lobe_count() const;
  StoredLobe lobe(size_t k) const;
  // Index of a lobe among the stored ones, or -1 if it was not baked.
  int Find(LobeId lobe) const;
  // Index of the proposal kernel's lobe, or -1 if the set has none.
  int FindKernel() const { return kernel_lobe_; }
  // The same by slot 2 i + sign (i < (degree+1)^2, unchecked), and the stored lobe's mass and
  // bound: what building a density reads for every coefficient.
  int FindSlot(size_t slot) const { return slot_to_lobe_[slot]; }
  double StoredMass(size_t k) const { return mass_[k]; }
  double StoredBound(size_t k) const { return bound_[k]; }

  // For replay: a lobe's skip bytes, and its k-th checkpoint (k < CheckpointCount).
  std::span<const uint8_t> SkipBytes(size_t k) const;
  uint64_t CheckpointCount(size_t k) const;
  LobeCursor Checkpoint(size_t k, uint64_t checkpoint) const;
  // The candidate and threshold generators' stream ids of lobe k.
  uint64_t CandidateStream(size_t k) const;

  // The file image.
  std::span<const uint8_t> bytes() const;
  // For a loaded (memory-mapped) set: gives its pages back to the system, mapping and file
  // cache alike; replay reads them back from the file as it needs them. How a process under
  // memory pressure, or a benchmark of an uncached file, drops them. No effect on a set
  // baked or built in memory.
  void ReleaseResident() const;

  // Bytes held in memory for replay (the whole image), and the stored sample count.
  uint64_t memory_bytes() const;
  uint64_t total_samples() const;

  ~SequenceSet();
  SequenceSet(const SequenceSet&) = delete;
  SequenceSet& operator=(const SequenceSet&) = delete;

 private:
  struct Storage;
  explicit SequenceSet(std::unique_ptr<Storage> storage);
  static std::shared_ptr<const SequenceSet> Validate(std::unique_ptr<Storage> storage,
                                                     const std::string& source);
  std::unique_ptr<Storage> storage_;
  std::vector<int> slot_to_lobe_;  // 2 i + sign -> stored index or -1
  int kernel_lobe_ = -1;
  std::vector<double> mass_, bound_;
};

// Reads one skip at `byte` (advancing it): the number of rejected candidates before the next
// accepted one. Returns false if the bytes end inside a varint.
inline bool ReadSkip(std::span<const uint8_t> bytes, uint64_t& byte, uint64_t& skip) {
  const uint8_t first = bytes[byte++];
  if (first != 255) {
    skip = first;
    return true;
  }
  uint64_t value = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (byte >= bytes.size()) return false;
    const uint8_t b = bytes[byte++];
    value |= static_cast<uint64_t>(b & 0x7F) << shift;
    if ((b & 0x80) == 0) {
      skip = 255 + value;
      return true;
    }
  }
  return false;
}

}  // namespace shs
