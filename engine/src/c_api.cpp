// The C API (shs/shs.h) over the C++ one: handles own shared pointers and a reference count,
// and every entry point runs its body through Guard, which turns any exception into a status,
// the thread's message and a call of the error callback.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "shs/density.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "shs/sequence.h"
#include "shs/shs.h"
#include "validate.h"

// Each handle is created holding one reference (see Retain and Release).
struct shs_sequence_set {
  std::shared_ptr<const shs::SequenceSet> set;
  std::atomic<uint64_t> references{1};
};
struct shs_density {
  shs::Density density;
  std::atomic<uint64_t> references{1};
};
struct shs_sampler {
  shs::Sampler sampler;
  std::atomic<uint64_t> references{1};
  // shs_sampler_sample_soa's samples before they are split into arrays: grown to the largest
  // call and kept, so that calls after the first of a size allocate nothing.
  std::vector<shs::DirectionSample<float>> samples{};
  std::vector<shs::Vector3f> directions{};
};

namespace {

using shs::ErrorCode;

thread_local std::string last_error;

// The callback and its argument change together, under a lock: failures are rare, and a
// caller may swap the callback while other threads report.
struct Callback {
  shs_error_callback function = nullptr;
  void* user = nullptr;
};
std::mutex callback_mutex;
Callback callback;

shs_status StatusOf(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return SHS_ERROR_INVALID_ARGUMENT;
    case ErrorCode::kUnsupported:
      return SHS_ERROR_UNSUPPORTED;
    case ErrorCode::kIo:
      return SHS_ERROR_IO;
    case ErrorCode::kCorrupt:
      return SHS_ERROR_CORRUPT;
    case ErrorCode::kExhausted:
      return SHS_ERROR_EXHAUSTED;
    case ErrorCode::kCancelled:
      return SHS_ERROR_CANCELLED;
    case ErrorCode::kInternal:
      break;
  }
  return SHS_ERROR_INTERNAL;
}

shs_status Report(shs_status status, const char* message) {
  try {
    last_error = message;
  } catch (...) {  // no memory for the message: keep the status
    last_error.clear();
  }
  Callback c;
  {
    const std::lock_guard lock(callback_mutex);
    c = callback;
  }
  if (c.function) c.function(status, message, c.user);
  return status;
}

