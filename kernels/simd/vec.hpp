#pragma once
// N doubles (or 2 N floats) in one register (GCC/Clang vector extensions),
// with the operations the pair formulas use, so that kernels/pair_formulas.hpp runs unchanged on a
// block of N pairs. The scalar overloads of select() beside them keep the
// same formulas plain for the reference path.
//
// Why by hand: GCC 12 vectorises the omp simd pair loop with gathers it
// emulates by scalar loads and inserts, about half of that loop's time
// (docs/performance.md). With N pairs in a Vec<N>, a block's x, y, z and psi
// come in as N 32-byte records and one transpose (load_transposed()).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace molten::simd {

template <int N, typename T = double>
struct Raw;
template <>
struct Raw<4, double> {
  using type = double __attribute__((vector_size(32)));
  using mask = std::int64_t __attribute__((vector_size(32)));
};
// Eight doubles in one 512-bit register: the double rows under AVX-512.
template <>
struct Raw<8, double> {
  using type = double __attribute__((vector_size(64)));
  using mask = std::int64_t __attribute__((vector_size(64)));
};
// Eight floats in one 256-bit register: the pair arithmetic of the
// mixed-precision rows without AVX-512 (two blocks of four pairs at once),
// and the halves narrow<8>() joins.
template <>
struct Raw<8, float> {
  using type = float __attribute__((vector_size(32)));
  using mask = std::int32_t __attribute__((vector_size(32)));
};
// Sixteen floats in one 512-bit register: the mixed rows under AVX-512 (two
// blocks of eight pairs at once).
template <>
struct Raw<16, float> {
  using type = float __attribute__((vector_size(64)));
  using mask = std::int32_t __attribute__((vector_size(64)));
};
// Four floats: only the halves narrow<4>() joins.
template <>
struct Raw<4, float> {
  using type = float __attribute__((vector_size(16)));
  using mask = std::int32_t __attribute__((vector_size(16)));
};

// Lanes all-ones where true, all-zeros where false (a vector comparison's result).
template <int N, typename T = double>
struct Mask {
  typename Raw<N, T>::mask m;
};

template <int N, typename T = double>
struct Vec {
  using RawVec = typename Raw<N, T>::type;
  RawVec v;

  Vec() = default;
  // Implicit from a scalar (broadcast), so R(0), R(1) and scalar * Vec read
  // in the pair formulas as they do for double. A float Vec rounds the
  // double once, as the scalar float formulas do.
  Vec(double s) : v(RawVec{} + static_cast<T>(s)) {}  // NOLINT(google-explicit-constructor)
  explicit Vec(RawVec r) : v(r) {}

  Vec& operator+=(Vec o) {
    v += o.v;
    return *this;
  }
  Vec& operator-=(Vec o) {
    v -= o.v;
    return *this;
  }
  Vec& operator*=(Vec o) {
    v *= o.v;
    return *this;
  }

  // Hidden friends, so that a double on either side converts (2.0 / v).
  friend Vec operator+(Vec a, Vec b) { return Vec(a.v + b.v); }
  friend Vec operator-(Vec a, Vec b) { return Vec(a.v - b.v); }
  friend Vec operator*(Vec a, Vec b) { return Vec(a.v * b.v); }
  friend Vec operator/(Vec a, Vec b) { return Vec(a.v / b.v); }
  friend Vec operator-(Vec a) { return Vec(-a.v); }
  friend Mask<N, T> operator<(Vec a, Vec b) { return {a.v < b.v}; }
  friend Mask<N, T> operator>(Vec a, Vec b) { return {a.v > b.v}; }
};

using Vec8f = Vec<8, float>;
using Vec16f = Vec<16, float>;

template <int N, typename T>
inline Mask<N, T> operator&(Mask<N, T> a, Mask<N, T> b) { return {a.m & b.m}; }


// a where the mask is set, b elsewhere: the vector form of `m ? a : b`.
template <int N, typename T>
inline Vec<N, T> select(Mask<N, T> m, Vec<N, T> a, Vec<N, T> b) { return Vec<N, T>(m.m ? a.v : b.v); }
inline double select(bool m, double a, double b) { return m ? a : b; }
inline float select(bool m, float a, float b) { return m ? a : b; }

// a < b ? a : b and a > b ? a : b, lane by lane (where the comparison is
// false, with a NaN or equal values, the result is b), with scalar twins
// below. GCC 12 writes the vector conditional as a compare and a blend;
// vminpd / vmaxpd and vminps / vmaxps are that operation in one instruction,
// on 256-bit registers with AVX and on 512-bit ones with AVX-512. Any other
// width or build keeps the conditional. The 512-bit forms are the masked
// intrinsics with every lane set: GCC 12 warns on _mm512_min_pd's undefined
// source, and clang lacks the GCC builtin it wraps.
template <int N, typename T>
inline Vec<N, T> min(Vec<N, T> a, Vec<N, T> b) {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, float>);
  [[maybe_unused]] constexpr bool is_double = std::is_same_v<T, double>;  // unused where neither AVX form exists
