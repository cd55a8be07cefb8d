// Parallel loops with oneTBB, written so that ThreadSanitizer can check them.
//
// Debian's libtbb is not instrumented, so TSan sees neither how a parallel_for hands its
// chunks to worker threads nor how it joins them, and would report every result a worker
// writes and the caller reads after the loop. ParallelFor declares exactly those two edges
// (fork: the caller before every chunk; join: every chunk before the caller goes on) and no
// others: chunks of one loop stay unordered against each other, so a race between them is
// still reported. Without TSan the annotations compile to nothing.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#if defined(__SANITIZE_THREAD__)
#define SHS_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SHS_TSAN 1
#endif
#endif

#ifdef SHS_TSAN
extern "C" void __tsan_acquire(void* address);
extern "C" void __tsan_release(void* address);
#endif

namespace shs::detail {

inline void TsanRelease([[maybe_unused]] void* address) {
#ifdef SHS_TSAN
  __tsan_release(address);
#endif
}

inline void TsanAcquire([[maybe_unused]] void* address) {
#ifdef SHS_TSAN
  __tsan_acquire(address);
#endif
}

// body(i) for every i in [begin, end), in parallel, one index per task at the finest.
template <typename Index, class Body>
void ParallelFor(Index begin, Index end, const Body& body) {
  char fork = 0, join = 0;
  TsanRelease(&fork);
  tbb::parallel_for(tbb::blocked_range<Index>(begin, end, 1),
                    [&](const tbb::blocked_range<Index>& range) {
                      TsanAcquire(&fork);
                      for (Index i = range.begin(); i != range.end(); ++i) body(i);
                      TsanRelease(&join);
                    });
  TsanAcquire(&join);
}

// Runs f() with at most `threads` worker threads (0: as many as oneTBB offers).
template <class F>
void WithThreads(int threads, const F& f) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute(f);
}

}  // namespace shs::detail
