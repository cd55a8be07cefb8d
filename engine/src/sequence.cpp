#include "shs/sequence.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "proposal/kernel_grid.h"
#include "sequence_format.h"
#include "shs/error.h"
#include "shs/file.h"
#include "simd/skips.h"
#include "validate.h"

namespace shs {

using detail::CheckpointRecord;
using detail::FileHeader;
using detail::LobeRecord;

namespace {

// A record (or a word) copied out of the file image at `offset`, which may be unaligned.
template <typename Record>
Record ReadRecord(std::span<const uint8_t> bytes, uint64_t offset) {
  Record r;
  std::memcpy(&r, bytes.data() + offset, sizeof(Record));
  return r;
}

}  // namespace

// The file image: owned (baked, or handed over as bytes) or memory-mapped.
struct SequenceSet::Storage {
  std::vector<uint8_t> owned;
  void* map = nullptr;
  size_t map_bytes = 0;
  std::string path;  // of a mapped file
  std::span<const uint8_t> bytes;
  FileHeader header{};

  ~Storage() {
    if (map != nullptr) munmap(map, map_bytes);
  }

  template <typename Record>
  Record Read(uint64_t offset) const {
    return ReadRecord<Record>(bytes, offset);
  }
  LobeRecord Lobe(size_t k) const {
    return Read<LobeRecord>(header.lobe_offset + k * sizeof(LobeRecord));
  }
};

namespace detail {

uint64_t Checksum(std::span<const uint8_t> bytes) {
  uint64_t lanes[4] = {0x243F6A8885A308D3ull, 0x13198A2E03707344ull, 0xA4093822299F31D0ull,
                       0x082EFA98EC4E6C89ull};
  const size_t words = bytes.size() / 8;
  const auto word = [&](size_t w) {
    uint64_t v;
    std::memcpy(&v, bytes.data() + 8 * w, 8);
    return v;
  };
  // Word w goes to lane w mod 4. The four chains in registers, not in the array, so that they
  // overlap: indexed through memory they ran one after another (1.3 GB/s).
  uint64_t l0 = lanes[0], l1 = lanes[1], l2 = lanes[2], l3 = lanes[3];
  size_t w = 0;
  for (; w + 4 <= words; w += 4) {
    l0 = Mix64(l0 ^ word(w));
    l1 = Mix64(l1 ^ word(w + 1));
    l2 = Mix64(l2 ^ word(w + 2));
    l3 = Mix64(l3 ^ word(w + 3));
  }
  lanes[0] = l0;
  lanes[1] = l1;
  lanes[2] = l2;
  lanes[3] = l3;
  for (; w < words; ++w) lanes[w & 3] = Mix64(lanes[w & 3] ^ word(w));
  uint64_t tail = 0;
  std::memcpy(&tail, bytes.data() + 8 * words, bytes.size() - 8 * words);
  lanes[words & 3] = Mix64(lanes[words & 3] ^ tail);
  uint64_t h = Mix64(bytes.size());
  for (uint64_t lane : lanes) h = Mix64(h ^ lane);
  return h;
}

}  // namespace detail

std::string LobeName(LobeId lobe) {
  const int l = BasisDegree(lobe.index), m = BasisOrder(lobe.index);
  return "Y_" + std::to_string(l) + "^" + std::to_string(m) +
         (lobe.sign == Sign::kPositive ? "+" : "-");
}

std::vector<LobeId> AllLobes(int degree) {
  std::vector<LobeId> lobes;
  for (int i = 0; i < BasisCount(degree); ++i) {
    lobes.push_back({i, Sign::kPositive});
    if (i > 0) lobes.push_back({i, Sign::kNegative});
  }
  return lobes;
}

namespace {

constexpr const char* kParseWhere = "ParseLobeSpec";

// The lobes chosen so far, as (index, sign) pairs (sign 0: +, 1: -), in the result's order.
using LobeSlots = std::set<std::pair<int, int>>;

// Adds the lobes of Y_l^m: both signs (sign -1) or one; Y_0^0 has only its positive one.
void AddFunction(int l, int m, int sign, LobeSlots& chosen) {
  const int i = BasisIndex(l, m);
  for (int s = 0; s < 2; ++s) {
    if ((sign == -1 || sign == s) && !(i == 0 && s == 1)) chosen.insert({i, s});
  }
}

// A band or order of `item`, in decimal; out of int's range is out of every degree's: refused,
// not truncated.
int ParseLobeNumber(const std::string& item, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < -kMaxLobeDegree ||
      value > kMaxLobeDegree) {
    detail::Fail(ErrorCode::kInvalidArgument, kParseWhere, "'" + item + "' is not a lobe item");
  }
  return static_cast<int>(value);
}

// Refuses a band l of `item` outside [0, degree].
void CheckBand(int l, int degree, const std::string& item) {
  if (l < 0 || l > degree) {
    detail::Fail(ErrorCode::kInvalidArgument, kParseWhere,
                 "band " + std::to_string(l) + " in '" + item + "' is outside [0, " +
                     std::to_string(degree) + "]");
  }
}

// A function item "l:m", or one of its lobes, "l:m+" or "l:m-" (`colon` is the ':').
void AddFunctionItem(const std::string& item, size_t colon, int degree, LobeSlots& chosen) {
  int sign = -1;
  std::string m_text = item.substr(colon + 1);
  if (!m_text.empty() && (m_text.back() == '+' || m_text.back() == '-') && m_text.size() > 1) {
    sign = m_text.back() == '+' ? 0 : 1;
    m_text.pop_back();
  }
  const int l = ParseLobeNumber(item, item.substr(0, colon)), m = ParseLobeNumber(item, m_text);
  CheckBand(l, degree, item);
  if (m < -l || m > l) {
    detail::Fail(ErrorCode::kInvalidArgument, kParseWhere,
                 "order " + std::to_string(m) + " in '" + item + "' is outside [-l, l]");
  }
  if (l == 0 && sign == 1) {
    detail::Fail(ErrorCode::kInvalidArgument, kParseWhere, "Y_0^0 has no negative lobe");
  }
  AddFunction(l, m, sign, chosen);
}

// A band item "l", or a range of bands "lo-hi": every lobe of those bands.
void AddBandItem(const std::string& item, int degree, LobeSlots& chosen) {
  const size_t dash = item.find('-', 1);
  const int lo = ParseLobeNumber(item, item.substr(0, dash));
  const int hi = dash == std::string::npos ? lo : ParseLobeNumber(item, item.substr(dash + 1));
  CheckBand(lo, degree, item);
  CheckBand(hi, degree, item);
  for (int l = lo; l <= hi; ++l) {
    for (int m = -l; m <= l; ++m) AddFunction(l, m, -1, chosen);
  }
}

}  // namespace