template <typename Body>
shs_status Guard(Body&& body) noexcept {
  try {
    body();
    return SHS_OK;
  } catch (const shs::Error& e) {
    return Report(StatusOf(e.code()), e.what());
  } catch (const std::bad_alloc&) {
    return Report(SHS_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return Report(SHS_ERROR_INTERNAL, e.what());
  } catch (...) {
    return Report(SHS_ERROR_INTERNAL, "unknown exception");
  }
}

void Require(bool ok, const char* where, const char* what) {
  if (!ok) shs::detail::Fail(ErrorCode::kInvalidArgument, where, what);
}

// Adding a reference needs no ordering (the caller holds one already); dropping one is
// acquire-release, so that the last release sees every other thread's use before it frees.
template <typename Handle>
Handle* Retain(Handle* handle) {
  if (handle) handle->references.fetch_add(1, std::memory_order_relaxed);
  return handle;
}

template <typename Handle>
void Release(Handle* handle) {
  if (handle && handle->references.fetch_sub(1, std::memory_order_acq_rel) == 1) delete handle;
}

shs::Domain DomainOf(const char* where, shs_domain domain) {
  switch (domain) {
    case SHS_DOMAIN_SPHERE:
      return shs::Domain::kSphere;
    case SHS_DOMAIN_HEMISPHERE:
      return shs::Domain::kHemisphere;
  }
  shs::detail::Fail(ErrorCode::kInvalidArgument, where,
                    "domain " + std::to_string(static_cast<int>(domain)) + " is not 0 or 1");
}

// The sampler's calls share their checks; directions come out of the C++ sampler in one span.
template <typename T>
void CheckSample(const char* where, const shs_sampler* sampler, const shs_density* density,
                 size_t n, const T* out) {
  Require(sampler != nullptr, where, "sampler is NULL");
  Require(density != nullptr, where, "density is NULL");
  Require(n == 0 || out != nullptr, where, "output array is NULL");
}

shs_status CreateSampler(const char* where, const shs_sequence_set* set, uint64_t stream,
                         shs::StreamPartition partition, const shs_sampler_options* options,
                         shs_sampler** out) {
  if (out) *out = nullptr;
  return Guard([&] {
    Require(set != nullptr, where, "set is NULL");
    Require(out != nullptr, where, "out is NULL");
    Require(partition.count > 0, where, "partition count is 0");
    if (partition.index >= partition.count) {
      shs::detail::Fail(ErrorCode::kInvalidArgument, where,
                        "partition index " + std::to_string(partition.index) +
                            " is not below the partition count " + std::to_string(partition.count));
    }
    shs::SamplerOptions o;
    o.partition = partition;
    if (options) {
      const int e = static_cast<int>(options->exhaustion);
      if (e < 0 || e > 2) {
        shs::detail::Fail(ErrorCode::kInvalidArgument, where,
                          "exhaustion " + std::to_string(e) + " is not 0, 1 or 2");
      }
      if (options->max_draws_per_sample == 0) {
        shs::detail::Fail(ErrorCode::kInvalidArgument, where, "max_draws_per_sample is 0");
      }
      o.exhaustion = static_cast<shs::Exhaustion>(e);
      o.max_draws_per_sample = options->max_draws_per_sample;
    }
    *out = new shs_sampler{shs::Sampler(set->set, stream, o)};
  });
}

// shs_sample(_d) is DirectionSample<float> (<double>) field for field, as asserted: the C++
// sampler writes straight into the caller's array.
template <typename T, typename Sample>
std::span<shs::DirectionSample<T>> AsDirectionSamples(Sample* out, size_t n) {
  using Twin = shs::DirectionSample<T>;
  static_assert(std::is_standard_layout_v<Sample> && std::is_standard_layout_v<Twin>);
  static_assert(sizeof(Sample) == sizeof(Twin) && alignof(Sample) == alignof(Twin));
  static_assert(
      offsetof(Sample, x) == offsetof(Twin, x) && offsetof(Sample, y) == offsetof(Twin, y) &&
      offsetof(Sample, z) == offsetof(Twin, z) && offsetof(Sample, pdf) == offsetof(Twin, pdf));
  return {reinterpret_cast<Twin*>(out), n};
}

// threads < 0: Sample, else SampleParallel on that many threads (0: all).
template <typename T, typename Sample>
void SampleInto(const char* where, shs_sampler* sampler, const shs_density* density, size_t n,
                Sample* out, int threads = -1) {
  CheckSample(where, sampler, density, n, out);
  const std::span<shs::DirectionSample<T>> samples = AsDirectionSamples<T>(out, n);
  if (threads < 0) {
    sampler->sampler.Sample<T>(density->density, samples);
  } else {
    sampler->sampler.SampleParallel<T>(density->density, samples, threads);
  }
}

// The first n elements of a scratch buffer, which grows (without keeping its contents) when
// shorter.
template <typename Element>
std::span<Element> Scratch(std::vector<Element>& buffer, size_t n) {
  if (buffer.size() < n) {
    buffer.clear();
    buffer.resize(n);
  }
  return std::span<Element>(buffer).first(n);
}

template <typename T, typename Sample>
void SampleParallelInto(const char* where, shs_sampler* sampler, const shs_density* density,
                        size_t n, Sample* out, int threads) {
  if (threads < 0) {
    shs::detail::Fail(ErrorCode::kInvalidArgument, where,
                      "threads " + std::to_string(threads) + " is negative");
  }
  SampleInto<T>(where, sampler, density, n, out, threads);
}

// A direction of the pdf entries: within 1e-6 of unit length (so finite), returned rescaled
// to unit length.
shs::Vector3d UnitDirection(const char* where, size_t k, const double* x, const double* y,
                            const double* z) {
  const double length2 = x[k] * x[k] + y[k] * y[k] + z[k] * z[k];
  if (!(std::fabs(length2 - 1) <= 2e-6)) {
    shs::detail::Fail(ErrorCode::kInvalidArgument, where,
                      "direction " + std::to_string(k) + " (" + shs::detail::Format(x[k]) + ", " +
                          shs::detail::Format(y[k]) + ", " + shs::detail::Format(z[k]) +
                          ") is not of unit length");
  }
  const double s = 1 / std::sqrt(length2);
  return {x[k] * s, y[k] * s, z[k] * s};
}

// The mode's pdf at directions [begin, begin + n), n <= kChunk, by the density's batch
// evaluation: g / W (mixture), f+ / Z+ (exact), as Density::PDF per direction.
constexpr size_t kChunk = 256;
void PDFChunk(const shs::Density& density, size_t begin, size_t n, const double* x, const double* y,
              const double* z, double* pdf) {
  double ux[kChunk], uy[kChunk], uz[kChunk];
  for (size_t k = 0; k < n; ++k) {
    const shs::Vector3d w = UnitDirection("shs_density_pdf_batch", begin + k, x, y, z);
    ux[k] = w.x, uy[k] = w.y, uz[k] = w.z;
  }
  const std::span<const double> wx(ux, n), wy(uy, n), wz(uz, n);
  const std::span<double> out(pdf + begin, n);
  if (density.mode() == shs::SampleMode::kExact) {
    density.TargetPDF(wx, wy, wz, out);
  } else {
    density.ProposalPDF(wx, wy, wz, out);
  }
}

}  // namespace

