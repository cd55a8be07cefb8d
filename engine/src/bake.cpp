// SequenceSet::Bake: Algorithm 1 of the seed paper, corrected (engine/DESIGN.md section 3).
//
// Work is split into chunks of kChunk candidates of one lobe; a chunk's generators start at
// states jumped ahead to its first candidate, so chunks run in any order on any thread. Each
// chunk returns the indices of its accepted candidates; stitching them in order into skips
// and checkpoints makes the result independent of the thread count.
//
// The proposal kernel's lobe (BakeOptions::kernel_candidates) is one more job: the same
// candidates (z = 1 - 2u, phi = 2 pi v) accepted when r_j K(1) < K(z_j), K the zonal kernel of
// engine/src/proposal/kernel_grid.h evaluated in plain arithmetic, so its accepted candidates have
// density K(w . z) / int K.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "parallel.h"
#include "proposal/kernel_grid.h"
#include "replay/candidates.h"
#include "sequence_format.h"
#include "shs/error.h"
#include "shs/sequence.h"
#include "validate.h"

namespace shs {
namespace {

constexpr uint64_t kChunk = 1 << 16;                    // candidates per task
constexpr size_t kBatch = 1024;                         // candidates per kernel call
constexpr uint64_t kMaxCandidates = uint64_t{1} << 39;  // two outputs each in a 2^40 block

struct LobeJob {
  LobeId id;
  bool kernel = false;  // the proposal kernel's lobe
  detail::LobeTest test{nullptr, 0};
  double mass;
  uint64_t stream;
  uint64_t candidates;
  std::vector<std::vector<uint32_t>> accepted;  // per chunk, indices within the chunk
  std::vector<uint8_t> skips;
  std::vector<detail::CheckpointRecord> checkpoints;
  uint64_t samples = 0;
};

// The chunk's candidates in batches, tested as replay and extension regenerate them.
void BakeChunk(const BakeOptions& o, LobeJob& job, uint64_t chunk) {
  const uint64_t first = chunk * kChunk;
  const uint64_t count = std::min(kChunk, job.candidates - first);
  detail::CandidateSource source(o.generator, o.seed, job.stream, first);
  double u[kBatch], v[kBatch], r[kBatch];
  std::vector<uint32_t>& accepted = job.accepted[chunk];
  for (uint64_t begin = 0; begin < count; begin += kBatch) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(kBatch, count - begin));
    for (size_t k = 0; k < n; ++k) source.Next(u[k], v[k], r[k]);
    job.test.AcceptBatch(n, u, v, r, static_cast<uint32_t>(begin), accepted);
  }
}

void WriteSkip(std::vector<uint8_t>& out, uint64_t skip) {
  if (skip < 255) {
    out.push_back(static_cast<uint8_t>(skip));
    return;
  }
  out.push_back(255);
  uint64_t rest = skip - 255;
  do {
    const uint8_t low = rest & 0x7F;
    rest >>= 7;
    out.push_back(rest != 0 ? (low | 0x80) : low);
  } while (rest != 0);
}

// Skips and checkpoints from the chunks' accepted indices, in order.
void Stitch(const BakeOptions& o, LobeJob& job) {
  uint64_t next = 0;  // the first candidate not yet accounted for
  for (size_t chunk = 0; chunk < job.accepted.size(); ++chunk) {
    for (uint32_t local : job.accepted[chunk]) {
      const uint64_t candidate = chunk * kChunk + local;
      if (job.samples % o.checkpoint_interval == 0) {
        uint64_t state = 0;
        if (o.generator != GeneratorKind::kCounter) {
          Xorshift64Star g(o.seed, job.stream);
          g.Jump(2 * next);
          state = g.state();
        }
        job.checkpoints.push_back({job.skips.size(), next, state});
      }
      WriteSkip(job.skips, candidate - next);
      next = candidate + 1;
      ++job.samples;
    }
    std::vector<uint32_t>().swap(job.accepted[chunk]);
  }
}

template <typename Record>
void Put(std::vector<uint8_t>& image, uint64_t offset, const Record& record) {
  std::memcpy(image.data() + offset, &record, sizeof record);
}