#ifdef __AVX512F__
  if constexpr (sizeof(a.v) == 64 && is_double) return Vec<N, T>(_mm512_mask_min_pd(a.v, 0xff, a.v, b.v));
  if constexpr (sizeof(a.v) == 64 && !is_double) return Vec<N, T>(_mm512_mask_min_ps(a.v, 0xffff, a.v, b.v));
#endif
#ifdef __AVX__
  if constexpr (sizeof(a.v) == 32 && is_double) return Vec<N, T>(__builtin_ia32_minpd256(a.v, b.v));
  if constexpr (sizeof(a.v) == 32 && !is_double) return Vec<N, T>(__builtin_ia32_minps256(a.v, b.v));
#endif
  return Vec<N, T>(a.v < b.v ? a.v : b.v);
}
template <int N, typename T>
inline Vec<N, T> max(Vec<N, T> a, Vec<N, T> b) {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, float>);
  [[maybe_unused]] constexpr bool is_double = std::is_same_v<T, double>;  // unused where neither AVX form exists
#ifdef __AVX512F__
  if constexpr (sizeof(a.v) == 64 && is_double) return Vec<N, T>(_mm512_mask_max_pd(a.v, 0xff, a.v, b.v));
  if constexpr (sizeof(a.v) == 64 && !is_double) return Vec<N, T>(_mm512_mask_max_ps(a.v, 0xffff, a.v, b.v));
#endif
#ifdef __AVX__
  if constexpr (sizeof(a.v) == 32 && is_double) return Vec<N, T>(__builtin_ia32_maxpd256(a.v, b.v));
  if constexpr (sizeof(a.v) == 32 && !is_double) return Vec<N, T>(__builtin_ia32_maxps256(a.v, b.v));
#endif
  return Vec<N, T>(a.v > b.v ? a.v : b.v);
}
inline double min(double a, double b) { return a < b ? a : b; }
inline double max(double a, double b) { return a > b ? a : b; }
inline float min(float a, float b) { return a < b ? a : b; }
inline float max(float a, float b) { return a > b ? a : b; }

template <int N, typename T>
inline Vec<N, T> sqrt(Vec<N, T> a) {
  Vec<N, T> r;
  for (int l = 0; l < N; ++l) r.v[l] = std::sqrt(a.v[l]);
  return r;
}

// Round to the nearest integer, ties to even (std::nearbyint in the default
// rounding mode): the minimum-image shift.
template <int N>
inline Vec<N> round_nearest(Vec<N> a) {
  Vec<N> r;
  for (int l = 0; l < N; ++l) r.v[l] = std::nearbyint(a.v[l]);
  return r;
}

// The lanes' sum in a fixed tree: lane l with lane l + N/2, and so on down.
template <int N, typename T>
inline T horizontal_sum(Vec<N, T> a) {
  T s[N];
  for (int l = 0; l < N; ++l) s[l] = a.v[l];
  for (int w = N / 2; w >= 1; w /= 2) {
    for (int l = 0; l < w; ++l) s[l] += s[l + w];
  }
  return s[0];
}

// Lanes whose index is below `live` (0 to N): the live pairs of a row's last block.
template <int N>
inline Mask<N> first_lanes(std::uint32_t live) {
  typename Raw<N>::mask lane;
  for (int l = 0; l < N; ++l) lane[l] = l;
  return {lane < static_cast<std::int64_t>(live)};
}

namespace detail {
// Two vectors of N lanes as one of 2 N (a in the low lanes), and lanes
// [offset, offset + N) of one: each a single shuffle.
template <typename V, std::size_t... I>
inline auto join(V a, V b, std::index_sequence<I...>) {
  return __builtin_shufflevector(a, b, I..., (I + sizeof...(I))...);
}
template <std::size_t offset, typename V, std::size_t... I>
inline auto part(V f, std::index_sequence<I...>) {
  return __builtin_shufflevector(f, f, (I + offset)...);
}
}  // namespace detail

// Two blocks of N doubles as one of 2 N floats (lo in lanes 0 to N - 1), each
// lane rounded once, and back: where the mixed-precision rows change precision.
template <int N>
inline Vec<2 * N, float> narrow(Vec<N> lo, Vec<N> hi) {
  using F = typename Raw<N, float>::type;
  return Vec<2 * N, float>(detail::join(__builtin_convertvector(lo.v, F), __builtin_convertvector(hi.v, F),
                                        std::make_index_sequence<N>{}));
}
template <int N>
inline void widen(Vec<2 * N, float> f, Vec<N>& lo, Vec<N>& hi) {
  using D = typename Raw<N>::type;
  lo = Vec<N>(__builtin_convertvector(detail::part<0>(f.v, std::make_index_sequence<N>{}), D));
  hi = Vec<N>(__builtin_convertvector(detail::part<N>(f.v, std::make_index_sequence<N>{}), D));
}