std::vector<LobeId> ParseLobeSpec(const std::string& spec, int degree) {
  if (spec == "all") return AllLobes(degree);
  LobeSlots chosen;
  // Comma-separated items, each a function (with a colon) or bands.
  size_t start = 0;
  while (start <= spec.size()) {
    const size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, comma - start);
    start = comma + 1;
    const size_t colon = item.find(':');
    if (colon != std::string::npos) {
      AddFunctionItem(item, colon, degree, chosen);
    } else {
      AddBandItem(item, degree, chosen);
    }
    if (comma == spec.size()) break;
  }
  std::vector<LobeId> lobes;
  lobes.reserve(chosen.size());
  for (const auto& [i, s] : chosen) lobes.push_back({i, static_cast<Sign>(s)});
  return lobes;
}

SequenceSet::SequenceSet(std::unique_ptr<Storage> storage) : storage_(std::move(storage)) {}
SequenceSet::~SequenceSet() = default;

namespace {

[[noreturn]] void Corrupt(const std::string& source, const std::string& what) {
  throw Error(ErrorCode::kCorrupt, source + ": " + what);
}

bool RangeFits(uint64_t offset, uint64_t count, uint64_t size, uint64_t limit) {
  return offset <= limit && count <= (limit - offset) / size;
}

// The header, once the file's magic, version, size and checksum are right, its fields in
// range and its sections inside the file.
FileHeader CheckedHeader(std::span<const uint8_t> bytes, const std::string& source) {
  const uint64_t size = bytes.size();
  if (size >= sizeof detail::kMagic &&
      std::memcmp(bytes.data(), detail::kMagic, sizeof detail::kMagic) != 0) {
    Corrupt(source, "not a shs sequence file (bad magic)");
  }
  if (size < sizeof(FileHeader) + 8) {
    Corrupt(source, "truncated: " + std::to_string(size) + " bytes, a header alone needs " +
                        std::to_string(sizeof(FileHeader) + 8));
  }
  const auto h = ReadRecord<FileHeader>(bytes, 0);
  if (std::memcmp(h.magic, detail::kMagic, sizeof h.magic) != 0) {
    Corrupt(source, "not a shs sequence file (bad magic)");
  }
  if (h.version > detail::kFormatVersion) {
    throw Error(ErrorCode::kUnsupported, source + ": file version " + std::to_string(h.version) +
                                             " is newer than this build reads (" +
                                             std::to_string(detail::kFormatVersion) + ")");
  }
  if (h.version == 0 || h.header_bytes != sizeof(FileHeader)) Corrupt(source, "bad header");
  if (h.file_bytes != size) {
    Corrupt(source, "truncated or extended: the header says " + std::to_string(h.file_bytes) +
                        " bytes, there are " + std::to_string(size));
  }
  const auto stored = ReadRecord<uint64_t>(bytes, size - 8);
  if (detail::Checksum(bytes.first(size - 8)) != stored) {
    Corrupt(source, "checksum mismatch: the file is damaged");
  }
  // Past the checksum the content is what the writer wrote; the checks below guard against
  // writers with bugs, and let nothing out of range be read.
  const uint64_t body = size - 8;
  if (h.domain > 1 || h.generator > 2 || h.degree < 0 || h.degree > kMaxLobeDegree ||
      h.checkpoint_interval == 0 || h.lobe_count > 2u * BasisCount(h.degree)) {
    Corrupt(source, "header fields out of range");
  }
  if (!RangeFits(h.lobe_offset, h.lobe_count, sizeof(LobeRecord), body) ||
      !RangeFits(h.checkpoint_offset, h.checkpoint_count, sizeof(CheckpointRecord), body) ||
      !RangeFits(h.payload_offset, h.payload_bytes, 1, body)) {
    Corrupt(source, "sections extend past the end of the file");
  }
  return h;
}

// Refuses a lobe record of a kind the file's version lacks, or whose mass or bound is not a
// positive number. `where` is "<source>: lobe k", as in every check of a record.
void CheckLobeKindAndMass(const LobeRecord& r, const FileHeader& h, const std::string& where) {
  if (r.kind > detail::kKernelLobe ||
      (r.kind != detail::kBasisLobe && h.version < detail::kKernelFormatVersion)) {
    Corrupt(where, "unknown lobe kind " + std::to_string(r.kind));
  }
  if (!(r.mass > 0) || !(r.bound > 0) || !std::isfinite(r.mass) || !std::isfinite(r.bound)) {
    Corrupt(where, "mass or bound is not a positive number");
  }
}

// Record k of a kernel lobe: the proposal kernel of the set's degree, once, last, and with its
// own mass and bound.
void CheckKernelLobe(const LobeRecord& r, const FileHeader& h, size_t k, bool kernel_seen,
                     const std::string& where) {
  if (kernel_seen || k + 1 != h.lobe_count) {
    Corrupt(where, "a second kernel lobe, or not the last record");
  }
  if (h.domain != static_cast<uint8_t>(Domain::kSphere) || h.degree > detail::kMaxKernelDegree ||
      r.sign != 0 || r.index != detail::KernelRootDegree(h.degree)) {
    Corrupt(where, "not the proposal kernel of a sphere set of degree " + std::to_string(h.degree));
  }
  const detail::ZonalKernel kernel = detail::ProposalKernel(h.degree);
  if (!(std::fabs(r.mass - kernel.Mass()) <= 1e-9 * kernel.Mass()) ||
      !(std::fabs(r.bound - kernel.Bound()) <= 1e-9 * kernel.Bound())) {
    Corrupt(where, "mass or bound is not that of the proposal kernel");
  }
}

// Record k of a basis lobe: a lobe of the set's degree, stored once (entered in slot_to_lobe,
// 2 i + sign -> k), with the lobe's own mass and bound (from `all`, every lobe's moments, or
// computed for this lobe where `all` is empty).
void CheckBasisLobe(const LobeRecord& r, const FileHeader& h, size_t k,
                    const std::vector<LobeMoments>& all, std::vector<int>& slot_to_lobe,
                    const std::string& where) {
  if (r.index < 0 || r.index >= BasisCount(h.degree) || r.sign > 1 ||
      (r.index == 0 && r.sign == 1)) {
    Corrupt(where, "no such lobe");
  }
  int& slot = slot_to_lobe[2 * static_cast<size_t>(r.index) + r.sign];
  if (slot != -1) Corrupt(where, "stored twice");
  slot = static_cast<int>(k);
  // They must be the lobe's own: a wrong bound breaks exactness, a huge one makes every
  // candidate a rejection (extension would spin), a tiny one makes pdfs overflow.
  const LobeMoments truth = all.empty() ? GetLobeMoments(static_cast<Domain>(h.domain),
                                                         BasisDegree(r.index), BasisOrder(r.index))
                                        : all[static_cast<size_t>(r.index)];
  const Sign sign = r.sign == 0 ? Sign::kPositive : Sign::kNegative;
  if (!(std::fabs(r.mass - truth.Mass(sign)) <= 1e-9 * truth.Mass(sign)) ||
      !(std::fabs(r.bound - truth.Bound(sign)) <= 1e-9 * truth.Bound(sign))) {
    Corrupt(where, "mass or bound is not that of " + LobeName({r.index, sign}));
  }
}

// Refuses checkpoint `index` of a lobe unless it records where decoding stands at its sample:
// the skip byte, the candidate, and the xorshift generator's state there (0 for counters).
void CheckCheckpoint(std::span<const uint8_t> bytes, const FileHeader& h, const LobeRecord& r,
                     uint64_t index, uint64_t byte, uint64_t candidate, const std::string& where) {
  const auto c = ReadRecord<CheckpointRecord>(
      bytes, h.checkpoint_offset + (r.first_checkpoint + index) * sizeof(CheckpointRecord));
  uint64_t state = 0;
  if (h.generator != static_cast<uint8_t>(GeneratorKind::kCounter)) {
    Xorshift64Star g(h.seed, detail::LobeStream(r));
    g.Jump(2 * candidate);
    state = g.state();
  }
  if (c.byte != byte || c.candidate != candidate || c.state != state) {
    Corrupt(where, "checkpoint " + std::to_string(index) + " does not match its skips");
  }
}

// Decodes skips from `byte` until `sample` reaches `until`, adding each skip + 1 to
// `candidate`: runs of plain bytes a vector at a time (simd::SkipRun), escapes one by one. The
// candidate count only grows, so a run ending within `candidates` kept every skip within it.
void SkipsTo(std::span<const uint8_t> skips, uint64_t candidates, uint64_t until, uint64_t& sample,
             uint64_t& byte, uint64_t& candidate, const std::string& where) {
  while (sample < until) {
    uint64_t sum = 0;
    const size_t run =
        simd::SkipRun(skips.data() + byte, std::min(until - sample, skips.size() - byte), &sum);
    byte += run;
    sample += run;
    candidate += sum + run;
    if (candidate > candidates) Corrupt(where, "skips pass the baked candidate count");
    if (sample == until) return;
    uint64_t skip;  // the run stopped at an escape, or where the bytes end
    if (byte >= skips.size() || !ReadSkip(skips, byte, skip)) {
      Corrupt(where, "skips end before sample " + std::to_string(sample));
    }
    if (skip >= candidates - candidate) Corrupt(where, "skips pass the baked candidate count");
    candidate += skip + 1;
    ++sample;
  }
}

// A lobe's skips inside the payload and its checkpoints next in line (after the
// `checkpoints_seen` of the lobes before it); then every skip decoded, so that counts, byte
// length and checkpoints all agree. Returns the checkpoints seen with this lobe's.
uint64_t CheckSkips(std::span<const uint8_t> bytes, const FileHeader& h, const LobeRecord& r,
                    uint64_t checkpoints_seen, const std::string& where) {
  if (!RangeFits(r.payload_begin, r.payload_bytes, 1, h.payload_bytes)) {
    Corrupt(where, "skip bytes outside the payload");
  }
  const uint64_t interval = h.checkpoint_interval;
  const uint64_t expected = r.samples == 0 ? 0 : (r.samples - 1) / interval + 1;
  if (r.first_checkpoint != checkpoints_seen ||
      !RangeFits(r.first_checkpoint, expected, 1, h.checkpoint_count)) {
    Corrupt(where, "checkpoints out of place");
  }
  const std::span<const uint8_t> skips =
      bytes.subspan(h.payload_offset + r.payload_begin, r.payload_bytes);
  uint64_t byte = 0, candidate = 0;
  for (uint64_t sample = 0; sample < r.samples;) {
    CheckCheckpoint(bytes, h, r, sample / interval, byte, candidate, where);
    const uint64_t next = std::min(r.samples, sample + interval);
    SkipsTo(skips, r.candidates, next, sample, byte, candidate, where);
  }
  if (byte != skips.size()) Corrupt(where, "stray bytes after the last skip");
  return checkpoints_seen + expected;
}

}  // namespace

