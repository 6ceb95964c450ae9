#pragma once
// std::allocator, except that a value-initialising construct (what
// std::vector::resize(n) calls for each new element) leaves a trivial T
// uninitialised. For arrays that a parallel pass fills completely right after
// they grow: std::vector's zero-fill would otherwise write every element once
// more, on one thread, and be the first touch of each fresh page, so that one
// thread faults in the whole array before the team writes it.

#include <memory>
#include <type_traits>
#include <utility>

namespace molten {

template <class T>
class UninitialisedAllocator : public std::allocator<T> {
 public:
  static_assert(std::is_trivially_default_constructible_v<T>, "only trivial elements may stay uninitialised");
  using value_type = T;

  UninitialisedAllocator() noexcept = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}  // NOLINT: converting, as std::allocator

  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialisation: no value written
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

}  // namespace molten