std::vector<uint8_t> Assemble(const BakeOptions& o, const std::vector<LobeJob>& jobs) {
  detail::FileHeader h{};
  std::memcpy(h.magic, detail::kMagic, sizeof h.magic);
  // The lowest version that holds the set, so that older builds read sets without kernels.
  const bool kernel = !jobs.empty() && jobs.back().kernel;
  h.version = kernel ? detail::kKernelFormatVersion : 1;
  h.header_bytes = sizeof h;
  h.domain = static_cast<uint8_t>(o.domain);
  h.generator = static_cast<uint8_t>(o.generator);
  h.degree = o.degree;
  h.seed = o.seed;
  h.lobe_count = static_cast<uint32_t>(jobs.size());
  h.checkpoint_interval = o.checkpoint_interval;
  for (const LobeJob& job : jobs) {
    h.checkpoint_count += job.checkpoints.size();
    h.payload_bytes += job.skips.size();
  }
  h.lobe_offset = sizeof h;
  h.checkpoint_offset = detail::AlignUp(h.lobe_offset + jobs.size() * sizeof(detail::LobeRecord));
  h.payload_offset =
      detail::AlignUp(h.checkpoint_offset + h.checkpoint_count * sizeof(detail::CheckpointRecord));
  h.file_bytes = detail::AlignUp(h.payload_offset + h.payload_bytes) + 8;
  std::vector<uint8_t> image(h.file_bytes, 0);
  Put(image, 0, h);
  uint64_t checkpoint = 0, payload = 0;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const LobeJob& job = jobs[k];
    detail::LobeRecord r{};
    r.index = job.id.index;
    r.sign = static_cast<uint8_t>(job.id.sign);
    r.kind = job.kernel ? detail::kKernelLobe : detail::kBasisLobe;
    r.mass = job.mass;
    r.bound = job.test.bound();
    r.candidates = job.candidates;
    r.samples = job.samples;
    r.payload_begin = payload;
    r.payload_bytes = job.skips.size();
    r.first_checkpoint = checkpoint;
    Put(image, h.lobe_offset + k * sizeof r, r);
    for (const auto& c : job.checkpoints) {
      Put(image, h.checkpoint_offset + checkpoint++ * sizeof c, c);
    }
    std::copy(job.skips.begin(), job.skips.end(),
              image.begin() + static_cast<ptrdiff_t>(h.payload_offset + payload));
    payload += job.skips.size();
  }
  const uint64_t sum = detail::Checksum(std::span<const uint8_t>(image).first(image.size() - 8));
  std::memcpy(image.data() + image.size() - 8, &sum, 8);
  return image;
}

void CheckOptions(const BakeOptions& o) {
  constexpr const char* kWhere = "Bake";
  detail::CheckDegree(kWhere, o.degree, kMaxLobeDegree, "baking");
  const auto check_candidates = [&](uint64_t n, const std::string& what) {
    if (n == 0 || n > kMaxCandidates) {
      detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                   what + " " + std::to_string(n) + " is outside [1, 2^39]");
    }
  };
  if (o.lobe_candidates.empty()) check_candidates(o.candidates, "candidates per lobe");
  if (!o.lobe_candidates.empty() && o.lobe_candidates.size() != o.lobes.size()) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 std::to_string(o.lobe_candidates.size()) + " per-lobe candidate counts for " +
                     std::to_string(o.lobes.size()) + " lobes");
  }
  for (size_t k = 0; k < o.lobe_candidates.size(); ++k) {
    check_candidates(o.lobe_candidates[k], "candidates of lobe " + LobeName(o.lobes[k]));
  }
  if (o.kernel_candidates > 0) {
    check_candidates(o.kernel_candidates, "candidates of the proposal kernel");
    if (o.domain != Domain::kSphere) {
      detail::Fail(ErrorCode::kUnsupported, kWhere,
                   "the proposal kernel is for the sphere (hemisphere sets keep signed lobes)");
    }
    if (o.degree > detail::kMaxKernelDegree) {
      detail::Fail(ErrorCode::kUnsupported, kWhere,
                   "degree " + std::to_string(o.degree) + " exceeds the proposal kernel's " +
                       std::to_string(detail::kMaxKernelDegree));
    }
  }
  if (o.checkpoint_interval == 0) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "checkpoint interval 0");
  }
  if (o.threads < 0) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "thread count " + std::to_string(o.threads) + " is negative");
  }
  if (o.domain != Domain::kSphere && o.domain != Domain::kHemisphere) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown domain");
  }
  if (static_cast<int>(o.generator) > 2) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown generator kind");
  }
  for (const LobeId& lobe : o.lobes) {
    if (lobe.index < 0 || lobe.index >= BasisCount(o.degree) ||
        (lobe.index == 0 && lobe.sign == Sign::kNegative) || static_cast<int>(lobe.sign) > 1) {
      detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                   "lobe index " + std::to_string(lobe.index) + " is not a lobe of degree " +
                       std::to_string(o.degree));
    }
  }
}