std::shared_ptr<const SequenceSet> SequenceSet::Validate(std::unique_ptr<Storage> storage,
                                                         const std::string& source) {
  const std::span<const uint8_t> bytes = storage->bytes;
  const FileHeader h = CheckedHeader(bytes, source);
  storage->header = h;
  auto set = std::shared_ptr<SequenceSet>(new SequenceSet(std::move(storage)));
  const Storage& s = *set->storage_;
  set->slot_to_lobe_.assign(2 * static_cast<size_t>(BasisCount(h.degree)), -1);
  uint64_t checkpoints_seen = 0;
  // The true moments, all at once (in parallel) for a full set, else lobe by lobe.
  const std::vector<LobeMoments> all =
      h.lobe_count >= 2 * static_cast<uint64_t>(BasisCount(h.degree)) - 1
          ? GetLobeMoments(static_cast<Domain>(h.domain), h.degree)
          : std::vector<LobeMoments>();
  for (size_t k = 0; k < h.lobe_count; ++k) {
    const LobeRecord r = s.Lobe(k);
    const std::string where = source + ": lobe " + std::to_string(k);
    CheckLobeKindAndMass(r, h, where);
    set->mass_.push_back(r.mass);
    set->bound_.push_back(r.bound);
    if (r.kind == detail::kKernelLobe) {
      CheckKernelLobe(r, h, k, set->kernel_lobe_ != -1, where);
      set->kernel_lobe_ = static_cast<int>(k);
    } else {
      CheckBasisLobe(r, h, k, all, set->slot_to_lobe_, where);
    }
    checkpoints_seen = CheckSkips(bytes, h, r, checkpoints_seen, where);
  }
  if (checkpoints_seen != h.checkpoint_count) Corrupt(source, "stray checkpoints");
  return set;
}

