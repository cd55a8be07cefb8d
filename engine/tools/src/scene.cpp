#include "shs/scene.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sequence_format.h"
#include "shs/coefficients.h"
#include "shs/error.h"
#include "shs/file.h"
#include "validate.h"

namespace shs {
namespace {

constexpr char kSceneMagic[8] = {'S', 'H', 'S', 'S', 'C', 'E', 'N', 'E'};
constexpr uint32_t kSceneVersion = 1;
constexpr size_t kHeaderBytes = 64;
constexpr int kMaxSceneDegree = 1000;

struct SceneHeader {
  char magic[8];
  uint32_t version;
  uint8_t domain, zero[3];
  uint32_t degree, zero2;
  uint64_t count, checksum;
  uint8_t zero3[24];
};
static_assert(sizeof(SceneHeader) == kHeaderBytes);

uint64_t HeaderChecksum(const SceneHeader& h) {
  return detail::Checksum({reinterpret_cast<const uint8_t*>(&h), 32});
}

[[noreturn]] void Bad(ErrorCode code, const std::string& path, const std::string& what) {
  throw Error(code, "scene '" + path + "': " + what);
}

}  // namespace

struct SceneReader::State {
  std::string path;
  std::ifstream in;
  bool text = false;
  Domain domain = Domain::kSphere;
  int degree = 0;
  int64_t count = -1;
  int64_t read = 0;
  size_t line = 1;
  std::vector<uint8_t> record;
};

SceneReader::SceneReader(std::unique_ptr<State> state) : state_(std::move(state)) {}
SceneReader::~SceneReader() = default;
SceneReader::SceneReader(SceneReader&&) noexcept = default;
SceneReader& SceneReader::operator=(SceneReader&&) noexcept = default;

SceneReader SceneReader::Open(const std::string& path) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->in.open(path, std::ios::binary);
  if (!s->in) Bad(ErrorCode::kIo, path, std::string("cannot open: ") + std::strerror(errno));
  char magic[8] = {};
  s->in.read(magic, sizeof magic);
  if (s->in.gcount() == sizeof magic && std::memcmp(magic, kSceneMagic, sizeof magic) == 0) {
    SceneHeader h{};
    std::memcpy(h.magic, magic, sizeof magic);
    s->in.read(reinterpret_cast<char*>(&h) + 8, kHeaderBytes - 8);
    if (s->in.gcount() != static_cast<std::streamsize>(kHeaderBytes - 8)) {
      Bad(ErrorCode::kCorrupt, path, "truncated header");
    }
    if (HeaderChecksum(h) != h.checksum) Bad(ErrorCode::kCorrupt, path, "header checksum mismatch");
    if (h.version != kSceneVersion) {
      Bad(ErrorCode::kUnsupported, path,
          "version " + std::to_string(h.version) + " (this build reads 1)");
    }
    if (h.domain > 1 || h.degree > kMaxSceneDegree) {
      Bad(ErrorCode::kCorrupt, path,
          "domain " + std::to_string(h.domain) + " or degree " + std::to_string(h.degree) +
              " out of range");
    }
    s->domain = static_cast<Domain>(h.domain);
    s->degree = static_cast<int>(h.degree);
    const uint64_t record = static_cast<uint64_t>(BasisCount(s->degree)) * 8 + 8;
    s->in.seekg(0, std::ios::end);
    const auto size = static_cast<uint64_t>(s->in.tellg());
    if (h.count > (size - kHeaderBytes) / record || kHeaderBytes + h.count * record != size) {
      Bad(ErrorCode::kCorrupt, path,
          std::to_string(size) + " bytes, but the header promises " + std::to_string(h.count) +
              " vectors of degree " + std::to_string(h.degree) + " (" +
              std::to_string(kHeaderBytes + h.count * record) + " bytes)");
    }
    s->in.seekg(kHeaderBytes);
    s->count = static_cast<int64_t>(h.count);
    s->record.resize(record);
    return SceneReader(std::move(s));
  }
  // Text: "shs-scene DOMAIN DEGREE" first.
  s->in.clear();
  s->in.seekg(0);
  std::string first;
  std::getline(s->in, first);
  std::istringstream words(first);
  std::string keyword, domain, rest;
  int degree = -1;
  words >> keyword >> domain >> degree;
  if (keyword != "shs-scene" || !words || (words >> rest)) {
    Bad(ErrorCode::kCorrupt, path,
        "neither a binary scene nor a text one (the first line must be 'shs-scene DOMAIN "
        "DEGREE')");
  }
  if (domain != "sphere" && domain != "hemisphere") {
    Bad(ErrorCode::kInvalidArgument, path, "unknown domain '" + domain + "'");
  }
  if (degree < 0 || degree > kMaxSceneDegree) {
    Bad(ErrorCode::kInvalidArgument, path, "degree " + std::to_string(degree) + " out of range");
  }
  s->text = true;
  s->domain = domain == "sphere" ? Domain::kSphere : Domain::kHemisphere;
  s->degree = degree;
  return SceneReader(std::move(s));
}