int Slot(const LobeId& a) { return 2 * a.index + static_cast<int>(a.sign); }

// Lobes in slot order, each with its candidate count; a lobe listed twice must ask for the same
// count.
std::vector<std::pair<LobeId, uint64_t>> ListLobes(const BakeOptions& o) {
  std::vector<std::pair<LobeId, uint64_t>> lobes;
  if (o.lobes.empty()) {
    for (const LobeId& id : AllLobes(o.degree)) lobes.emplace_back(id, o.candidates);
  } else {
    for (size_t k = 0; k < o.lobes.size(); ++k) {
      lobes.emplace_back(o.lobes[k],
                         o.lobe_candidates.empty() ? o.candidates : o.lobe_candidates[k]);
    }
  }
  std::sort(lobes.begin(), lobes.end(),
            [&](const auto& a, const auto& b) { return Slot(a.first) < Slot(b.first); });
  for (size_t k = 1; k < lobes.size(); ++k) {
    if (lobes[k].first == lobes[k - 1].first && lobes[k].second != lobes[k - 1].second) {
      detail::Fail(ErrorCode::kInvalidArgument, "Bake",
                   "lobe " + LobeName(lobes[k].first) + " is listed with " +
                       std::to_string(lobes[k - 1].second) + " and " +
                       std::to_string(lobes[k].second) + " candidates");
    }
  }
  lobes.erase(std::unique(lobes.begin(), lobes.end()), lobes.end());
  return lobes;
}

// One job per lobe, and the kernel's lobe last (sequence_format.h) if asked for.
std::vector<LobeJob> MakeJobs(const BakeOptions& o, const detail::ZonalKernel* kernel) {
  const std::vector<std::pair<LobeId, uint64_t>> lobes = ListLobes(o);
  // All moments of the degree for a full set; a chosen few, one at a time.
  const bool all = lobes.size() == 2 * static_cast<size_t>(BasisCount(o.degree)) - 1;
  const std::vector<LobeMoments> moments =
      all ? GetLobeMoments(o.domain, o.degree) : std::vector<LobeMoments>();
  std::vector<LobeJob> jobs(lobes.size() + (kernel != nullptr ? 1 : 0));
  for (size_t k = 0; k < lobes.size(); ++k) {
    LobeJob& job = jobs[k];
    job.id = lobes[k].first;
    job.candidates = lobes[k].second;
    const int l = BasisDegree(job.id.index), m = BasisOrder(job.id.index);
    const LobeMoments lobe = all ? moments[job.id.index] : GetLobeMoments(o.domain, l, m);
    job.mass = lobe.Mass(job.id.sign);
    job.test = detail::LobeTest(o.domain == Domain::kHemisphere, l, m, job.id.sign,
                                lobe.Bound(job.id.sign));
    job.stream = 2 * static_cast<uint64_t>(Slot(job.id));
  }
  if (kernel != nullptr) {
    LobeJob& job = jobs.back();
    job.id = {kernel->root_degree(), Sign::kPositive};
    job.kernel = true;
    job.test = detail::LobeTest(kernel, kernel->Bound());
    job.candidates = o.kernel_candidates;
    job.mass = kernel->Mass();
    job.stream = detail::kKernelStream;
  }
  return jobs;
}