std::shared_ptr<const SequenceSet> SequenceSet::FromBytes(std::vector<uint8_t> bytes) {
  auto storage = std::make_unique<Storage>();
  storage->owned = std::move(bytes);
  storage->bytes = storage->owned;
  return Validate(std::move(storage), "sequence bytes");
}

std::shared_ptr<const SequenceSet> SequenceSet::Load(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw Error(ErrorCode::kIo, "cannot open '" + path + "': " + std::strerror(errno));
  }
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    throw Error(ErrorCode::kIo, "'" + path + "' is not a regular file");
  }
  auto storage = std::make_unique<Storage>();
  const size_t size = static_cast<size_t>(st.st_size);
  if (size > 0) {
    void* map = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map == MAP_FAILED) {
      const int error = errno;
      close(fd);
      throw Error(ErrorCode::kIo, "cannot map '" + path + "': " + std::strerror(error));
    }
    storage->map = map;
    storage->map_bytes = size;
    storage->path = path;
    storage->bytes = {static_cast<const uint8_t*>(map), size};
    // Validation reads the file front to back: read ahead aggressively and let the kernel
    // drop pages behind. Replay then reads each lobe forward, which the default read-ahead
    // on faults serves.
    madvise(map, size, MADV_SEQUENTIAL);
  }
  close(fd);
  auto set = Validate(std::move(storage), path);
  if (set->storage_->map != nullptr) madvise(set->storage_->map, size, MADV_NORMAL);
  return set;
}