// Element l of column `col` at index j[l], for columns that have no record.
template <int N>
inline Vec<N> gather(const double* col, const std::uint32_t* j) {
  Vec<N> r;
  for (int l = 0; l < N; ++l) r.v[l] = col[j[l]];
  return r;
}

// N 32-byte records {a, b, c, d} at indices j[0..N), transposed into the
// vectors of their a, b, c and d fields. Always inlined: GCC 12 left the
// 8-record form out of line in the force-only rows, whose kernel then ran
// 5-12 % slower, depending on what else shared the kernel's parallel region
// (docs/performance.md, "Fewer regions and passes in the step").
template <int N>
inline void load_transposed(const double* records, const std::uint32_t* j, Vec<N>& a, Vec<N>& b, Vec<N>& c,
                            Vec<N>& d);

// Four records: 4 loads and 8 shuffles.
template <>
__attribute__((always_inline)) inline void load_transposed<4>(const double* records, const std::uint32_t* j,
                                                              Vec<4>& a, Vec<4>& b, Vec<4>& c, Vec<4>& d) {
  using R = Raw<4>::type;
  R r[4];
  for (int l = 0; l < 4; ++l) __builtin_memcpy(&r[l], records + 4 * static_cast<std::size_t>(j[l]), sizeof(R));
  const R t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 2, 6);  // a0 a1 c0 c1
  const R t1 = __builtin_shufflevector(r[0], r[1], 1, 5, 3, 7);  // b0 b1 d0 d1
  const R t2 = __builtin_shufflevector(r[2], r[3], 0, 4, 2, 6);  // a2 a3 c2 c3
  const R t3 = __builtin_shufflevector(r[2], r[3], 1, 5, 3, 7);  // b2 b3 d2 d3
  a = Vec<4>(__builtin_shufflevector(t0, t2, 0, 1, 4, 5));
  b = Vec<4>(__builtin_shufflevector(t1, t3, 0, 1, 4, 5));
  c = Vec<4>(__builtin_shufflevector(t0, t2, 2, 3, 6, 7));
  d = Vec<4>(__builtin_shufflevector(t1, t3, 2, 3, 6, 7));
}

// Eight records: joined in pairs (0 with 2, 1 with 3, 4 with 6, 5 with 7)
// into four 512-bit registers, interleaved within their 128-bit lanes, then
// gathered by whole 128-bit lanes: 8 loads, 4 joins and 8 shuffles, none of
// them a two-register permute (vpermt2pd), which ran 1-7 % slower (docs/performance.md).
template <>
__attribute__((always_inline)) inline void load_transposed<8>(const double* records, const std::uint32_t* j,
                                                              Vec<8>& a, Vec<8>& b, Vec<8>& c, Vec<8>& d) {
  using R4 = Raw<4>::type;
  using R = Raw<8>::type;
  R4 r[8];
  for (int l = 0; l < 8; ++l) __builtin_memcpy(&r[l], records + 4 * static_cast<std::size_t>(j[l]), sizeof(R4));
  constexpr auto four = std::make_index_sequence<4>{};
  const R z02 = detail::join(r[0], r[2], four);  // a0 b0 c0 d0 a2 b2 c2 d2
  const R z13 = detail::join(r[1], r[3], four);
  const R z46 = detail::join(r[4], r[6], four);
  const R z57 = detail::join(r[5], r[7], four);
  const R t0 = __builtin_shufflevector(z02, z13, 0, 8, 2, 10, 4, 12, 6, 14);  // a0 a1 c0 c1 a2 a3 c2 c3
  const R t1 = __builtin_shufflevector(z02, z13, 1, 9, 3, 11, 5, 13, 7, 15);  // b0 b1 d0 d1 b2 b3 d2 d3
  const R t2 = __builtin_shufflevector(z46, z57, 0, 8, 2, 10, 4, 12, 6, 14);  // a4 a5 c4 c5 a6 a7 c6 c7
  const R t3 = __builtin_shufflevector(z46, z57, 1, 9, 3, 11, 5, 13, 7, 15);  // b4 b5 d4 d5 b6 b7 d6 d7
  // Whole 128-bit lanes of two registers: one vshuff64x2 each.
  a = Vec<8>(__builtin_shufflevector(t0, t2, 0, 1, 4, 5, 8, 9, 12, 13));
  b = Vec<8>(__builtin_shufflevector(t1, t3, 0, 1, 4, 5, 8, 9, 12, 13));
  c = Vec<8>(__builtin_shufflevector(t0, t2, 2, 3, 6, 7, 10, 11, 14, 15));
  d = Vec<8>(__builtin_shufflevector(t1, t3, 2, 3, 6, 7, 10, 11, 14, 15));
}

}  // namespace molten::simd
