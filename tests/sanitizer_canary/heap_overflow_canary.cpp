// A planted heap-buffer overflow: one element written past the end of an
// array. scripts/sanitize.sh asan requires AddressSanitizer to report it before
// it trusts a clean run of the suite. Built only in the asan preset; never part
// of the test suite.

#include <cstdio>

int main(int argc, char**) {
  // argc is 1: four elements, and a[4] is one past the end. Sizes from argc keep
  // the compiler (and UBSan's object-size check) from seeing it, so the report
  // is AddressSanitizer's; volatile keeps the store that nothing reads.
  int* a = new int[argc + 3]();
  static_cast<volatile int*>(a)[argc + 3] = 1;
  std::printf("heap_overflow_canary: %d\n", a[0]);
  delete[] a;
  return 0;
}