void SequenceSet::ReleaseResident() const {
  if (storage_->map == nullptr) return;
  // A private read-only mapping holds no changes, so dropping its pages loses nothing; the
  // file's cached pages go too, so the next touch reads the disk.
  madvise(storage_->map, storage_->map_bytes, MADV_DONTNEED);
  const int fd = open(storage_->path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    close(fd);
  }
}

void SequenceSet::Save(const std::string& path) const {
  AtomicFile file(path);
  file.Write(storage_->bytes.data(), storage_->bytes.size());
  file.Commit();
}

Domain SequenceSet::domain() const { return static_cast<Domain>(storage_->header.domain); }
int SequenceSet::degree() const { return storage_->header.degree; }
GeneratorKind SequenceSet::generator() const {
  return static_cast<GeneratorKind>(storage_->header.generator);
}
uint64_t SequenceSet::seed() const { return storage_->header.seed; }
uint32_t SequenceSet::checkpoint_interval() const { return storage_->header.checkpoint_interval; }
size_t SequenceSet::lobe_count() const { return storage_->header.lobe_count; }

StoredLobe SequenceSet::lobe(size_t k) const {
  const LobeRecord r = storage_->Lobe(k);
  return {{r.index, static_cast<Sign>(r.sign)},
          r.kind == detail::kKernelLobe ? LobeKind::kKernel : LobeKind::kBasis,
          r.mass,
          r.bound,
          r.candidates,
          r.samples,
          r.payload_bytes};
}

