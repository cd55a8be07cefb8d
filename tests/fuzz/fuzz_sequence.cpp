// libFuzzer target: SequenceSet::FromBytes on arbitrary bytes, then everything a sampler reads
// from a set that passed validation.
//
// Bad input must end in shs::Error; any other exception, a crash, a sanitizer report, or a
// set whose accessors disagree with its own bytes aborts. Most mutations of a .shseq image
// only break its trailing checksum (or its length field), which would keep the fuzzer out of
// every check behind it, so an input that fails is retried once resealed: file_bytes set to
// its length and the checksum recomputed. Validation then meets contents that only a writer
// with a bug would produce, which is what its later checks are for.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <span>
#include <vector>

#include "fuzz.h"
#include "sequence_format.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/rng.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace {

using shs::SequenceSet;

// Densities are built only up to this degree: the set's parser is what is under test, and
// exact mode's Z+ costs O(L^3) (a degree-256 header is a few bytes).
constexpr int kMaxDensityDegree = 6;
// Exact mode may meet a density that a fuzzed set's masses make almost never accepted.
constexpr uint64_t kMaxDrawsPerSample = 4096;

using shs::fuzz::Require;

std::shared_ptr<const SequenceSet> TryFromBytes(std::vector<uint8_t> bytes) {
  try {
    return SequenceSet::FromBytes(std::move(bytes));
  } catch (const shs::Error&) {
    return nullptr;  // the expected outcome for bad bytes
  }
}

// The file's length into its header and a fresh checksum into its last 8 bytes.
void Reseal(std::vector<uint8_t>& bytes) {
  const uint64_t size = bytes.size();
  std::memcpy(bytes.data() + offsetof(shs::detail::FileHeader, file_bytes), &size, 8);
  const uint64_t sum = shs::detail::Checksum(std::span(bytes).first(size - 8));
  std::memcpy(bytes.data() + size - 8, &sum, 8);
}

// Every stored lobe against its record: its slot, its skip bytes decoded independently of the
// validator, and its checkpoints against where that decode stands.
void CheckLobes(const SequenceSet& set, std::span<const uint8_t> image) {
  const int basis = shs::BasisCount(set.degree());
  Require(set.lobe_count() <= 2 * static_cast<size_t>(basis), "more lobes than the degree has");
  const uint64_t interval = set.checkpoint_interval();
  Require(interval > 0, "checkpoint interval 0");
  uint64_t total = 0;
  for (size_t k = 0; k < set.lobe_count(); ++k) {
    const shs::StoredLobe lobe = set.lobe(k);
    if (lobe.kind == shs::LobeKind::kKernel) {
      Require(set.FindKernel() == static_cast<int>(k), "FindKernel disagrees with lobe(k)");
      Require(k + 1 == set.lobe_count(), "the kernel lobe is not the last");
      total += lobe.samples;
      continue;  // the loader checked its mass, bound and skips
    }
    Require(lobe.id.index >= 0 && lobe.id.index < basis, "lobe index outside the degree");
    Require(lobe.id.sign == shs::Sign::kPositive || lobe.id.sign == shs::Sign::kNegative,
            "lobe sign neither + nor -");
    Require(set.Find(lobe.id) == static_cast<int>(k), "Find disagrees with lobe(k)");
    Require(set.FindSlot(2 * static_cast<size_t>(lobe.id.index) +
                         static_cast<size_t>(lobe.id.sign)) == static_cast<int>(k),
            "FindSlot disagrees with lobe(k)");
    Require(std::isfinite(lobe.mass) && lobe.mass > 0, "mass not a positive number");
    Require(std::isfinite(lobe.bound) && lobe.bound > 0, "bound not a positive number");
    Require(set.StoredMass(k) == lobe.mass && set.StoredBound(k) == lobe.bound,
            "StoredMass/StoredBound disagree with lobe(k)");
    Require(lobe.samples <= lobe.candidates, "more samples than candidates");
    const std::span<const uint8_t> skips = set.SkipBytes(k);
    Require(skips.size() == lobe.bytes, "SkipBytes size is not the lobe's byte count");
    Require(skips.empty() || (skips.data() >= image.data() &&
                              skips.data() + skips.size() <= image.data() + image.size()),
            "SkipBytes outside the image");
    const uint64_t checkpoints = set.CheckpointCount(k);
    Require(checkpoints == (lobe.samples == 0 ? 0 : (lobe.samples - 1) / interval + 1),
            "CheckpointCount is not ceil(samples / interval)");
    uint64_t byte = 0, candidate = 0;
    for (uint64_t sample = 0; sample < lobe.samples; ++sample) {
      if (sample % interval == 0) {
        const shs::LobeCursor c = set.Checkpoint(k, sample / interval);
        Require(c.byte == byte && c.candidate == candidate && c.sample == sample,
                "a checkpoint is not where the skips put it");
      }
      uint64_t skip = 0;
      Require(byte < skips.size() && shs::ReadSkip(skips, byte, skip),
              "skips end before the lobe's sample count");
      Require(skip < lobe.candidates - candidate, "skips pass the candidate count");
      candidate += skip + 1;
    }
    Require(byte == skips.size(), "bytes left after the last skip");
    total += lobe.samples;
  }
  Require(set.total_samples() == total, "total_samples is not the sum over lobes");
}

