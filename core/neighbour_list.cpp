#include "neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "aligned_buffer.hpp"
#include "block_claims.hpp"
#include "streaming_pass.hpp"

namespace molten {

NeighbourList::NeighbourList(double cutoff, NeighbourSettings settings) : cutoff_(cutoff), settings_(settings) {
  if (!(cutoff > 0.0)) throw std::invalid_argument("neighbour list: cutoff must be positive");
  if (!(settings.skin >= 0.0)) throw std::invalid_argument("neighbour list: skin must be >= 0");
  if (settings.reorder_every < 0) throw std::invalid_argument("neighbour list: reorder_every must be >= 0");
}

bool NeighbourList::needs_rebuild(const ParticleStore& store) const {
  const std::size_t n = store.size();
  if (builds_ == 0 || n != x0_.size()) return true;
  const double limit2 = 0.25 * settings_.skin * settings_.skin;
  const double *x = store.x.data(), *y = store.y.data(), *z = store.z.data();
  int moved = 0;
  // The raw displacement, no minimum image: positions are wrapped only at a
  // build, and a jump by a box length must rebuild too, since the rows that
  // wraps() leaves unmarked take x_j - x_i without an image.
#pragma omp parallel for schedule(static) reduction(| : moved) if(streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - x0_[i], dy = y[i] - y0_[i], dz = z[i] - z0_[i];
    // A NaN displacement compares false and so is left to the integrator's check.
    moved |= static_cast<int>(dx * dx + dy * dy + dz * dz > limit2);
  }
  return moved != 0;
}

bool NeighbourList::update(ParticleStore& store, const Box& box) {
  if (!needs_rebuild(store)) return false;
  build(store, box);
  return true;
}

void NeighbourList::build(ParticleStore& store, const Box& box) {
  box.require_minimum_image(range());
  const std::size_t n = store.size();
  if (n > UINT32_MAX) throw std::length_error("neighbour list: more than 2^32 - 1 particles");
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic(a)) continue;
    double* c = a == 0 ? store.x.data() : a == 1 ? store.y.data() : store.z.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) c[i] = box.wrap(c[i], a);
  }

  if (settings_.reorder_every > 0 && builds_ % settings_.reorder_every == 0) {
    grid_.build(store.x.data(), store.y.data(), store.z.data(), n, store.id.data(), box, range());
    store.permute(grid_.cell_order());
  }
  build_lists(store.x.data(), store.y.data(), store.z.data(), n, store.id.data(), box);
  // The positions at this build, copied on the team from kStreamingParallelMin
  // particles: three serial copies were a few per cent of a two-thread build at
  // 256,000.
  x0_.resize(n);
  y0_.resize(n);
  z0_.resize(n);
  const double *x = store.x.data(), *y = store.y.data(), *z = store.z.data();
  double *x0 = x0_.data(), *y0 = y0_.data(), *z0 = z0_.data();
#pragma omp parallel for simd schedule(static) if(parallel : streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = x[i];
    y0[i] = y[i];
    z0[i] = z[i];
  }
  ++builds_;
}

void NeighbourList::restore(const ParticleStore& store, const Box& box, std::vector<double> x0,
                            std::vector<double> y0, std::vector<double> z0, long builds) {
  const std::size_t n = store.size();
  if (x0.size() != n || y0.size() != n || z0.size() != n) {
    throw std::invalid_argument("neighbour list: saved positions do not match the particle count");
  }
  box.require_minimum_image(range());
  build_lists(x0.data(), y0.data(), z0.data(), n, store.id.data(), box);
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
  builds_ = builds;
}

