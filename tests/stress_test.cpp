// Load and faults: many threads sampling one shared set while another thread reloads it from
// disk and saves over the file, checked bit for bit against a single-threaded run; saving
// into a full or read-only location fails cleanly and leaves the previous file intact.
//
// SHS_STRESS_SAMPLES sets the samples per thread (default 2^21); the ThreadSanitizer job of
// .ci/sanitize runs fewer, as TSan runs this 10-50 times slower.
#include <dirent.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "peers/densities.h"
#include "shs/coefficients.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "shs/scene.h"
#include "support.h"

namespace shs {
namespace {

constexpr int kThreads = 8;
constexpr int kJobsPerThread = 8;
constexpr int kVectors = 4;
constexpr size_t kBatch = 4096;

uint64_t SamplesPerThread() {
  const char* text = std::getenv("SHS_STRESS_SAMPLES");
  return text ? std::strtoull(text, nullptr, 10) : uint64_t{1} << 21;
}

// FNV-1a over the bits of every sample.
template <typename T>
void Hash(uint64_t& h, const std::vector<DirectionSample<T>>& samples) {
  for (const auto& s : samples) {
    unsigned char bytes[sizeof s];
    std::memcpy(bytes, &s, sizeof s);
    for (unsigned char b : bytes) h = (h ^ b) * 0x100000001B3ull;
  }
}

// Job j of thread t: its stream, vector, mode and precision, all fixed by (t, j).
struct Job {
  uint64_t stream;
  int vector;
  SampleMode mode;
  bool single;
};

Job JobOf(int thread, int job) {
  const int k = thread * kJobsPerThread + job;
  return {static_cast<uint64_t>(k) * 7919 + 3, k % kVectors,
          k % 3 == 0 ? SampleMode::kExact : SampleMode::kMixture, k % 2 == 1};
}

uint64_t RunJob(const std::shared_ptr<const SequenceSet>& set,
                const std::vector<std::vector<double>>& vectors, const Job& job, uint64_t samples) {
  const Density density(set, vectors[job.vector], job.mode);
  Sampler sampler(set, job.stream);
  uint64_t h = 0xCBF29CE484222325ull;
  std::vector<DirectionSample<float>> f(kBatch);
  std::vector<DirectionSample<double>> d(kBatch);
  for (uint64_t done = 0; done < samples; done += kBatch) {
    if (job.single) {
      sampler.Sample<float>(density, f);
      Hash(h, f);
    } else {
      sampler.Sample<double>(density, d);
      Hash(h, d);
    }
  }
  return h;
}

TEST(Stress, SharedSetReloadedUnderLoadGivesSingleThreadedResults) {
  BakeOptions o;
  o.degree = 6;
  o.candidates = 1 << 16;
  const auto baked = SequenceSet::Bake(o);
  const std::string path = test::TempPath("stress.shseq");
  baked->Save(path);
  std::vector<std::vector<double>> vectors;
  vectors.reserve(kVectors);
  for (int v = 0; v < kVectors; ++v) vectors.push_back(peers::RandomCoefficients(6, 40 + v));
  const uint64_t per_job = std::max<uint64_t>(kBatch, SamplesPerThread() / kJobsPerThread);

  std::vector<uint64_t> expected(kThreads * kJobsPerThread);
  for (int t = 0; t < kThreads; ++t) {
    for (int j = 0; j < kJobsPerThread; ++j) {
      expected[t * kJobsPerThread + j] = RunJob(baked, vectors, JobOf(t, j), per_job);
    }
  }

  // One thread keeps replacing the shared set by a fresh load of the file, and every other
  // turn saves the set it holds over the file (a rename onto a file others have mapped).
  // The shared set behind a mutex (libstdc++ 12's atomic<shared_ptr> locks in a way TSan
  // cannot follow); samplers hold their own reference while they use it.
  std::mutex mutex;
  std::shared_ptr<const SequenceSet> shared = SequenceSet::Load(path);
  const auto current = [&] {
    const std::lock_guard lock(mutex);
    return shared;
  };
  const auto publish = [&](std::shared_ptr<const SequenceSet> set) {
    const std::lock_guard lock(mutex);
    shared = std::move(set);
  };
  const std::shared_ptr<const SequenceSet> first = current();
  std::atomic<bool> done{false};
  std::atomic<int> reloads{0};
  std::string reload_error;
  std::thread reloader([&] {
    try {
      for (int turn = 0; !done.load(); ++turn) {
        if (turn % 2 == 1) current()->Save(path);
        publish(SequenceSet::Load(path));
        reloads.fetch_add(1);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    } catch (const std::exception& e) {
      reload_error = e.what();
    }
  });
  std::vector<uint64_t> got(expected.size());
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> workers;
  workers.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    workers.emplace_back([&, t] {
      try {
        for (int j = 0; j < kJobsPerThread; ++j) {
          // Each job takes whatever set is current; it stays valid while the job holds it.
          got[t * kJobsPerThread + j] = RunJob(current(), vectors, JobOf(t, j), per_job);
        }
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  }
  for (std::thread& w : workers) w.join();
  done = true;
  reloader.join();

  EXPECT_EQ(reload_error, "");
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(errors[t], "") << "thread " << t;
  EXPECT_GT(reloads.load(), 1);
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(got[k], expected[k])
        << "thread " << k / kJobsPerThread << " job " << k % kJobsPerThread;
  }
  // The first loaded set outlived many replacements of its file and still replays the same.
  EXPECT_NE(first, current());
  EXPECT_EQ(RunJob(first, vectors, JobOf(0, 0), kBatch),
            RunJob(baked, vectors, JobOf(0, 0), kBatch));
  std::filesystem::remove(path);
}

std::vector<char> Contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Names in `dir` that start with ".name.tmp": temporaries an atomic write left behind.
int Leftovers(const std::string& dir, const std::string& name) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    count += entry.path().filename().string().rfind("." + name + ".tmp", 0) == 0;
  }
  return count;
}

// RLIMIT_FSIZE makes writes past `bytes` fail (EFBIG) as a full disk would (ENOSPC), without
// root or a mount; SIGXFSZ is ignored so that the write returns the error.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    EXPECT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

TEST(DiskFaults, AFullDiskFailsCleanlyAndKeepsThePreviousFile) {
  const std::string dir = test::TempPath("full");
  std::filesystem::create_directories(dir);
  BakeOptions small, large;
  small.degree = 1;
  small.candidates = 1000;
  large.degree = 4;
  large.candidates = 1 << 16;
  const std::string set_path = dir + "/set.shseq", coeffs_path = dir + "/c.txt",
                    scene_path = dir + "/s.shscene";
  SequenceSet::Bake(small)->Save(set_path);
  const std::vector<double> c = peers::RandomCoefficients(2, 1);
  SaveCoefficients(coeffs_path, c, "before");
  {
    SceneWriter scene(scene_path, Domain::kSphere, 2);
    scene.Add(c);
    scene.Commit();
  }
  const auto set_before = Contents(set_path), coeffs_before = Contents(coeffs_path),
             scene_before = Contents(scene_path);
  const auto big = SequenceSet::Bake(large);
  const std::vector<double> many = peers::RandomCoefficients(40, 2);
  {
    const FileSizeLimit limit(4096);
    try {
      big->Save(set_path);
      ADD_FAILURE() << "saving " << big->memory_bytes() << " bytes past the limit succeeded";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kIo);
      EXPECT_NE(std::string(e.what()).find(set_path), std::string::npos) << e.what();
    }
    EXPECT_THROW(SaveCoefficients(coeffs_path, many, "after"), Error);
    EXPECT_THROW(
        {
          SceneWriter scene(scene_path, Domain::kSphere, 40);
          for (int k = 0; k < 4; ++k) scene.Add(many);
          scene.Commit();
        },
        Error);
  }
  EXPECT_EQ(Contents(set_path), set_before);
  EXPECT_EQ(Contents(coeffs_path), coeffs_before);
  EXPECT_EQ(Contents(scene_path), scene_before);
  EXPECT_NO_THROW(SequenceSet::Load(set_path));
  for (const char* name : {"set.shseq", "c.txt", "s.shscene"}) {
    EXPECT_EQ(Leftovers(dir, name), 0) << name;
  }
  std::filesystem::remove_all(dir);
}

TEST(DiskFaults, AReadOnlyLocationFailsCleanlyAndKeepsThePreviousFile) {
  BakeOptions o;
  o.degree = 1;
  o.candidates = 1000;
  const auto set = SequenceSet::Bake(o);
  // /proc refuses new files even to root.
  try {
    set->Save("/proc/self/set.shseq");
    ADD_FAILURE() << "saved into /proc";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("/proc/self/set.shseq"), std::string::npos) << e.what();
  }
  // A directory without write permission; root ignores permissions, so only others check it.
  if (geteuid() == 0) return;
  const std::string dir = test::TempPath("readonly");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/set.shseq";
  set->Save(path);
  const auto before = Contents(path);
  std::filesystem::permissions(
      dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  BakeOptions other = o;
  other.seed = 2;
  EXPECT_THROW(SequenceSet::Bake(other)->Save(path), Error);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  EXPECT_EQ(Contents(path), before);
  EXPECT_EQ(Leftovers(dir, "set.shseq"), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace shs