// A density over the set's stored lobes with coefficients drawn from a hash of the input,
// and a few samples of it in float and double: every output finite, on the unit sphere, in
// the domain, with a pdf >= 0.
void SampleFrom(const std::shared_ptr<const SequenceSet>& set, uint64_t hash) {
  if (set->degree() > kMaxDensityDegree || set->lobe_count() == 0) return;
  shs::CounterRng rng(hash, 0);
  const auto uniform = [&] { return shs::UnitDouble(rng.Next()); };
  std::vector<double> coeffs(static_cast<size_t>(shs::BasisCount(set->degree())));
  for (size_t i = 0; i < coeffs.size(); ++i) {
    const double c = 2 * uniform() - 1;
    const shs::LobeId lobe{static_cast<int>(i),
                           c < 0 ? shs::Sign::kNegative : shs::Sign::kPositive};
    if (set->Find(lobe) >= 0 && uniform() < 0.7) coeffs[i] = c;
  }
  const shs::SampleMode modes[] = {shs::SampleMode::kMixture, shs::SampleMode::kExact,
                                   shs::SampleMode::kPaper};
  const shs::SampleMode mode = modes[rng.Next() % 3];
  const double prune = uniform() < 0.5 ? 0 : 0.2 * uniform();
  // The kernel mixture where the set stores its lobe (forced kernels elsewhere: kUnsupported).
  const shs::Proposal proposals[] = {shs::Proposal::kLobes, shs::Proposal::kKernels,
                                     shs::Proposal::kAuto};
  const shs::Proposal proposal = proposals[rng.Next() % 3];
  shs::SamplerOptions options;
  const shs::Exhaustion policies[] = {shs::Exhaustion::kWrap, shs::Exhaustion::kExtend,
                                      shs::Exhaustion::kFail};
  options.exhaustion = policies[rng.Next() % 3];
  options.max_draws_per_sample = kMaxDrawsPerSample;
  const bool hemisphere = set->domain() == shs::Domain::kHemisphere;
  const auto check = [&](double x, double y, double z, double pdf, double tolerance) {
    Require(std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(pdf),
            "a sample is not finite");
    Require(std::fabs(x * x + y * y + z * z - 1) < tolerance, "a sample is not a unit vector");
    Require(!hemisphere || z >= -tolerance, "a hemisphere sample below the horizon");
    Require(pdf >= 0, "a negative pdf");
  };
  try {
    const shs::Density density(set, coeffs, mode, prune, proposal, 1 + rng.Next() % 4096);
    shs::Sampler sampler(set, rng.Next() % 1024, options);
    std::vector<shs::DirectionSample<double>> d(1 + rng.Next() % 40);
    sampler.Sample<double>(density, d);
    for (const auto& s : d) check(s.x, s.y, s.z, s.pdf, 1e-9);
    std::vector<shs::DirectionSample<float>> f(1 + rng.Next() % 40);
    sampler.Sample<float>(density, f);
    for (const auto& s : f) check(s.x, s.y, s.z, s.pdf, 1e-4);
    std::vector<shs::Vector3d> w(1 + rng.Next() % 40);
    sampler.SampleDirections<double>(density, w);
    for (const auto& v : w) check(v.x, v.y, v.z, 0, 1e-9);
    if (mode != shs::SampleMode::kPaper) {
      const double pdf = density.PDF(w.front());
      Require(std::isfinite(pdf) && pdf >= 0, "PDF at a sample is not a number >= 0");
    }
  } catch (const shs::Error&) {
    // Coefficients the set cannot serve (f <= 0 everywhere, a pool that ran out): expected.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    std::vector<uint8_t> bytes(data, data + size);
    std::shared_ptr<const SequenceSet> set = TryFromBytes(bytes);
    if (set == nullptr && size >= sizeof(shs::detail::FileHeader) + 8) {
      Reseal(bytes);
      set = TryFromBytes(bytes);
    }
    if (set == nullptr) return 0;
    const std::span<const uint8_t> image = set->bytes();
    Require(image.size() == size && set->memory_bytes() == size, "the image is not the input");
    Require(set->degree() >= 0 && set->degree() <= shs::kMaxLobeDegree, "degree out of range");
    Require(set->domain() == shs::Domain::kSphere || set->domain() == shs::Domain::kHemisphere,
            "unknown domain");
    CheckLobes(*set, image);
    SampleFrom(set, shs::detail::Checksum(image));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_sequence: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