namespace {

// Particles per block of the list build: the unit the threads take (from
// either end, BlockClaims), small enough to balance clustered systems, large
// enough that a block's rows fill whole pages of its thread's buffer.
constexpr std::size_t kBlock = 512;
// The scan runs over a range in whole passes of this many lanes, masking those
// past its end: two registers of eight doubles, under AVX-512 and in the
// portable tile alike (GCC 12's vectorisation factor for it). A range is
// about 35 candidates (17 once its far cells are left out, on the lattice),
// and a scalar remainder loop of up to 15 had made the build 1.5 times slower.
constexpr std::size_t kScanLanes = 16;

// The cell-ordered arrays the scan reads, and the particle it lists.
struct Candidates {
  const double *x, *y, *z;
  const std::uint32_t* j;
};
struct Probe {
  double x, y, z;
  std::uint32_t i;
  double range2;
  const double (&L)[3];
  const double (&iL)[3];
};

#if defined(__AVX512F__)
// Bit t set: candidate k + t (t < 8) is within the range of p. The same
// operations, in the same order, as the portable Tile::kept below, so both
// keep the same candidates (the vector operators of GCC's __m512d contract as
// the scalar expression does). Without Wrap the minimum-image shift is left
// out, as there. Always inlined: GCC 12 kept the Wrap form out of line, a
// call per eight candidates (12 % of the build's samples).
template <bool Wrap>
[[gnu::always_inline]] inline __mmask8 near8(const Candidates& c, std::size_t k, const Probe& p) {
  __m512d dx = _mm512_loadu_pd(c.x + k) - _mm512_set1_pd(p.x);
  __m512d dy = _mm512_loadu_pd(c.y + k) - _mm512_set1_pd(p.y);
  __m512d dz = _mm512_loadu_pd(c.z + k) - _mm512_set1_pd(p.z);
  if constexpr (Wrap) {
    // std::nearbyint, lane by lane. The masked form, since GCC 12's unmasked
    // one warns of an uninitialised operand in its own header (GCC bug 105593).
    const auto nearbyint = [](__m512d v) {
      return _mm512_mask_roundscale_pd(v, 0xff, v, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC);
    };
    dx -= _mm512_set1_pd(p.L[0]) * nearbyint(dx * _mm512_set1_pd(p.iL[0]));
    dy -= _mm512_set1_pd(p.L[1]) * nearbyint(dy * _mm512_set1_pd(p.iL[1]));
    dz -= _mm512_set1_pd(p.L[2]) * nearbyint(dz * _mm512_set1_pd(p.iL[2]));
  }
  return _mm512_cmp_pd_mask(dx * dx + dy * dy + dz * dz, _mm512_set1_pd(p.range2), _CMP_LT_OS);
}

// Appends the candidates [lo, hi) within the range of p, other than p.i, to
// out in their order; returns how many. Sixteen at a time: their indices are
// compressed in a register and stored whole, so up to 16 entries past the
// count are written (the caller's room). Reads up to 15 candidates past hi,
// which the arrays' padding holds.
template <bool Wrap>
std::size_t scan_range(const Candidates& c, std::size_t lo, std::size_t hi, const Probe& p, std::uint32_t* out) {
  const __m512i self = _mm512_set1_epi32(static_cast<int>(p.i));
  std::size_t count = 0;
  for (std::size_t k = lo; k < hi; k += kScanLanes) {
    const std::size_t left = hi - k;
    const auto live = static_cast<__mmask16>(left >= kScanLanes ? 0xffffu : (1u << left) - 1u);
    const __m512i j = _mm512_loadu_si512(c.j + k);
    const auto near = static_cast<__mmask16>(near8<Wrap>(c, k, p) | near8<Wrap>(c, k + 8, p) << 8);
    const __mmask16 keep = live & near & _mm512_cmpneq_epi32_mask(j, self);
    _mm512_storeu_si512(out + count, _mm512_maskz_compress_epi32(keep, j));
    count += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(keep)));
  }
  return count;
}
#else
// Candidates whose distances are computed in one vectorised pass: one bit each.
constexpr std::size_t kTile = 64;
static_assert(kTile % kScanLanes == 0);

// m <= kTile consecutive candidates of the cell-ordered arrays.
struct Tile {
  const double *x, *y, *z;
  const std::uint32_t* j;
  std::size_t m;

