#pragma once
// A fixed-alignment, padded array: the storage behind every particle column.

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

namespace molten {

// Columns start on a cache line and a full AVX-512 vector.
inline constexpr std::size_t kColumnAlignment = 64;

// A transparent huge page: 2 MiB on x86-64.
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

// v rounded up, or down, to a multiple of align, a power of two.
constexpr std::uintptr_t align_up(std::uintptr_t v, std::size_t align) { return (v + align - 1) & ~(align - 1); }
constexpr std::uintptr_t align_down(std::uintptr_t v, std::size_t align) { return v & ~(align - 1); }

// Asks for 2 MiB pages over the whole 2 MiB pages inside [p, p + bytes): a
// fresh 4 KiB page took 59 us to fault in on the benchmark VM, a 2 MiB page 50
// times less per byte (docs/performance.md), and a 10-million-particle store
// faults in a gigabyte. A hint: where the kernel declines, nothing changes.
inline void advise_huge_pages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = align_up(start, kHugePage);
  const std::uintptr_t end = align_down(start + bytes, kHugePage);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// Elements of T that fill one 64-byte line; capacities are rounded up to it so
// a SIMD loop may run over the padding without a scalar remainder.
template <class T>
inline constexpr std::size_t kPadElements = kColumnAlignment / sizeof(T);

template <class T>
constexpr std::size_t padded_size(std::size_t n) {
  return (n + kPadElements<T> - 1) / kPadElements<T> * kPadElements<T>;
}

// Owns `capacity()` >= size() elements, a whole number of cache lines; growth is
// geometric so appending particles one by one stays O(N). Every element past
// size() is zero; kernels never read them as particles.
template <class T>
class AlignedBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "columns hold plain numbers");

 public:
  AlignedBuffer() = default;
  explicit AlignedBuffer(std::size_t n) { resize(n); }
  AlignedBuffer(const AlignedBuffer& other) { *this = other; }
  AlignedBuffer(AlignedBuffer&&) noexcept = default;
  AlignedBuffer& operator=(AlignedBuffer&&) noexcept = default;
  AlignedBuffer& operator=(const AlignedBuffer& other) {
    if (this != &other) {
      resize(other.size_);
      if (other.size_ != 0) std::memcpy(data_.get(), other.data_.get(), other.size_ * sizeof(T));
    }
    return *this;
  }

  // Keeps the first min(size(), n) elements; new elements are zero.
  void resize(std::size_t n) {
    if (n > capacity_) {
      const std::size_t cap = std::max(padded_size<T>(n), 2 * capacity_);
      Storage fresh(allocate(cap));
      std::memset(static_cast<void*>(fresh.get()), 0, cap * sizeof(T));
      if (size_ != 0) std::memcpy(fresh.get(), data_.get(), std::min(size_, n) * sizeof(T));
      data_ = std::move(fresh);
      capacity_ = cap;
    } else if (n < size_) {
      std::memset(static_cast<void*>(data_.get() + n), 0, (size_ - n) * sizeof(T));
    }
    size_ = n;
  }

  void fill(T value) {
    for (std::size_t i = 0; i < size_; ++i) data_[i] = value;
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] T* data() { return data_.get(); }
  [[nodiscard]] const T* data() const { return data_.get(); }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  [[nodiscard]] std::span<T> span() { return {data_.get(), size_}; }
  [[nodiscard]] std::span<const T> span() const { return {data_.get(), size_}; }
  T* begin() { return data_.get(); }
  T* end() { return data_.get() + size_; }
  const T* begin() const { return data_.get(); }
  const T* end() const { return data_.get() + size_; }

 private:
  struct Free {
    void operator()(T* p) const { ::operator delete[](p, std::align_val_t{kColumnAlignment}); }
  };
  using Storage = std::unique_ptr<T[], Free>;

  static T* allocate(std::size_t n) {
    T* p = static_cast<T*>(::operator new[](n * sizeof(T), std::align_val_t{kColumnAlignment}));
    advise_huge_pages(p, n * sizeof(T));  // before the first touch (resize's memset)
    return p;
  }

  Storage data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace molten
