// The machine's own ceilings, measured in the same run as the kernels so that
// the kernel's fraction of them does not rest on a clock the VM hides:
//   machine/fma/lanes:4/omp:T  sustained double-precision FMA throughput of T threads
//                              on 4-lane (256-bit) vectors, the width of the
//                              hand-vectorised pair kernel (kernels/simd/vec.hpp)
//   machine/fma/lanes:8/omp:T  the same on 8-lane (512-bit) vectors: the machine's peak
//   machine/triad/omp:T        STREAM's triad a = b + s c over three 64 MiB arrays,
//                              far past the L3: the memory bandwidth the passes share
// flops_per_s counts an FMA as two flops. bytes_per_s counts 24 bytes per
// element as STREAM does (the write-allocate read of a is not counted).

#include <benchmark/benchmark.h>
#include <immintrin.h>
#include <omp.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "perf/bench_common.hpp"

namespace molten::perf {
namespace {

// Independent chains per thread: Zen 5 has two FMA pipes of 4 cycles' latency,
// so 8 chains fill them; 16 leave room for a deeper pipeline and still fit in
// the 32 vector registers with the two operands.
constexpr int kChains = 16;
constexpr long kFmaSweeps = 1L << 20;  // a few ms per thread

// One FMA per chain and sweep. Intrinsics, because GCC 12 folded the chains of
// a vector-extension loop into two; unrolled, so that the chains live in registers.
template <class Ops>
double fma_sweeps(long sweeps, int seed) {
  using V = typename Ops::V;
  // x <- x m + a converges to a / (1 - m) = 1 and never leaves the normal range.
  const V m = Ops::broadcast(1.0 - 0x1p-20);
  const V a = Ops::broadcast(0x1p-20);
  V x[kChains];
#pragma GCC unroll 16
  for (int c = 0; c < kChains; ++c) x[c] = Ops::broadcast(0.5 + (seed + c) * 0x1p-8);
  for (long k = 0; k < sweeps; ++k) {
#pragma GCC unroll 16  // the chains in registers, not in a stack array
    for (int c = 0; c < kChains; ++c) {
      x[c] = Ops::fma(x[c], m, a);
    }
  }
  // Only the sum is stored: an x[c] whose address is taken stays in memory.
  V sum = x[0];
  for (int c = 1; c < kChains; ++c) sum = Ops::add(sum, x[c]);
  double lane[Ops::lanes];
  std::memcpy(lane, &sum, sizeof lane);
  double total = 0.0;
  for (double v : lane) total += v;
  return total;
}

#ifdef __FMA__
struct Fma4 {
  using V = __m256d;
  static constexpr int lanes = 4;
  static V fma(V x, V m, V a) { return _mm256_fmadd_pd(x, m, a); }
  static V add(V x, V y) { return _mm256_add_pd(x, y); }
  static V broadcast(double s) { return _mm256_set1_pd(s); }
};
#endif
#ifdef __AVX512F__
struct Fma8 {
  using V = __m512d;
  static constexpr int lanes = 8;
  static V fma(V x, V m, V a) { return _mm512_fmadd_pd(x, m, a); }
  static V add(V x, V y) { return _mm512_add_pd(x, y); }
  static V broadcast(double s) { return _mm512_set1_pd(s); }
};
#endif

template <class Lanes>
void fma_throughput(benchmark::State& state, int threads) {
  const ScopedThreads guard(threads);
  double sink = 0.0;
  for (auto _ : state) {
#pragma omp parallel reduction(+ : sink)
    sink += fma_sweeps<Lanes>(kFmaSweeps, omp_get_thread_num());
    benchmark::DoNotOptimize(sink);
  }
  state.counters["flops_per_s"] = per_second(2.0 * Lanes::lanes * kChains * static_cast<double>(kFmaSweeps) * threads);
}

constexpr std::size_t kTriadElements = std::size_t{1} << 23;  // 64 MiB per array

void triad(benchmark::State& state, int threads) {
  const ScopedThreads guard(threads);
  // Uninitialised, so that the first touch below places each page with the
  // thread that streams it (the same static split as the timed loop).
  const auto column = [] {
    return std::unique_ptr<double[], decltype(&std::free)>(
        static_cast<double*>(std::aligned_alloc(64, kTriadElements * sizeof(double))), &std::free);
  };
  const auto a_column = column(), b_column = column(), c_column = column();
  double* const a = a_column.get();
  const double* const b = b_column.get();
  const double* const c = c_column.get();
  if (a == nullptr || b == nullptr || c == nullptr) {
    state.SkipWithError("triad: cannot allocate three 64 MiB arrays");
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < kTriadElements; ++i) {
    a[i] = 0.0;
    b_column[i] = 1.0;
    c_column[i] = 2.0;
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