  // Bit t set: candidate t is within the range of p and is not p.i. Without
  // Wrap the minimum-image shift is left out, for the rows
  // NeighbourList::wraps() leaves unmarked: the shift is exactly zero for
  // every candidate such a row could keep, and a candidate across a face (a
  // stencil that wraps) is farther than the range with or without it.
  template <bool Wrap>
  [[nodiscard]] std::uint64_t kept(const Probe& p) const {
    const double xi = p.x, yi = p.y, zi = p.z, range2 = p.range2;
    const double(&L)[3] = p.L;
    const double(&iL)[3] = p.iL;
    const std::size_t lanes = (m + kScanLanes - 1) / kScanLanes * kScanLanes;
    std::uint64_t bits = 0;
#pragma omp simd reduction(| : bits)
    for (std::size_t t = 0; t < lanes; ++t) {
      double dx = x[t] - xi, dy = y[t] - yi, dz = z[t] - zi;
      if constexpr (Wrap) {
        dx -= L[0] * std::nearbyint(dx * iL[0]);
        dy -= L[1] * std::nearbyint(dy * iL[1]);
        dz -= L[2] * std::nearbyint(dz * iL[2]);
      }
      const bool in_range = (dx * dx + dy * dy + dz * dz < range2) & (j[t] != p.i) & (t < m);
      bits |= static_cast<std::uint64_t>(in_range) << t;
    }
    return bits;
  }
};

// The portable scan: tiles of kTile candidates, the kept ones visited by their bits.
template <bool Wrap>
std::size_t scan_range(const Candidates& c, std::size_t lo, std::size_t hi, const Probe& p, std::uint32_t* out) {
  std::size_t count = 0;
  for (std::size_t k0 = lo; k0 < hi; k0 += kTile) {
    const Tile tile{c.x + k0, c.y + k0, c.z + k0, c.j + k0, std::min(kTile, hi - k0)};
    // Only the kept candidates are visited (on the lattice, about one in four
    // once the far cells are left out).
    for (std::uint64_t kept = tile.kept<Wrap>(p); kept != 0; kept &= kept - 1) {
      out[count++] = tile.j[std::countr_zero(kept)];
    }
  }
  return count;
}
#endif

// Uninitialised memory for a build. From a huge page up it is aligned to one
// and goes on transparent huge pages where the kernel offers them: faulting in
// a fresh 4 KiB page took 59 us on the benchmark VM, a 2 MiB page 50 times less
// per byte (docs/performance.md). Below that, it comes from the heap (rounded
// up to a huge page, each of a small scene's buffers was faulted in and zeroed
// 2 MiB at every build).
// A `Recurring::yes` buffer, asked for again at about the same size by the
// next build (the other threads' first segments), is a plain malloc aligned by
// hand and freed whole: glibc then serves the next request from its heap,
// already faulted in (up to its 32 MiB limit). An aligned_alloc'd block is
// freed short of its alignment lead, so it never raised glibc's mmap threshold
// past the next such request, and each build mapped and cleared it afresh
// (docs/performance.md).
enum class Recurring : bool { no, yes };
// Frees what the allocation returned, not the pointer it is handed: a Scratch
// is made only by scratch() below.
struct FreeDeleter {
  void* block = nullptr;
  void operator()(void*) const { std::free(block); }
};
template <class T>
using Scratch = std::unique_ptr<T[], FreeDeleter>;

template <class T>
Scratch<T> scratch(std::size_t n, Recurring recurring = Recurring::no) {
  const std::size_t used = std::max<std::size_t>(n * sizeof(T), 1);
  const std::size_t align = used < kHugePage ? kColumnAlignment : kHugePage;
  const std::size_t bytes = align_up(used, align);
  void* const block = recurring == Recurring::yes ? std::malloc(bytes + align - 1) : std::aligned_alloc(align, bytes);
  if (block == nullptr) throw std::bad_alloc();
  void* const p = reinterpret_cast<void*>(align_up(reinterpret_cast<std::uintptr_t>(block), align));
  if (align == kHugePage) advise_huge_pages(p, bytes);  // a hint: without huge pages the build is only slower
  return Scratch<T>(static_cast<T*>(p), FreeDeleter{block});
}

constexpr std::size_t kCacheLine = 64;
// The 27 cells of a stencil, padded so that the scan's test of their boxes
// runs in whole AVX-512 registers of doubles.
constexpr int kStencilSlots = 32;

