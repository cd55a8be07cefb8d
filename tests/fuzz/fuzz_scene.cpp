// libFuzzer target: SceneReader on arbitrary bytes, binary (.shscene) or text.
//
// SceneReader reads files, so each input goes to a temporary file of this process, which is
// opened, read to the end and removed. Bad input must end in shs::Error; any other exception
// or a crash aborts, and so does a vector that is not (L+1)^2 finite values, or a vector
// count that disagrees with the header. Mutated binary scenes mostly fail their checksums,
// so an input that fails is retried once resealed: the count fitted to the length when the
// length allows one, and every checksum recomputed.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include "fuzz.h"
#include "sequence_format.h"
#include "shs/error.h"
#include "shs/scene.h"

namespace {

constexpr char kSceneMagic[8] = {'S', 'H', 'S', 'S', 'C', 'E', 'N', 'E'};
constexpr size_t kHeaderBytes = 64;
constexpr uint32_t kMaxSceneDegree = 1000;

using shs::fuzz::Require;

// Opens and reads the scene to its end. Returns false if it threw shs::Error.
bool ReadScene(const std::string& path) {
  try {
    shs::SceneReader reader = shs::SceneReader::Open(path);
    Require(reader.domain() == shs::Domain::kSphere || reader.domain() == shs::Domain::kHemisphere,
            "unknown domain");
    Require(reader.degree() >= 0 && reader.degree() <= static_cast<int>(kMaxSceneDegree),
            "degree out of range");
    const int64_t header_count = reader.count();
    const size_t n = static_cast<size_t>(shs::BasisCount(reader.degree()));
    std::vector<double> v;
    int64_t read = 0;
    while (reader.Next(v)) {
      Require(v.size() == n, "a vector is not (L+1)^2 long");
      for (double c : v) Require(std::isfinite(c), "a coefficient is not finite");
      ++read;
      Require(header_count < 0 || read <= header_count, "more vectors than the header says");
    }
    Require(header_count < 0 || read == header_count, "fewer vectors than the header says");
    Require(reader.count() == read, "count() at the end is not the vectors read");
    Require(!reader.Next(v), "Next returned a vector after the end");
    return true;
  } catch (const shs::Error&) {
    return false;  // the expected outcome for bad input
  }
}

// A binary scene with the count fitted to its length (when the length allows one) and every
// checksum recomputed.
bool Reseal(std::vector<uint8_t>& bytes) {
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kSceneMagic, 8) != 0) {
    return false;
  }
  uint32_t degree;
  std::memcpy(&degree, bytes.data() + 16, 4);
  if (degree <= kMaxSceneDegree) {
    const uint64_t n = static_cast<uint64_t>(shs::BasisCount(static_cast<int>(degree)));
    const uint64_t record = n * 8 + 8;
    const uint64_t body = bytes.size() - kHeaderBytes;
    if (body % record == 0) {
      const uint64_t count = body / record;
      std::memcpy(bytes.data() + 24, &count, 8);
      for (uint64_t r = 0; r < count; ++r) {
        uint8_t* at = bytes.data() + kHeaderBytes + r * record;
        const uint64_t sum = shs::detail::Checksum({at, n * 8});
        std::memcpy(at + n * 8, &sum, 8);
      }
    }
  }
  const uint64_t sum = shs::detail::Checksum(std::span(bytes).first(32));
  std::memcpy(bytes.data() + 32, &sum, 8);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const std::string& path = shs::fuzz::WriteInput(".shscene", {data, size});
    std::vector<uint8_t> bytes(data, data + size);
    if (!ReadScene(path) && Reseal(bytes)) {
      shs::fuzz::WriteInput(".shscene", bytes);
      ReadScene(path);
    }
    std::remove(path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_scene: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