extern "C" {

void shs_version(int* major, int* minor, int* patch) {
  if (major) *major = SHS_VERSION_MAJOR;
  if (minor) *minor = SHS_VERSION_MINOR;
  if (patch) *patch = SHS_VERSION_PATCH;
}

const char* shs_status_name(shs_status status) {
  switch (status) {
    case SHS_OK:
      return "ok";
    case SHS_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case SHS_ERROR_UNSUPPORTED:
      return "unsupported";
    case SHS_ERROR_IO:
      return "i/o error";
    case SHS_ERROR_CORRUPT:
      return "corrupt data";
    case SHS_ERROR_EXHAUSTED:
      return "exhausted";
    case SHS_ERROR_CANCELLED:
      return "cancelled";
    case SHS_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case SHS_ERROR_INTERNAL:
      return "internal error";
  }
  return "unknown status";
}

const char* shs_last_error(void) { return last_error.c_str(); }

void shs_set_error_callback(shs_error_callback function, void* user) {
  const std::lock_guard lock(callback_mutex);
  callback = {function, user};
}

shs_bake_options shs_bake_options_default(void) {
  const shs::BakeOptions d;
  return {static_cast<shs_domain>(d.domain),       d.degree, d.candidates, d.seed,
          static_cast<shs_generator>(d.generator), d.threads};
}

namespace {

shs_status Bake(const char* kWhere, const shs_bake_options* options, uint64_t kernel_candidates,
                shs_sequence_set** out) {
  if (out) *out = nullptr;
  return Guard([&] {
    Require(options != nullptr, kWhere, "options is NULL");
    Require(out != nullptr, kWhere, "out is NULL");
    shs::BakeOptions bake;
    bake.domain = DomainOf(kWhere, options->domain);
    bake.degree = options->degree;
    bake.candidates = options->candidates;
    bake.seed = options->seed;
    const int generator = static_cast<int>(options->generator);
    if (generator < 0 || generator > 2) {
      shs::detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                        "generator " + std::to_string(generator) + " is not 0, 1 or 2");
    }
    bake.generator = static_cast<shs::GeneratorKind>(generator);
    bake.threads = options->threads;
    bake.kernel_candidates = kernel_candidates;
    *out = new shs_sequence_set{shs::SequenceSet::Bake(bake)};
  });
}

}  // namespace

shs_status shs_sequence_set_bake(const shs_bake_options* options, shs_sequence_set** out) {
  return Bake("shs_sequence_set_bake", options, 0, out);
}