// One thread's rows, appended block after block. Grows without
// value-initialisation: the scan writes the kept entries only (under AVX-512,
// whole blocks of 16, the caller's room past them).
// Cache-line aligned: the threads' buffers sit side by side in a vector, and
// each writes its size after every row, which on a shared line cost the scan
// on two threads a third of its speed (docs/performance.md).
class alignas(kCacheLine) RowBuffer {
 public:
  // Rows written straight into `storage` (the list's own, `capacity` entries)
  // until they outgrow it, then into fresh memory like any other buffer. The
  // storage does not count towards the segments' doubling: the rows that
  // outgrow it are few on a rebuild, and a segment the size of the whole list
  // would be allocated for them.
  void borrow(std::uint32_t* storage, std::size_t capacity) {
    base_ = storage;
    capacity_ = capacity;
  }
  // A first segment of `entries`, before any row, asked for again at the
  // next build.
  void reserve(std::size_t entries) {
    if (entries != 0) grow(entries, Recurring::yes);
  }
  void begin_block() { block_ = size_; }
  // Room for `extra` entries past the current block's rows: a row's
  // candidates plus the whole-vector stores' overrun. Where the segment has
  // less room, the row is scanned into the staging row and advance() places
  // it once its length is known: a row keeps far fewer entries than it has
  // candidates (42 of 318 on the lattice), so a segment, the list's storage
  // above all, is filled to within a row of its end before a new one is taken.
  std::uint32_t* reserve_tail(std::size_t extra) {
    if (size_ + extra <= capacity_) {
      staged_ = 0;
      return base_ + size_;
    }
    if (extra > stage_capacity_) {
      stage_ = scratch<std::uint32_t>(extra);
      stage_capacity_ = extra;
    }
    staged_ = extra;
    return stage_.get();
  }
  void advance(std::size_t count) {
    if (staged_ != 0) {
      if (size_ + count > capacity_) grow(staged_);
      std::copy_n(stage_.get(), count, base_ + size_);
    }
    size_ += count;
  }
  // The current block's rows, contiguous.
  [[nodiscard]] const std::uint32_t* block_rows() const { return base_ + block_; }
  [[nodiscard]] std::size_t block_entries() const { return size_ - block_; }

 private:
  // A new segment with room for `extra` more entries, as large as all before
  // it (the buffer doubles). Only the current block's rows move there; the
  // blocks before it stay where they are, uncopied.
  void grow(std::size_t extra, Recurring recurring = Recurring::no) {
    const std::size_t kept = size_ - block_;
    const std::size_t capacity = std::max(reserved_, kept + extra);
    reserved_ += capacity;
    segments_.push_back(scratch<std::uint32_t>(capacity, recurring));
    std::copy_n(base_ + block_, kept, segments_.back().get());
    base_ = segments_.back().get();
    capacity_ = capacity;
    size_ = kept;
    block_ = 0;
  }

  std::uint32_t* base_ = nullptr;
  std::size_t size_ = 0;   // entries in the current segment
  std::size_t block_ = 0;  // where the current block starts in it
  std::size_t capacity_ = 0;  // of the current segment
  std::size_t reserved_ = 0;  // of all segments
  std::vector<Scratch<std::uint32_t>> segments_;
  Scratch<std::uint32_t> stage_;
  std::size_t stage_capacity_ = 0;
  std::size_t staged_ = 0;  // the staged row's reservation; 0 while rows go in place
};

}  // namespace

