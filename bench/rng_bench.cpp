// The cost of skipping n outputs: xorshift stepped (the paper's baseline) against jumped
// (table lookups), and the counter generator (an addition). Each iteration is one skip on a
// dependent chain, so items_per_second is the reciprocal latency of a skip.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "shs/rng.h"

namespace shs {
namespace {

void BM_XorshiftStep(benchmark::State& state) {
  const auto n = static_cast<uint64_t>(state.range(0));
  Xorshift64Star g(1, 0);
  for (auto _ : state) {
    g.Discard(n);
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_XorshiftJump(benchmark::State& state) {
  const auto n = static_cast<uint64_t>(state.range(0));
  Xorshift64Star g(1, 0);
  for (auto _ : state) {
    g.Jump(n);
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_XorshiftAdvance(benchmark::State& state) {
  const auto n = static_cast<uint64_t>(state.range(0));
  Xorshift64Star g(1, 0);
  for (auto _ : state) {
    g.Advance(n);
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_CounterSkip(benchmark::State& state) {
  const auto n = static_cast<uint64_t>(state.range(0));
  CounterRng g(1, 0);
  for (auto _ : state) {
    g.Discard(n);
    benchmark::DoNotOptimize(g.Next());
  }
  state.SetItemsProcessed(state.iterations());
}

// Skips of random length in [0, range): what a sampler meets, without the power-of-16 luck.
std::vector<uint64_t> RandomLengths(uint64_t range) {
  std::mt19937_64 rng(3);
  std::vector<uint64_t> lengths(4096);
  for (uint64_t& n : lengths) n = rng() % range;
  return lengths;
}

void BM_XorshiftStepRandom(benchmark::State& state) {
  const auto lengths = RandomLengths(static_cast<uint64_t>(state.range(0)));
  Xorshift64Star g(1, 0);
  size_t i = 0;
  for (auto _ : state) {
    g.Discard(lengths[i++ & 4095]);
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_XorshiftJumpRandom(benchmark::State& state) {
  const auto lengths = RandomLengths(static_cast<uint64_t>(state.range(0)));
  Xorshift64Star g(1, 0);
  size_t i = 0;
  for (auto _ : state) {
    g.Jump(lengths[i++ & 4095]);
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_XorshiftNext(benchmark::State& state) {
  Xorshift64Star g(1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(g.Next());
  state.SetItemsProcessed(state.iterations());
}

void BM_CounterNext(benchmark::State& state) {
  CounterRng g(1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(g.Next());
  state.SetItemsProcessed(state.iterations());
}

void SkipLengths(benchmark::internal::Benchmark* b) {
  for (int64_t n : {1, 2, 8, 64, 512, 4096, 1000000}) b->Arg(n);
}

BENCHMARK(BM_XorshiftStep)->Apply(SkipLengths);
BENCHMARK(BM_XorshiftJump)->Apply(SkipLengths);
BENCHMARK(BM_XorshiftAdvance)->Apply(SkipLengths);
BENCHMARK(BM_CounterSkip)->Apply(SkipLengths);
BENCHMARK(BM_XorshiftStepRandom)->Arg(16)->Arg(64)->Arg(512);
BENCHMARK(BM_XorshiftJumpRandom)->Arg(16)->Arg(64)->Arg(512);
BENCHMARK(BM_XorshiftNext);
BENCHMARK(BM_CounterNext);

}  // namespace
}  // namespace shs

BENCHMARK_MAIN();
