// The machine's own ceilings, measured in the same run as the kernels so that
// the kernel's fraction of them does not rest on a clock the VM hides:
//   machine/fma/lanes:4/omp:T  sustained double-precision FMA throughput of T threads
//                              on 4-lane (256-bit) vectors, the width of the
//                              hand-vectorised pair kernel without AVX-512 (kernels/simd/vec.hpp)
//   machine/fma/lanes:8/omp:T  the same on 8-lane (512-bit) vectors: the machine's peak,
//                              and the kernel's width in double under AVX-512
//   machine/triad/omp:T        STREAM's triad a = b + s c over three 64 MiB arrays,
//                              far past the L3: the memory bandwidth the passes share
// lanes:4 is registered where the build has FMA, lanes:8 where it has AVX-512
// (both x86 only); the triad everywhere. flops_per_s counts an FMA as two flops.
// bytes_per_s counts 24 bytes per element as STREAM does (the write-allocate
// read of a is not counted).

#include <benchmark/benchmark.h>
#include <omp.h>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "perf/bench_common.hpp"

namespace molten::perf {
namespace {

constexpr long kFmaSweeps = 1L << 20;  // a few ms per thread

// One FMA per chain and sweep. Intrinsics, because GCC 12 folded the chains of
// a vector-extension loop into two; unrolled, so that the chains live in registers.
template <class Ops>
double fma_sweeps(long sweeps, int seed) {
  using V = typename Ops::V;
  constexpr int chains = Ops::chains;
  // x <- x m + a converges to a / (1 - m) = 1 and never leaves the normal range.
  const V m = Ops::broadcast(1.0 - 0x1p-20);
  const V a = Ops::broadcast(0x1p-20);
  V x[chains];
#pragma GCC unroll 16
  for (int c = 0; c < chains; ++c) x[c] = Ops::broadcast(0.5 + (seed + c) * 0x1p-8);
  for (long k = 0; k < sweeps; ++k) {
#pragma GCC unroll 16  // the chains in registers, not in a stack array
    for (int c = 0; c < chains; ++c) {
      x[c] = Ops::fma(x[c], m, a);
    }
  }
  // Only the sum is stored: an x[c] whose address is taken stays in memory.
  V sum = x[0];
  for (int c = 1; c < chains; ++c) sum = Ops::add(sum, x[c]);
  double lane[Ops::lanes];
  std::memcpy(lane, &sum, sizeof lane);
  double total = 0.0;
  for (double v : lane) total += v;
  return total;
}

// Independent chains per thread: Zen 5 has two FMA pipes of 4 cycles' latency,
// so 8 chains fill them. 16 leave room for a deeper pipeline where AVX-512 gives
// 32 vector registers; with AVX2's 16, 12 chains and the two operands still fit.
#ifdef __FMA__
struct Fma4 {
  using V = __m256d;
  static constexpr int lanes = 4;
#ifdef __AVX512VL__
  static constexpr int chains = 16;
#else
  static constexpr int chains = 12;
#endif
  static V fma(V x, V m, V a) { return _mm256_fmadd_pd(x, m, a); }
  static V add(V x, V y) { return _mm256_add_pd(x, y); }
  static V broadcast(double s) { return _mm256_set1_pd(s); }
};
#endif
#ifdef __AVX512F__
struct Fma8 {
  using V = __m512d;
  static constexpr int lanes = 8;
  static constexpr int chains = 16;
  static V fma(V x, V m, V a) { return _mm512_fmadd_pd(x, m, a); }
  static V add(V x, V y) { return _mm512_add_pd(x, y); }
  static V broadcast(double s) { return _mm512_set1_pd(s); }
};
#endif

template <class Ops>
void fma_throughput(benchmark::State& state, int threads) {
  const ScopedThreads guard(threads);
  double sink = 0.0;
  int team = 1;  // the team OpenMP formed, which OMP_THREAD_LIMIT may make smaller
  for (auto _ : state) {
#pragma omp parallel reduction(+ : sink)
    {
      sink += fma_sweeps<Ops>(kFmaSweeps, omp_get_thread_num());
#pragma omp single nowait
      team = omp_get_num_threads();
    }
    benchmark::DoNotOptimize(sink);
  }
  state.counters["flops_per_s"] =
      per_second(2.0 * Ops::lanes * Ops::chains * static_cast<double>(kFmaSweeps) * team);
}

constexpr std::size_t kTriadElements = std::size_t{1} << 23;  // 64 MiB per array

static_assert(kTriadElements * sizeof(double) % 64 == 0, "aligned_alloc takes a multiple of the alignment");

struct Free {
  void operator()(double* p) const noexcept { std::free(p); }
};

void triad(benchmark::State& state, int threads) {
  const ScopedThreads guard(threads);
  // Uninitialised, so that the first touch below places each page with the
  // thread that streams it (the same static split as the timed loop).
  const auto column = [] {
    return std::unique_ptr<double[], Free>(
        static_cast<double*>(std::aligned_alloc(64, kTriadElements * sizeof(double))));
  };
  const auto a_column = column(), b_column = column(), c_column = column();
  double* const a = a_column.get();
  double* const b = b_column.get();
  double* const c = c_column.get();
  if (a == nullptr || b == nullptr || c == nullptr) {
    state.SkipWithError("triad: cannot allocate three 64 MiB arrays");
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < kTriadElements; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  const double s = 0.5;
  for (auto _ : state) {
#pragma omp parallel for simd schedule(static)
    for (std::size_t i = 0; i < kTriadElements; ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a);
    benchmark::ClobberMemory();
  }
  state.counters["bytes_per_s"] = per_second(24.0 * static_cast<double>(kTriadElements));
}

}  // namespace

void register_machine_benchmarks(const Options& options) {
  for (const int threads : options.threads) {
    const std::string t = "/" + thread_tag(threads);
#ifdef __FMA__
    configure(benchmark::RegisterBenchmark(("machine/fma/lanes:4" + t).c_str(), fma_throughput<Fma4>, threads),
              options, 0.2);
#endif
#ifdef __AVX512F__
    configure(benchmark::RegisterBenchmark(("machine/fma/lanes:8" + t).c_str(), fma_throughput<Fma8>, threads),
              options, 0.2);
#endif
    configure(benchmark::RegisterBenchmark(("machine/triad" + t).c_str(), triad, threads), options, 0.5);
  }
}

}  // namespace molten::perf
