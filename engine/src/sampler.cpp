#include "shs/sampler.h"

#include <limits>
#include <string>

#include "replay/pipeline.h"
#include "replay/sample_parallel.h"
#include "replay/stream.h"
#include "shs/error.h"

namespace shs {

SamplerCounters& SamplerCounters::operator+=(const SamplerCounters& o) {
  samples += o.samples;
  draws += o.draws;
  rejections += o.rejections;
  discarded += o.discarded;
  candidates += o.candidates;
  wraps += o.wraps;
  reused += o.reused;
  extended += o.extended;
  return *this;
}

double PoolUse::turns() const {
  if (segment > 0) return static_cast<double>(draws) / static_cast<double>(segment);
  return draws > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

struct Sampler::State {
  State(std::shared_ptr<const SequenceSet> set, uint64_t id, const SamplerOptions& options)
      : stream(std::make_shared<const detail::Replay>(std::move(set)), id, options),
        pipeline(stream.replay().hemisphere, stream.replay().kind) {}

  detail::Stream stream;
  detail::Pipeline pipeline;
  detail::ParallelScratch parallel;  // SampleParallel's buffers, kept between calls
};

namespace {

void CheckOptions(const char* where, const SamplerOptions& options) {
  if (static_cast<int>(options.exhaustion) > 2) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string(where) + ": unknown exhaustion policy " +
                    std::to_string(static_cast<int>(options.exhaustion)));
  }
  if (options.max_draws_per_sample == 0) {
    throw Error(ErrorCode::kInvalidArgument, std::string(where) + ": max_draws_per_sample is 0");
  }
  const StreamPartition p = options.partition;
  if (p.count == 0) {
    throw Error(ErrorCode::kInvalidArgument, std::string(where) + ": partition count is 0");
  }
  if (p.index >= p.count) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string(where) + ": partition index " + std::to_string(p.index) +
                    " is not below the partition count " + std::to_string(p.count));
  }
}

void CheckSameSet(const Density& density, const SequenceSet& set) {
  if (&density.set() != &set) {
    throw Error(ErrorCode::kInvalidArgument,
                "Sampler: the density was built over another sequence set than the sampler's");
  }
}

}  // namespace

Sampler::Sampler(std::shared_ptr<const SequenceSet> set, uint64_t stream, SamplerOptions options) {
  if (!set) throw Error(ErrorCode::kInvalidArgument, "Sampler: no sequence set");
  CheckOptions("Sampler", options);
  state_ = std::make_unique<State>(std::move(set), stream, options);
}

Sampler::~Sampler() = default;
Sampler::Sampler(Sampler&&) noexcept = default;
Sampler& Sampler::operator=(Sampler&&) noexcept = default;

SamplerCounters Sampler::counters() const { return state_->stream.Counters(); }
PoolUse Sampler::BusiestPool() const { return state_->stream.BusiestPool(); }
uint64_t Sampler::stream() const { return state_->stream.id(); }
StreamPartition Sampler::partition() const { return state_->stream.options().partition; }

template <typename T>
void Sampler::Sample(const Density& density, std::span<DirectionSample<T>> out) {
  CheckSameSet(density, *state_->stream.replay().set);
  const detail::Output<T> to{out.data(), nullptr};
  if (density.mode() == SampleMode::kExact) {
    state_->pipeline.Exact<T>(state_->stream, density, out.size(), to);
  } else {
    state_->pipeline.Proposals<T>(state_->stream, density, out.size(), nullptr, to);
  }
}

template <typename T>
void Sampler::SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                             int threads) {
  CheckSameSet(density, *state_->stream.replay().set);
  if (threads < 0) {
    throw Error(ErrorCode::kInvalidArgument,
                "Sampler::SampleParallel: threads " + std::to_string(threads) + " is negative");
  }
  detail::SampleParallel<T>(state_->stream, density, out, threads, 0, state_->parallel);
}

template <typename T>
void Sampler::SampleDirections(const Density& density, std::span<Vector3<T>> out) {
  CheckSameSet(density, *state_->stream.replay().set);
  const detail::Output<T> to{nullptr, out.data()};
  if (density.mode() == SampleMode::kExact) {
    state_->pipeline.Exact<T>(state_->stream, density, out.size(), to);
  } else {
    state_->pipeline.Proposals<T>(state_->stream, density, out.size(), nullptr, to);
  }
}

DirectionSample<double> Sampler::Sample(const Density& density) {
  DirectionSample<double> s;
  Sample<double>(density, {&s, 1});
  return s;
}

template <typename T>
SamplerCounters SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                               const SampleParallelOptions& options) {
  CheckOptions("SampleParallel", options.sampler);
  if (options.threads < 0) {
    throw Error(ErrorCode::kInvalidArgument,
                "SampleParallel: threads " + std::to_string(options.threads) + " is negative");
  }
  constexpr size_t kMostBlock = size_t{1} << 24;  // a block's draw offsets are 32-bit
  if (options.block > kMostBlock) {
    throw Error(ErrorCode::kInvalidArgument, "SampleParallel: block " +
                                                 std::to_string(options.block) + " exceeds " +
                                                 std::to_string(kMostBlock));
  }
  detail::Stream stream(std::make_shared<const detail::Replay>(density.set_ptr()), options.stream,
                        options.sampler);
  detail::ParallelScratch scratch;
  detail::SampleParallel<T>(stream, density, out, options.threads, options.block, scratch);
  return stream.Counters();
}

template void Sampler::Sample<float>(const Density&, std::span<DirectionSample<float>>);
template void Sampler::Sample<double>(const Density&, std::span<DirectionSample<double>>);
template void Sampler::SampleParallel<float>(const Density&, std::span<DirectionSample<float>>,
                                             int);
template void Sampler::SampleParallel<double>(const Density&, std::span<DirectionSample<double>>,
                                              int);
template void Sampler::SampleDirections<float>(const Density&, std::span<Vector3<float>>);
template void Sampler::SampleDirections<double>(const Density&, std::span<Vector3<double>>);
template SamplerCounters SampleParallel<float>(const Density&, std::span<DirectionSample<float>>,
                                               const SampleParallelOptions&);
template SamplerCounters SampleParallel<double>(const Density&, std::span<DirectionSample<double>>,
                                                const SampleParallelOptions&);

}  // namespace shs