shs_status shs_sequence_set_bake_with_kernel(const shs_bake_options* options,
                                             uint64_t kernel_candidates, shs_sequence_set** out) {
  return Bake("shs_sequence_set_bake_with_kernel", options, kernel_candidates, out);
}

shs_status shs_sequence_set_load(const char* path, shs_sequence_set** out) {
  constexpr const char* kWhere = "shs_sequence_set_load";
  if (out) *out = nullptr;
  return Guard([&] {
    Require(path != nullptr, kWhere, "path is NULL");
    Require(out != nullptr, kWhere, "out is NULL");
    *out = new shs_sequence_set{shs::SequenceSet::Load(path)};
  });
}

shs_status shs_sequence_set_save(const shs_sequence_set* set, const char* path) {
  constexpr const char* kWhere = "shs_sequence_set_save";
  return Guard([&] {
    Require(set != nullptr, kWhere, "set is NULL");
    Require(path != nullptr, kWhere, "path is NULL");
    set->set->Save(path);
  });
}

shs_sequence_set* shs_sequence_set_retain(shs_sequence_set* set) { return Retain(set); }

void shs_sequence_set_release(shs_sequence_set* set) { Release(set); }

shs_status shs_sequence_set_info(const shs_sequence_set* set, shs_domain* domain, int* degree,
                                 uint64_t* stored_samples) {
  return Guard([&] {
    Require(set != nullptr, "shs_sequence_set_info", "set is NULL");
    if (domain) *domain = static_cast<shs_domain>(set->set->domain());
    if (degree) *degree = set->set->degree();
    if (stored_samples) *stored_samples = set->set->total_samples();
  });
}

namespace {

shs_status CreateDensity(const char* kWhere, const shs_sequence_set* set, const double* coeffs,
                         size_t count, const shs_density_options& options, shs_density** out) {
  if (out) *out = nullptr;
  return Guard([&] {
    Require(set != nullptr, kWhere, "set is NULL");
    Require(out != nullptr, kWhere, "out is NULL");
    Require(count == 0 || coeffs != nullptr, kWhere, "coeffs is NULL");
    const int m = static_cast<int>(options.mode);
    if (m < 0 || m > SHS_MODE_PAPER) {
      shs::detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                        "mode " + std::to_string(m) + " is not 0, 1 or 2");
    }
    const int p = static_cast<int>(options.proposal);
    if (p < 0 || p > SHS_PROPOSAL_BOUND) {
      shs::detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                        "proposal " + std::to_string(p) + " is not 0, 1, 2, 3 or 4");
    }
    shs::DensityOptions o;
    o.mode = static_cast<shs::SampleMode>(m);
    o.prune = options.prune;
    o.proposal = static_cast<shs::Proposal>(p);
    o.expected_samples = options.expected_samples;
    o.tent_rings = options.tent_rings;
    o.caller_ns = options.caller_ns;
    o.bound_rings = options.bound_rings;
    *out = new shs_density{shs::Density(set->set, std::span<const double>(coeffs, count), o)};
  });
}

shs_density_options Options(shs_mode mode, double prune, shs_proposal proposal,
                            double expected_samples) {
  shs_density_options o = shs_density_options_default();
  o.mode = mode;
  o.prune = prune;
  o.proposal = proposal;
  o.expected_samples = expected_samples;
  return o;
}

}  // namespace

shs_status shs_density_create(const shs_sequence_set* set, const double* coeffs, size_t count,
                              shs_mode mode, double prune, shs_density** out) {
  return CreateDensity("shs_density_create", set, coeffs, count,
                       Options(mode, prune, SHS_PROPOSAL_LOBES, 256), out);
}

shs_status shs_density_create_with_proposal(const shs_sequence_set* set, const double* coeffs,
                                            size_t count, shs_mode mode, double prune,
                                            shs_proposal proposal, double expected_samples,
                                            shs_density** out) {
  return CreateDensity("shs_density_create_with_proposal", set, coeffs, count,
                       Options(mode, prune, proposal, expected_samples), out);
}

