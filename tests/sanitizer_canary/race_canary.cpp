// A planted data race: two OpenMP threads add to one shared double with no
// reduction, atomic or lock. scripts/sanitize.sh tsan requires ThreadSanitizer
// to report it before it trusts a race-free run of the real tests; a canary
// that runs clean means the setup (clang, libomp, Archer) would miss races.
// Built only in the tsan preset; never part of the test suite.

#include <omp.h>

#include <cstdio>

int main() {
  double sum = 0.0;
  int threads = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    threads = omp_get_num_threads();
#pragma omp for
    for (int i = 0; i < 100000; ++i) sum += 1.0;  // the race
  }
  std::printf("race_canary: %d threads, sum %g\n", threads, sum);
  // With one thread there is no race to find: the canary would prove nothing.
  return threads == 2 ? 0 : 2;
}