void NeighbourList::build_lists(const double* x, const double* y, const double* z, std::size_t n,
                                const ParticleId* ids, const Box& box) {
  grid_.build(x, y, z, n, ids, box, range());
  const double range2 = range() * range();
  // A cell box at least this far is far (the scan): the distances the scan
  // keeps are below range2 within a few ulps, and 1e-12 lies far above that.
  const double limit = range2 * (1.0 + 1e-12);
  const double L[3] = {box.image_length(0), box.image_length(1), box.image_length(2)};
  const double iL[3] = {box.inverse_image_length(0), box.inverse_image_length(1), box.inverse_image_length(2)};
  const std::uint32_t* order = grid_.cell_order().data();

  // Coordinates and indices in cell order: a cell's candidates are contiguous,
  // so their distances are computed with unit-stride SIMD loads instead of
  // gathers. kScanLanes entries past n let a range's last pass read whole
  // vectors. The same pass finds the coordinates' extent, for the marks below.
  const Scratch<double> sx = scratch<double>(n + kScanLanes), sy = scratch<double>(n + kScanLanes),
                        sz = scratch<double>(n + kScanLanes);
  const Scratch<std::uint32_t> sj = scratch<std::uint32_t>(n + kScanLanes);
  double *px = sx.get(), *py = sy.get(), *pz = sz.get();
  std::uint32_t* pj = sj.get();
  const double inf = std::numeric_limits<double>::infinity();
  double x_min = inf, y_min = inf, z_min = inf, x_max = -inf, y_max = -inf, z_max = -inf;
#pragma omp parallel for schedule(static) reduction(min : x_min, y_min, z_min) reduction(max : x_max, y_max, z_max)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    px[k] = x[i];
    py[k] = y[i];
    pz[k] = z[i];
    pj[k] = i;
    x_min = std::min(x_min, x[i]), x_max = std::max(x_max, x[i]);
    y_min = std::min(y_min, y[i]), y_max = std::max(y_max, y[i]);
    z_min = std::min(z_min, z[i]), z_max = std::max(z_max, z[i]);
  }
  std::fill_n(px + n, kScanLanes, 0.0);
  std::fill_n(py + n, kScanLanes, 0.0);
  std::fill_n(pz + n, kScanLanes, 0.0);
  std::fill_n(pj + n, kScanLanes, 0u);
  const Candidates cand{px, py, pz, pj};

  // Each cell's bounding box, from the particles it holds (an empty cell's is
  // +inf..-inf): a cell whose box is farther from i than the range holds no
  // neighbour of i, and the scan leaves it out where it ends a range.
  const std::size_t ncell = grid_.cell_count();
  const Scratch<double> sbox = scratch<double>(6 * ncell);
  double* const box_lo[3] = {sbox.get(), sbox.get() + ncell, sbox.get() + 2 * ncell};
  double* const box_hi[3] = {sbox.get() + 3 * ncell, sbox.get() + 4 * ncell, sbox.get() + 5 * ncell};
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < ncell; ++c) {
    double lo[3] = {inf, inf, inf}, hi[3] = {-inf, -inf, -inf};
    const std::uint32_t cell = static_cast<std::uint32_t>(c);
    for (std::size_t k = grid_.cell_start(cell); k < grid_.cell_start(cell + 1); ++k) {
      lo[0] = std::min(lo[0], px[k]), hi[0] = std::max(hi[0], px[k]);
      lo[1] = std::min(lo[1], py[k]), hi[1] = std::max(hi[1], py[k]);
      lo[2] = std::min(lo[2], pz[k]), hi[2] = std::max(hi[2], pz[k]);
    }
    for (int a = 0; a < 3; ++a) box_lo[a][c] = lo[a], box_hi[a][c] = hi[a];
  }

  // Row i may need a periodic image before the next build only if i is within
  // the list range of a periodic face, where a neighbour may sit across it.
  // Otherwise each pair's raw |d| is below the range now and, positions being
  // wrapped only at a build and each end moving at most skin/2 (raw,
  // needs_rebuild), below range + skin <= L/2 until the next one: a zero shift.
  // Every row is marked along an axis shorter than that, or where a position
  // lies outside the box (a resumed build from another box). `slack` covers
  // round-off, in the range and in the coordinates.
  const double c_min[3] = {x_min, y_min, z_min}, c_max[3] = {x_max, y_max, z_max};
  double face_lo[3], face_hi[3];
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic(a)) {
      face_lo[a] = -inf, face_hi[a] = inf;
      continue;
    }
    const double lo = box.lo()[a], hi = box.hi()[a];
    const double slack = 1e-9 * range() + 1e-12 * (std::abs(lo) + std::abs(hi));
    const bool every_row = 0.5 * L[a] < range() + settings_.skin + slack || c_min[a] < lo - 0.5 * slack ||
                           c_max[a] > hi + 0.5 * slack;
    face_lo[a] = every_row ? inf : lo + range() + slack;
    face_hi[a] = every_row ? -inf : hi - range() - slack;
  }

  // One scan. Each row lists i's candidates in stencil order, ascending index
  // within a cell (the order the cell-ordered arrays hold them in), so a row
  // depends only on the positions, never on the blocks or the threads. Rows go
  // to per-thread buffers; counts to offsets_[i + 1]. Thread 0 takes the
  // blocks in order from the front and writes its rows straight into the
  // list's storage from the last build, which nothing reads during a build:
  // where the list keeps that storage (below) and thread 0's rows fit it,
  // they are already in place, and are neither copied nor written to fresh
  // pages (on two threads, about half the rows).
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  const std::size_t previous = pair_entries();
  std::vector<RowBuffer> buffers(static_cast<std::size_t>(omp_get_max_threads()));
  // Sized from the last build's list so that a rebuild seldom regrows them.
  for (std::size_t t = 1; t < buffers.size(); ++t) buffers[t].reserve(previous / buffers.size() + previous / 16);
  std::vector<const std::uint32_t*> block_rows(blocks);
  std::vector<std::size_t> block_base(blocks + 1, 0);
  BlockClaims claims(0, blocks);
  offsets_.assign(n + 1, 0);
  wraps_.resize(n);
  // Last, after every allocation that may throw before the scan.
  indices_.resize(indices_.capacity());  // no zero-fill (UninitialisedAllocator)
  buffers[0].borrow(indices_.data(), indices_.size());