shs_density_options shs_density_options_default(void) {
  const shs::DensityOptions d;
  shs_density_options o;
  o.mode = static_cast<shs_mode>(d.mode);
  o.prune = d.prune;
  o.proposal = static_cast<shs_proposal>(d.proposal);
  o.expected_samples = d.expected_samples;
  o.tent_rings = d.tent_rings;
  o.caller_ns = d.caller_ns;
  o.bound_rings = d.bound_rings;
  return o;
}

shs_status shs_density_create_with_options(const shs_sequence_set* set, const double* coeffs,
                                           size_t count, const shs_density_options* options,
                                           shs_density** out) {
  constexpr const char* kWhere = "shs_density_create_with_options";
  if (options == nullptr) {
    if (out) *out = nullptr;
    return Guard([&] { Require(false, kWhere, "options is NULL"); });
  }
  return CreateDensity(kWhere, set, coeffs, count, *options, out);
}

shs_status shs_density_proposal(const shs_density* density, shs_proposal* proposal) {
  return Guard([&] {
    Require(density != nullptr, "shs_density_proposal", "density is NULL");
    Require(proposal != nullptr, "shs_density_proposal", "proposal is NULL");
    *proposal = static_cast<shs_proposal>(density->density.proposal());
  });
}

shs_density* shs_density_retain(shs_density* density) { return Retain(density); }

void shs_density_release(shs_density* density) { Release(density); }

shs_status shs_density_masses(const shs_density* density, double* proposal_mass,
                              double* positive_mass) {
  return Guard([&] {
    Require(density != nullptr, "shs_density_masses", "density is NULL");
    if (proposal_mass) *proposal_mass = density->density.ProposalMass();
    if (positive_mass) *positive_mass = density->density.PositiveMass();
  });
}

shs_status shs_density_pdf(const shs_density* density, size_t n, const double* x, const double* y,
                           const double* z, double* pdf) {
  constexpr const char* kWhere = "shs_density_pdf";
  return Guard([&] {
    Require(density != nullptr, kWhere, "density is NULL");
    Require(n == 0 || (x && y && z && pdf), kWhere, "an array is NULL");
    for (size_t k = 0; k < n; ++k) {
      pdf[k] = density->density.PDF(UnitDirection(kWhere, k, x, y, z));
    }
  });
}

shs_status shs_density_pdf_batch(const shs_density* density, size_t n, const double* x,
                                 const double* y, const double* z, double* pdf) {
  constexpr const char* kWhere = "shs_density_pdf_batch";
  return Guard([&] {
    Require(density != nullptr, kWhere, "density is NULL");
    Require(n == 0 || (x && y && z && pdf), kWhere, "an array is NULL");
    if (n > 0 && density->density.mode() == shs::SampleMode::kPaper) {
      for (size_t k = 0; k < n; ++k) UnitDirection(kWhere, k, x, y, z);
      shs::detail::Fail(ErrorCode::kUnsupported, kWhere,
                        "the paper's pdf depends on the basis function a sample came from, not "
                        "on its direction alone");
    }
    for (size_t begin = 0; begin < n; begin += kChunk) {
      PDFChunk(density->density, begin, std::min(kChunk, n - begin), x, y, z, pdf);
    }
  });
}

shs_sampler_options shs_sampler_options_default(void) {
  const shs::SamplerOptions d;
  return {static_cast<shs_exhaustion>(d.exhaustion), d.max_draws_per_sample};
}

shs_status shs_sampler_create(const shs_sequence_set* set, uint64_t stream,
                              const shs_sampler_options* options, shs_sampler** out) {
  return CreateSampler("shs_sampler_create", set, stream, {}, options, out);
}

shs_status shs_sampler_create_partition(const shs_sequence_set* set, uint64_t stream,
                                        uint32_t index, uint32_t count,
                                        const shs_sampler_options* options, shs_sampler** out) {
  return CreateSampler("shs_sampler_create_partition", set, stream, {index, count}, options, out);
}

shs_sampler* shs_sampler_retain(shs_sampler* sampler) { return Retain(sampler); }

void shs_sampler_release(shs_sampler* sampler) { Release(sampler); }

