// The C API against the C++ one, where C alone cannot look: when a handle's memory is freed,
// the counters next to the C++ sampler's, and the allocations of a sampling call. Global
// operator new and delete are replaced to count allocations and to see a given address freed.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "shs/density.h"
#include "shs/sampler.h"
#include "shs/sequence.h"
#include "shs/shs.h"

namespace {

std::atomic<bool> counting{false};
std::atomic<size_t> allocations{0};
std::atomic<const void*> watched{nullptr};
std::atomic<bool> watched_freed{false};

void* Allocate(size_t size, size_t alignment) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  size = size == 0 ? 1 : size;
  void* p = alignment <= alignof(std::max_align_t)
                ? std::malloc(size)
                : std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void Free(void* p) {
  if (p != nullptr && p == watched.load()) watched_freed = true;
  std::free(p);
}

}  // namespace

void* operator new(size_t size) { return Allocate(size, 0); }
void* operator new[](size_t size) { return Allocate(size, 0); }
void* operator new(size_t size, std::align_val_t a) {
  return Allocate(size, static_cast<size_t>(a));
}
void* operator new[](size_t size, std::align_val_t a) {
  return Allocate(size, static_cast<size_t>(a));
}
void operator delete(void* p) noexcept { Free(p); }
void operator delete[](void* p) noexcept { Free(p); }
void operator delete(void* p, size_t) noexcept { Free(p); }
void operator delete[](void* p, size_t) noexcept { Free(p); }
void operator delete(void* p, std::align_val_t) noexcept { Free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { Free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { Free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { Free(p); }

namespace {

constexpr double kCoeffs[9] = {1, 0.3, -0.2, 0.4, 0.1, 0, -0.3, 0.2, 0.1};

shs::BakeOptions CxxBake() {
  shs::BakeOptions o;
  o.degree = 2;
  o.candidates = 1 << 12;
  return o;
}

shs_sequence_set* CBake() {
  const shs::BakeOptions cxx = CxxBake();
  shs_bake_options o = shs_bake_options_default();
  o.degree = cxx.degree;
  o.candidates = cxx.candidates;
  shs_sequence_set* set = nullptr;
  EXPECT_EQ(shs_sequence_set_bake(&o, &set), SHS_OK) << shs_last_error();
  return set;
}

// Calls release(handle) `retains` + 1 times after `retains` retains: only the last frees it.
template <typename Handle, typename Retain, typename Release, typename Use>
void ExpectFreedByLastRelease(Handle* handle, Retain retain, Release release, Use use) {
  ASSERT_NE(handle, nullptr);
  watched_freed = false;
  watched = handle;
  EXPECT_EQ(retain(handle), handle);
  EXPECT_EQ(retain(handle), handle);
  release(handle);
  release(handle);
  EXPECT_FALSE(watched_freed);
  use(handle);
  release(handle);
  EXPECT_TRUE(watched_freed);
  watched = nullptr;
}

TEST(CApi, LastReleaseFrees) {
  shs_sequence_set* set = CBake();
  shs_density* density = nullptr;
  ASSERT_EQ(shs_density_create(set, kCoeffs, 9, SHS_MODE_EXACT, 0, &density), SHS_OK);
  shs_sampler* sampler = nullptr;
  ASSERT_EQ(shs_sampler_create(set, 1, nullptr, &sampler), SHS_OK);
  shs_sample samples[16];
  ExpectFreedByLastRelease(sampler, shs_sampler_retain, shs_sampler_release, [&](shs_sampler* s) {
    EXPECT_EQ(shs_sampler_sample(s, density, 16, samples), SHS_OK);
  });
  ExpectFreedByLastRelease(density, shs_density_retain, shs_density_release, [](shs_density* d) {
    double masses = 0;
    EXPECT_EQ(shs_density_masses(d, &masses, nullptr), SHS_OK);
  });
  ExpectFreedByLastRelease(set, shs_sequence_set_retain, shs_sequence_set_release,
                           [](shs_sequence_set* s) {
                             int degree = -1;
                             EXPECT_EQ(shs_sequence_set_info(s, nullptr, &degree, nullptr), SHS_OK);
                             EXPECT_EQ(degree, 2);
                           });
}

// The same calls on a C sampler and a C++ one of identical sets: the same samples, and every
// counter equal, discarded included (exact mode, whose calls give draws back).
TEST(CApi, CountersAreTheSampler) {
  auto cxx_set = shs::SequenceSet::Bake(CxxBake());
  const shs::Density cxx_density(cxx_set, kCoeffs, shs::SampleMode::kExact);
  shs::Sampler cxx(cxx_set, 7);
  shs_sequence_set* set = CBake();
  shs_density* density = nullptr;
  ASSERT_EQ(shs_density_create(set, kCoeffs, 9, SHS_MODE_EXACT, 0, &density), SHS_OK);
  shs_sampler* sampler = nullptr;
  ASSERT_EQ(shs_sampler_create(set, 7, nullptr, &sampler), SHS_OK);

  std::vector<shs::DirectionSample<float>> want(3000);
  std::vector<shs_sample> got(3000);
  for (size_t n : {1, 37, 1000, 5, 3000}) {
    const bool parallel = n == 1000;
    if (parallel) {
      cxx.SampleParallel<float>(cxx_density, std::span(want).first(n), 2);
      ASSERT_EQ(shs_sampler_sample_parallel(sampler, density, n, got.data(), 2), SHS_OK);
    } else {
      cxx.Sample<float>(cxx_density, std::span(want).first(n));
      ASSERT_EQ(shs_sampler_sample(sampler, density, n, got.data()), SHS_OK);
    }
    for (size_t k = 0; k < n; ++k) {
      ASSERT_EQ(got[k].x, want[k].x);
      ASSERT_EQ(got[k].pdf, want[k].pdf);
    }
  }
  shs_sampler_counters c;
  ASSERT_EQ(shs_sampler_counters_get(sampler, &c), SHS_OK);
  const shs::SamplerCounters w = cxx.counters();
  EXPECT_GT(w.discarded, 0u);
  EXPECT_EQ(c.discarded, w.discarded);
  EXPECT_EQ(c.samples, w.samples);
  EXPECT_EQ(c.draws, w.draws);
  EXPECT_EQ(c.rejections, w.rejections);
  EXPECT_EQ(c.candidates, w.candidates);
  EXPECT_EQ(c.wraps, w.wraps);
  EXPECT_EQ(c.extended, w.extended);
  shs_sampler_release(sampler);
  shs_density_release(density);
  shs_sequence_set_release(set);
}

template <typename Call>
size_t AllocationsOf(Call call) {
  allocations = 0;
  counting = true;
  call();
  counting = false;
  return allocations;
}

// Once a sampler has taken a call of a size, the next of that size allocates nothing in the C
// layer: exactly what the C++ sampler's own call allocates (nothing, today). The parallel
// entries are left out: oneTBB's per-thread state makes their count depend on scheduling.
TEST(CApi, SamplingAllocatesNoMoreThanTheSampler) {
  shs_sequence_set* set = CBake();
  auto cxx_set = shs::SequenceSet::Bake(CxxBake());
  constexpr size_t kCount = 4096;
  std::vector<shs_sample> aos(kCount);
  std::vector<shs_sample_d> aos_d(kCount);
  std::vector<float> x(kCount), y(kCount), z(kCount), pdf(kCount);
  std::vector<shs::DirectionSample<float>> want(kCount);
  std::vector<shs::DirectionSample<double>> want_d(kCount);
  for (const shs_mode mode : {SHS_MODE_MIXTURE, SHS_MODE_EXACT, SHS_MODE_PAPER}) {
    SCOPED_TRACE(mode);
    shs_density* density = nullptr;
    ASSERT_EQ(shs_density_create(set, kCoeffs, 9, mode, 0, &density), SHS_OK);
    shs_sampler* sampler = nullptr;
    ASSERT_EQ(shs_sampler_create(set, 3, nullptr, &sampler), SHS_OK);
    const shs::Density cxx_density(cxx_set, kCoeffs, static_cast<shs::SampleMode>(mode));
    shs::Sampler cxx(cxx_set, 3);
    const auto sample = [&] { shs_sampler_sample(sampler, density, kCount, aos.data()); };
    const auto sample_d = [&] { shs_sampler_sample_d(sampler, density, kCount, aos_d.data()); };
    const auto soa = [&] {
      shs_sampler_sample_soa(sampler, density, kCount, x.data(), y.data(), z.data(), pdf.data());
    };
    const auto directions = [&] {
      shs_sampler_sample_soa(sampler, density, kCount, x.data(), y.data(), z.data(), nullptr);
    };
    const auto reference = [&] { cxx.Sample<float>(cxx_density, want); };
    const auto reference_d = [&] { cxx.Sample<double>(cxx_density, want_d); };
    sample(), sample_d(), soa(), directions(), reference(), reference_d();  // warm
    const size_t expected = AllocationsOf(reference);
    std::printf("mode %d: the C++ sampler's call allocates %zu times\n", mode, expected);
    EXPECT_EQ(AllocationsOf(sample), expected);
    EXPECT_EQ(AllocationsOf(sample_d), AllocationsOf(reference_d));
    EXPECT_EQ(AllocationsOf(soa), expected);
    EXPECT_EQ(AllocationsOf(directions), expected);
    EXPECT_EQ(shs_sampler_sample_soa(sampler, density, 0, nullptr, nullptr, nullptr, nullptr),
              SHS_OK);
    shs_sampler_release(sampler);
    shs_density_release(density);
  }
  shs_sequence_set_release(set);
}

}  // namespace