Domain SceneReader::domain() const { return state_->domain; }
int SceneReader::degree() const { return state_->degree; }
int64_t SceneReader::count() const { return state_->count; }

bool SceneReader::Next(std::vector<double>& out) {
  State& s = *state_;
  const size_t n = static_cast<size_t>(BasisCount(s.degree));
  if (!s.text) {
    if (s.read == s.count) return false;
    s.in.read(reinterpret_cast<char*>(s.record.data()),
              static_cast<std::streamsize>(s.record.size()));
    if (s.in.gcount() != static_cast<std::streamsize>(s.record.size())) {
      Bad(ErrorCode::kIo, s.path, "read failed at vector " + std::to_string(s.read));
    }
    uint64_t sum;
    std::memcpy(&sum, s.record.data() + n * 8, 8);
    if (detail::Checksum({s.record.data(), n * 8}) != sum) {
      Bad(ErrorCode::kCorrupt, s.path,
          "vector " + std::to_string(s.read) + " is damaged (checksum)");
    }
    out.resize(n);
    std::memcpy(out.data(), s.record.data(), n * 8);
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(out[i])) {
        Bad(ErrorCode::kCorrupt, s.path,
            "vector " + std::to_string(s.read) + " coefficient " + std::to_string(i) +
                " is not finite");
      }
    }
    ++s.read;
    return true;
  }
  for (std::string line; std::getline(s.in, line);) {
    const std::string where = s.path + ":" + std::to_string(++s.line) + ":";
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    try {
      out = ParseCoefficients(line, "");
    } catch (const Error& e) {  // its messages start ":1:" (a line of one) or ":"
      const std::string what = e.what();
      throw Error(e.code(), where + what.substr(what.starts_with(":1:") ? 3 : 1));
    }
    if (out.size() != n) {
      throw Error(ErrorCode::kInvalidArgument,
                  where + " " + std::to_string(out.size()) + " coefficients, degree " +
                      std::to_string(s.degree) + " needs " + std::to_string(n));
    }
    ++s.read;
    return true;
  }
  if (s.in.bad()) Bad(ErrorCode::kIo, s.path, "read failed");
  s.count = s.read;
  return false;
}

struct SceneWriter::State {
  AtomicFile file;
  Domain domain;
  int degree;
  SceneFormat format;
  uint64_t count = 0;
  State(const std::string& path, Domain d, int l, SceneFormat f)
      : file(path), domain(d), degree(l), format(f) {}
};

SceneWriter::SceneWriter(const std::string& path, Domain domain, int degree, SceneFormat format) {
  constexpr const char* kWhere = "SceneWriter";
  detail::CheckDegree(kWhere, degree, kMaxSceneDegree, "a scene");
  if (domain != Domain::kSphere && domain != Domain::kHemisphere) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "unknown domain");
  }
  state_ = std::make_unique<State>(path, domain, degree, format);
  if (format == SceneFormat::kText) {
    std::fprintf(state_->file.stream(), "shs-scene %s %d\n", DomainName(domain), degree);
  } else {
    const uint8_t zero[kHeaderBytes] = {};
    state_->file.Write(zero, sizeof zero);  // the header, once the count is known
  }
}

SceneWriter::~SceneWriter() = default;

void SceneWriter::Add(std::span<const double> coeffs) {
  State& s = *state_;
  const size_t n = static_cast<size_t>(BasisCount(s.degree));
  if (coeffs.size() != n) {
    detail::Fail(ErrorCode::kInvalidArgument, "SceneWriter",
                 std::to_string(coeffs.size()) + " coefficients, degree " +
                     std::to_string(s.degree) + " needs " + std::to_string(n));
  }
  detail::CheckCoefficients("SceneWriter", s.degree, coeffs);
  if (s.format == SceneFormat::kText) {
    for (size_t i = 0; i < n; ++i) {
      std::fprintf(s.file.stream(), i + 1 < n ? "%.17g " : "%.17g\n", coeffs[i]);
    }
  } else {
    s.file.Write(coeffs.data(), n * 8);
    const uint64_t sum = detail::Checksum({reinterpret_cast<const uint8_t*>(coeffs.data()), n * 8});
    s.file.Write(&sum, 8);
  }
  ++s.count;
}

void SceneWriter::Commit() {
  State& s = *state_;
  if (s.format == SceneFormat::kBinary) {
    SceneHeader h{};
    std::memcpy(h.magic, kSceneMagic, sizeof h.magic);
    h.version = kSceneVersion;
    h.domain = static_cast<uint8_t>(s.domain);
    h.degree = static_cast<uint32_t>(s.degree);
    h.count = s.count;
    h.checksum = HeaderChecksum(h);
    std::FILE* f = s.file.stream();
    if (std::fseek(f, 0, SEEK_SET) != 0 || std::fwrite(&h, sizeof h, 1, f) != 1 ||
        std::fseek(f, 0, SEEK_END) != 0) {
      throw Error(ErrorCode::kIo, "scene '" + s.file.path() + "': cannot write the header");
    }
  }
  s.file.Commit();
}

}  // namespace shs