// The C enums are the C++ ones' values, cast across.
static_assert(SHS_DOMAIN_HEMISPHERE == static_cast<int>(shs::Domain::kHemisphere));
static_assert(SHS_MODE_EXACT == static_cast<int>(shs::SampleMode::kExact));
static_assert(SHS_MODE_PAPER == static_cast<int>(shs::SampleMode::kPaper));
static_assert(SHS_GENERATOR_COUNTER == static_cast<int>(shs::GeneratorKind::kCounter));
static_assert(SHS_GENERATOR_XORSHIFT_JUMP == static_cast<int>(shs::GeneratorKind::kXorshiftJump));
static_assert(SHS_EXHAUSTION_EXTEND == static_cast<int>(shs::Exhaustion::kExtend));
static_assert(SHS_PROPOSAL_LOBES == static_cast<int>(shs::Proposal::kLobes));
static_assert(SHS_PROPOSAL_KERNELS == static_cast<int>(shs::Proposal::kKernels));
static_assert(SHS_PROPOSAL_AUTO == static_cast<int>(shs::Proposal::kAuto));
static_assert(SHS_PROPOSAL_TENT == static_cast<int>(shs::Proposal::kTent));
static_assert(SHS_PROPOSAL_BOUND == static_cast<int>(shs::Proposal::kBound));
static_assert(SHS_EXHAUSTION_FAIL == static_cast<int>(shs::Exhaustion::kFail));

shs_status shs_sampler_sample(shs_sampler* sampler, const shs_density* density, size_t n,
                              shs_sample* out) {
  return Guard([&] { SampleInto<float>("shs_sampler_sample", sampler, density, n, out); });
}

shs_status shs_sampler_sample_d(shs_sampler* sampler, const shs_density* density, size_t n,
                                shs_sample_d* out) {
  return Guard([&] { SampleInto<double>("shs_sampler_sample_d", sampler, density, n, out); });
}

shs_status shs_sampler_sample_parallel(shs_sampler* sampler, const shs_density* density, size_t n,
                                       shs_sample* out, int threads) {
  return Guard([&] {
    SampleParallelInto<float>("shs_sampler_sample_parallel", sampler, density, n, out, threads);
  });
}

shs_status shs_sampler_sample_parallel_d(shs_sampler* sampler, const shs_density* density, size_t n,
                                         shs_sample_d* out, int threads) {
  return Guard([&] {
    SampleParallelInto<double>("shs_sampler_sample_parallel_d", sampler, density, n, out, threads);
  });
}

shs_status shs_sampler_sample_soa(shs_sampler* sampler, const shs_density* density, size_t n,
                                  float* x, float* y, float* z, float* pdf) {
  constexpr const char* kWhere = "shs_sampler_sample_soa";
  return Guard([&] {
    CheckSample(kWhere, sampler, density, n, x);
    Require(n == 0 || (y && z), kWhere, "y or z is NULL");
    if (pdf) {
      const std::span<shs::DirectionSample<float>> samples = Scratch(sampler->samples, n);
      sampler->sampler.Sample<float>(density->density, samples);
      for (size_t k = 0; k < n; ++k) {
        x[k] = samples[k].x, y[k] = samples[k].y, z[k] = samples[k].z, pdf[k] = samples[k].pdf;
      }
    } else {
      const std::span<shs::Vector3f> directions = Scratch(sampler->directions, n);
      sampler->sampler.SampleDirections<float>(density->density, directions);
      for (size_t k = 0; k < n; ++k)
        x[k] = directions[k].x, y[k] = directions[k].y, z[k] = directions[k].z;
    }
  });
}

shs_status shs_sampler_counters_get(const shs_sampler* sampler, shs_sampler_counters* out) {
  return Guard([&] {
    Require(sampler != nullptr, "shs_sampler_counters_get", "sampler is NULL");
    Require(out != nullptr, "shs_sampler_counters_get", "out is NULL");
    const shs::SamplerCounters& c = sampler->sampler.counters();
    *out = {c.samples, c.draws, c.rejections, c.candidates, c.wraps, c.extended, c.discarded};
  });
}

}  // extern "C"