int SequenceSet::Find(LobeId lobe) const {
  const size_t slot = 2 * static_cast<size_t>(lobe.index) + static_cast<size_t>(lobe.sign);
  return lobe.index >= 0 && slot < slot_to_lobe_.size() ? slot_to_lobe_[slot] : -1;
}

std::span<const uint8_t> SequenceSet::SkipBytes(size_t k) const {
  const LobeRecord r = storage_->Lobe(k);
  return storage_->bytes.subspan(storage_->header.payload_offset + r.payload_begin,
                                 r.payload_bytes);
}

uint64_t SequenceSet::CheckpointCount(size_t k) const {
  const LobeRecord r = storage_->Lobe(k);
  const uint64_t interval = storage_->header.checkpoint_interval;
  return r.samples == 0 ? 0 : (r.samples - 1) / interval + 1;
}

LobeCursor SequenceSet::Checkpoint(size_t k, uint64_t checkpoint) const {
  const LobeRecord r = storage_->Lobe(k);
  const auto c = storage_->Read<CheckpointRecord>(storage_->header.checkpoint_offset +
                                                  (r.first_checkpoint + checkpoint) *
                                                      sizeof(CheckpointRecord));
  return {c.byte, c.candidate, c.state, checkpoint * storage_->header.checkpoint_interval};
}

uint64_t SequenceSet::CandidateStream(size_t k) const {
  return detail::LobeStream(storage_->Lobe(k));
}

std::span<const uint8_t> SequenceSet::bytes() const { return storage_->bytes; }
uint64_t SequenceSet::memory_bytes() const { return storage_->bytes.size(); }

uint64_t SequenceSet::total_samples() const {
  uint64_t total = 0;
  for (size_t k = 0; k < lobe_count(); ++k) total += storage_->Lobe(k).samples;
  return total;
}

}  // namespace shs
