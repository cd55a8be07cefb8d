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

void CheckThreads(const char* where, int threads) {
  if (threads < 0) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string(where) + ": threads " + std::to_string(threads) + " is negative");
  }
}

void CheckSameSet(const Density& density, const SequenceSet& set) {
  if (&density.set() != &set) {
    throw Error(ErrorCode::kInvalidArgument,
                "Sampler: the density was built over another sequence set than the sampler's");
  }
}

// The stream's next n samples into `to`, by the density's mode: what Sample and
// SampleDirections share.
template <typename T>
void Produce(detail::Stream& stream, detail::Pipeline& pipeline, const Density& density, size_t n,
             detail::Output<T> to) {
  CheckSameSet(density, *stream.replay().set);
  if (density.mode() == SampleMode::kExact) {
    pipeline.Exact<T>(stream, density, n, to);
  } else {
    pipeline.Proposals<T>(stream, density, n, nullptr, to);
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
  Produce(state_->stream, state_->pipeline, density, out.size(),
          detail::Output<T>{out.data(), nullptr});
}

template <typename T>
void Sampler::Sample(const Density& density, std::span<Vector3<T>> directions, std::span<T> pdfs) {
  if (pdfs.size() != directions.size()) {
    throw Error(ErrorCode::kInvalidArgument,
                "Sampler::Sample: " + std::to_string(directions.size()) + " directions but " +
                    std::to_string(pdfs.size()) + " pdfs; they must be of one length");
  }
  Produce(state_->stream, state_->pipeline, density, directions.size(),
          detail::Output<T>{nullptr, directions.data(), pdfs.data()});
}

template <typename T>
void Sampler::SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                             int threads) {
  CheckSameSet(density, *state_->stream.replay().set);
  CheckThreads("Sampler::SampleParallel", threads);
  detail::SampleParallel<T>(state_->stream, density, out, threads, 0, state_->parallel);
}

template <typename T>
void Sampler::SampleDirections(const Density& density, std::span<Vector3<T>> out) {
  Produce(state_->stream, state_->pipeline, density, out.size(),
          detail::Output<T>{nullptr, out.data()});
}

DirectionSample<double> Sampler::Sample(const Density& density) {
  DirectionSample<double> s;
  Sample<double>(density, {&s, 1});
  return s;
}

StreamPosition Sampler::position() const {
  const detail::Stream& stream = state_->stream;
  StreamPosition p{stream.draw(), std::vector<uint64_t>(stream.replay().lobes.size())};
  for (size_t k = 0; k < p.taken.size(); ++k) p.taken[k] = stream.Taken(k);
  return p;
}

void Sampler::Seek(const StreamPosition& position) {
  detail::Stream& stream = state_->stream;
  const size_t lobes = stream.replay().lobes.size();
  if (position.taken.size() != lobes) {
    throw Error(ErrorCode::kInvalidArgument,
                "Sampler::Seek: position has " + std::to_string(position.taken.size()) +
                    " lobe counts for a set of " + std::to_string(lobes) + " lobes");
  }
  uint64_t sum = 0;
  for (const uint64_t t : position.taken) {
    sum += t;
    if (sum < t || sum > position.draw) {
      throw Error(ErrorCode::kInvalidArgument,
                  "Sampler::Seek: the lobe counts add up to more than draw " +
                      std::to_string(position.draw));
    }
  }
  std::vector<uint32_t> ks(lobes);
  for (size_t k = 0; k < lobes; ++k) ks[k] = static_cast<uint32_t>(k);
  stream.Restart(position.draw, ks, position.taken);
  stream.rejected_in_a_row = 0;
}

std::vector<uint64_t> Sampler::CountPicks(const Density& density, uint64_t first, uint64_t draws,
                                          int threads) {
  CheckSameSet(density, *state_->stream.replay().set);
  CheckThreads("Sampler::CountPicks", threads);
  std::vector<uint64_t> counts(state_->stream.replay().lobes.size(), 0);
  detail::CountStreamPicks(state_->stream, density, first, draws, threads, counts,
                           state_->parallel);
  return counts;
}

template <typename T>
size_t Sampler::SampleDraws(const Density& density, uint64_t draws,
                            std::span<DirectionSample<T>> out, int threads) {
  CheckSameSet(density, *state_->stream.replay().set);
  CheckThreads("Sampler::SampleDraws", threads);
  if (out.size() < draws) {
    throw Error(ErrorCode::kInvalidArgument, "Sampler::SampleDraws: room for " +
                                                 std::to_string(out.size()) + " samples, not " +
                                                 std::to_string(draws) + " draws");
  }
  return detail::SampleDraws<T>(state_->stream, density, draws, out, threads, state_->parallel);
}

template <typename T>
SamplerCounters SampleParallel(const Density& density, std::span<DirectionSample<T>> out,
                               const SampleParallelOptions& options) {
  CheckOptions("SampleParallel", options.sampler);
  CheckThreads("SampleParallel", options.threads);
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
template void Sampler::Sample<float>(const Density&, std::span<Vector3<float>>, std::span<float>);
template void Sampler::Sample<double>(const Density&, std::span<Vector3<double>>,
                                      std::span<double>);
template void Sampler::SampleParallel<float>(const Density&, std::span<DirectionSample<float>>,
                                             int);
template void Sampler::SampleParallel<double>(const Density&, std::span<DirectionSample<double>>,
                                              int);
template size_t Sampler::SampleDraws<float>(const Density&, uint64_t,
                                            std::span<DirectionSample<float>>, int);
template size_t Sampler::SampleDraws<double>(const Density&, uint64_t,
                                             std::span<DirectionSample<double>>, int);
template void Sampler::SampleDirections<float>(const Density&, std::span<Vector3<float>>);
template void Sampler::SampleDirections<double>(const Density&, std::span<Vector3<double>>);
template SamplerCounters SampleParallel<float>(const Density&, std::span<DirectionSample<float>>,
                                               const SampleParallelOptions&);
template SamplerCounters SampleParallel<double>(const Density&, std::span<DirectionSample<double>>,
                                                const SampleParallelOptions&);

}  // namespace shs