#pragma omp parallel
  {
    const int thread = omp_get_thread_num();
    RowBuffer& rows = buffers[static_cast<std::size_t>(thread)];
    // The stencil of i's cell, one slot per cell: its box and where its
    // particles lie in the cell-ordered arrays. Adjacent cells of the sorted
    // stencil merge into one range (a row of the grid is three cells): a range
    // is a set of slots, contiguous in the arrays.
    std::array<std::uint32_t, 27> cells;
    alignas(kCacheLine) double slot_lo[3][kStencilSlots], slot_hi[3][kStencilSlots];
    std::array<std::size_t, 27> slot_start, slot_end;
    std::array<std::uint32_t, 27> range_slots;
    int nranges = 0;
    std::size_t candidates = 0;
    std::uint32_t ranges_cell = UINT32_MAX;
    for (std::size_t b; (b = claims.take(thread == 0, blocks)) < blocks;) {
      rows.begin_block();
      const std::size_t last = std::min(n, (b + 1) * kBlock);
      for (std::size_t i = b * kBlock; i < last; ++i) {
        const std::uint32_t c = grid_.cell_of(i);
        if (c != ranges_cell) {  // neighbours in the store are mostly in the same cell
          const int nc = grid_.stencil(c, cells);
          nranges = 0;
          candidates = 0;
          for (int s = 0; s < kStencilSlots; ++s) {
            for (int a = 0; a < 3; ++a) {
              slot_lo[a][s] = s < nc ? box_lo[a][cells[s]] : inf;
              slot_hi[a][s] = s < nc ? box_hi[a][cells[s]] : -inf;
            }
          }
          for (int s = 0; s < nc; ++s) {
            slot_start[s] = grid_.cell_start(cells[s]);
            slot_end[s] = grid_.cell_start(cells[s] + 1);
            if (nranges > 0 && slot_end[s - 1] == slot_start[s]) {
              range_slots[nranges - 1] |= std::uint32_t{1} << s;
            } else {
              range_slots[nranges++] = std::uint32_t{1} << s;
            }
            candidates += slot_end[s] - slot_start[s];
          }
          ranges_cell = c;
        }
        const double xi = x[i], yi = y[i], zi = z[i];
        const double p[3] = {xi, yi, zi};
        // inner[a]: i is farther than the range from every periodic face along
        // a (or a is open), so a neighbour's raw distance along a is its
        // minimum-image one (the marks above); along the other axes the box
        // distance is taken as zero. A cell at `limit` or beyond is far.
        bool inner[3];
        for (int a = 0; a < 3; ++a) inner[a] = (p[a] >= face_lo[a]) & (p[a] <= face_hi[a]);
        const bool wrap = !(inner[0] & inner[1] & inner[2]);
        std::uint32_t far_cells = 0;
#pragma omp simd reduction(| : far_cells)
        for (int s = 0; s < kStencilSlots; ++s) {
          double d2 = 0.0;
          for (int a = 0; a < 3; ++a) {
            const double g = std::max(std::max(slot_lo[a][s] - p[a], p[a] - slot_hi[a][s]), 0.0);
            d2 += inner[a] ? g * g : 0.0;
          }
          far_cells |= static_cast<std::uint32_t>(d2 >= limit) << s;
        }
        const Probe probe{xi, yi, zi, static_cast<std::uint32_t>(i), range2, L, iL};
        std::uint32_t* out = rows.reserve_tail(candidates + kScanLanes);  // the AVX-512 scan's whole stores
        std::size_t count = 0;
        for (int r = 0; r < nranges; ++r) {
          // The range without its far cells at either end: the scan still
          // sees its candidates in the arrays' order.
          const std::uint32_t near_cells = range_slots[r] & ~far_cells;
          if (near_cells == 0) continue;
          const std::size_t lo = slot_start[std::countr_zero(near_cells)],
                            hi = slot_end[31 - std::countl_zero(near_cells)];
          count += wrap ? scan_range<true>(cand, lo, hi, probe, out + count)
                        : scan_range<false>(cand, lo, hi, probe, out + count);
        }
        rows.advance(count);
        offsets_[i + 1] = count;
        wraps_[i] = static_cast<std::uint8_t>(wrap);
      }
      block_rows[b] = rows.block_rows();
      block_base[b + 1] = rows.block_entries();
    }
  }
  for (std::size_t b = 0; b < blocks; ++b) block_base[b + 1] += block_base[b];
  const std::size_t total = block_base[blocks];

  // Storage reused while it fits with at most 1/16 more unused, so that a
  // list that shrank gives its memory back. A list that outgrew its storage
  // gets 1/32 headroom, so that a slowly growing list reallocates rarely, and
  // a first build 1/64: a settling block's first rebuild lists a few more
  // pairs (0.02 % on the standard workload), and reallocating for them wrote
  // the whole list to fresh pages, which at 8,000,000 particles made that
  // rebuild take twice as long (docs/performance.md). A list that shrank is
  // stored exactly.
  const std::size_t capacity = indices_.capacity(), entries = total + kRowOverread;
  // Only thread 0 writes into the old storage, from block 0 on, until its rows
  // outgrow it: some block's rows are there exactly when block 0's are.
  const bool reads_old = blocks > 0 && block_rows[0] == indices_.data();
  decltype(indices_) old;
  if (entries > capacity || capacity - entries > total / 16) {
    // The old rows go before the new ones come, unless thread 0's are among
    // them: then they go once copied.
    if (reads_old) {
      old.swap(indices_);
    } else {
      decltype(indices_)().swap(indices_);
    }
    indices_.reserve(entries + (capacity == 0 ? total / 64 : entries > capacity ? total / 32 : 0));
    advise_huge_pages(indices_.data(), indices_.capacity() * sizeof(std::uint32_t));
  }
  // No zero-fill (UninitialisedAllocator): the loop below writes [0, total)
  // but for thread 0's blocks already there, and is the first touch of fresh
  // pages, spread over the team. Thread 0's rows end at or before total.
  indices_.resize(entries);
  std::fill_n(indices_.data() + total, kRowOverread, 0u);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t last = std::min(n, (b + 1) * kBlock);
    std::size_t offset = block_base[b];
    for (std::size_t i = b * kBlock; i < last; ++i) {
      offset += offsets_[i + 1];
      offsets_[i + 1] = offset;
    }
    std::uint32_t* const to = indices_.data() + block_base[b];
    if (block_rows[b] != to) std::copy_n(block_rows[b], block_base[b + 1] - block_base[b], to);
  }
}

std::size_t NeighbourList::bytes() const {
  return grid_.bytes() + offsets_.capacity() * sizeof(std::size_t) + indices_.capacity() * sizeof(std::uint32_t) +
         wraps_.capacity() * sizeof(std::uint8_t) +
         (x0_.capacity() + y0_.capacity() + z0_.capacity()) * sizeof(double);
}

}  // namespace molten