// Every job's chunks in parallel, each job stitched once its chunks are done. Returns false
// when the progress callback cancelled.
bool RunJobs(const BakeOptions& o, std::span<LobeJob> jobs) {
  for (LobeJob& job : jobs) job.accepted.resize((job.candidates + kChunk - 1) / kChunk);
  uint64_t chunks = 0;
  for (const LobeJob& job : jobs) chunks += job.accepted.size();
  std::atomic<bool> cancelled{false};
  std::atomic<uint64_t> done{0};
  std::mutex progress_mutex;
  const double total = static_cast<double>(chunks);
  detail::WithThreads(o.threads, [&] {
    detail::ParallelFor(size_t{0}, jobs.size(), [&](size_t k) {
      detail::ParallelFor(uint64_t{0}, uint64_t{jobs[k].accepted.size()}, [&](uint64_t c) {
        if (cancelled.load(std::memory_order_relaxed)) return;
        BakeChunk(o, jobs[k], c);
        const uint64_t finished = done.fetch_add(1) + 1;
        if (o.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          if (!o.progress(finished / total)) cancelled = true;
        }
      });
      if (!cancelled) Stitch(o, jobs[k]);
    });
  });
  return !cancelled;
}

// A part (SequenceSet::BakePart): kPartMagic, first job, job count, then per job its sample,
// checkpoint and skip-byte counts, its checkpoints and skips; the checksum last.
constexpr char kPartMagic[8] = {'S', 'H', 'S', 'P', 'A', 'R', 'T', '1'};

template <typename V>
void Append(std::vector<uint8_t>& out, const V& value) {
  const size_t at = out.size();
  out.resize(at + sizeof value);
  std::memcpy(out.data() + at, &value, sizeof value);
}

[[noreturn]] void CorruptPart(size_t index, const std::string& what) {
  detail::Fail(ErrorCode::kCorrupt, "JoinParts", "part " + std::to_string(index) + " " + what);
}

// Reads the fields of part `index` in order, refusing to read past its end.
class PartReader {
 public:
  PartReader(std::span<const uint8_t> bytes, size_t index) : bytes_(bytes), index_(index) {}

  template <typename V>
  V Read() {
    V value;
    Take(&value, sizeof value);
    return value;
  }
  void Take(void* to, uint64_t n) {
    if (n > bytes_.size() - at_) Corrupt("ends early");
    std::memcpy(to, bytes_.data() + at_, n);
    at_ += n;
  }
  [[noreturn]] void Corrupt(const std::string& what) const { CorruptPart(index_, what); }
  bool AtEnd() const { return at_ == bytes_.size(); }

 private:
  std::span<const uint8_t> bytes_;
  size_t index_;
  uint64_t at_ = 0;
};

// Part `index`'s jobs into `jobs`, which it must continue at `next`; returns the job after it.
size_t ReadPart(std::span<const uint8_t> bytes, size_t index, size_t next,
                std::vector<LobeJob>& jobs) {
  if (bytes.size() < sizeof kPartMagic + 8 ||
      std::memcmp(bytes.data(), kPartMagic, sizeof kPartMagic) != 0) {
    CorruptPart(index, "is not a bake part");
  }
  uint64_t sum;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (sum != detail::Checksum(bytes.first(bytes.size() - 8))) {
    CorruptPart(index, "fails its checksum");
  }
  // Between the magic and the checksum.
  PartReader body(bytes.subspan(sizeof kPartMagic, bytes.size() - sizeof kPartMagic - 8), index);
  const auto first = body.Read<uint64_t>(), count = body.Read<uint64_t>();
  if (first != next || count > jobs.size() - next) {
    body.Corrupt("holds jobs " + std::to_string(first) + " .. " + std::to_string(first + count) +
                 ", not the " + std::to_string(jobs.size()) + " jobs' next from " +
                 std::to_string(next));
  }
  for (size_t k = first; k < first + count; ++k) {
    LobeJob& job = jobs[k];
    job.samples = body.Read<uint64_t>();
    const auto checkpoints = body.Read<uint64_t>(), skips = body.Read<uint64_t>();
    if (checkpoints > bytes.size() / sizeof(detail::CheckpointRecord) || skips > bytes.size()) {
      body.Corrupt("has a job larger than itself");
    }
    job.checkpoints.resize(checkpoints);
    job.skips.resize(skips);
    body.Take(job.checkpoints.data(), checkpoints * sizeof(detail::CheckpointRecord));
    body.Take(job.skips.data(), skips);
  }
  if (!body.AtEnd()) body.Corrupt("has bytes after its last job");
  return first + count;
}

std::vector<LobeJob> CheckedJobs(const BakeOptions& o, std::optional<detail::ZonalKernel>& kernel) {
  CheckOptions(o);
  if (o.kernel_candidates > 0) kernel.emplace(detail::ProposalKernel(o.degree));
  return MakeJobs(o, kernel ? &*kernel : nullptr);
}

}  // namespace

std::shared_ptr<const SequenceSet> SequenceSet::Bake(const BakeOptions& o) {
  std::optional<detail::ZonalKernel> kernel;
  std::vector<LobeJob> jobs = CheckedJobs(o, kernel);
  if (!RunJobs(o, jobs)) throw Error(ErrorCode::kCancelled, "Bake: cancelled");
  return FromBytes(Assemble(o, jobs));
}

std::vector<uint64_t> SequenceSet::BakeJobCandidates(const BakeOptions& o) {
  std::optional<detail::ZonalKernel> kernel;
  std::vector<uint64_t> candidates;
  for (const LobeJob& job : CheckedJobs(o, kernel)) candidates.push_back(job.candidates);
  return candidates;
}

std::vector<uint8_t> SequenceSet::BakePart(const BakeOptions& o, size_t first, size_t count) {
  std::optional<detail::ZonalKernel> kernel;
  std::vector<LobeJob> jobs = CheckedJobs(o, kernel);
  if (first > jobs.size() || count > jobs.size() - first) {
    detail::Fail(ErrorCode::kInvalidArgument, "BakePart",
                 "jobs " + std::to_string(first) + " .. " + std::to_string(first + count) +
                     " exceed the bake's " + std::to_string(jobs.size()));
  }
  const std::span<LobeJob> mine = std::span(jobs).subspan(first, count);
  if (!RunJobs(o, mine)) throw Error(ErrorCode::kCancelled, "BakePart: cancelled");
  std::vector<uint8_t> out(kPartMagic, kPartMagic + sizeof kPartMagic);
  Append(out, uint64_t{first});
  Append(out, uint64_t{count});
  for (const LobeJob& job : mine) {
    Append(out, job.samples);
    Append(out, uint64_t{job.checkpoints.size()});
    Append(out, uint64_t{job.skips.size()});
    for (const auto& c : job.checkpoints) Append(out, c);
    const size_t at = out.size();
    out.resize(at + job.skips.size());
    std::copy(job.skips.begin(), job.skips.end(), out.begin() + static_cast<ptrdiff_t>(at));
  }
  Append(out, detail::Checksum(out));
  return out;
}

std::shared_ptr<const SequenceSet> SequenceSet::JoinParts(
    const BakeOptions& o, std::span<const std::vector<uint8_t>> parts) {
  std::optional<detail::ZonalKernel> kernel;
  std::vector<LobeJob> jobs = CheckedJobs(o, kernel);
  size_t next = 0;
  for (size_t p = 0; p < parts.size(); ++p) next = ReadPart(parts[p], p, next, jobs);
  if (next != jobs.size()) {
    detail::Fail(ErrorCode::kCorrupt, "JoinParts",
                 "the parts hold " + std::to_string(next) + " of the bake's " +
                     std::to_string(jobs.size()) + " jobs");
  }
  return FromBytes(Assemble(o, jobs));
}

}  // namespace shs
