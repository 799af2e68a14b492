#pragma once
// Counts heap allocations made by the current thread while a guard is alive: include in ONE
// test translation unit (it replaces the global operator new).

#include <cstddef>
#include <cstdlib>
#include <new>

namespace boomgov::testing {

inline thread_local bool counting = false;
inline thread_local std::size_t allocations = 0;

struct CountAllocations {
  CountAllocations() {
    allocations = 0;
    counting = true;
  }
  ~CountAllocations() { counting = false; }
  std::size_t count() const { return allocations; }
};

}  // namespace boomgov::testing

// GCC 12 inlines std::string's sized delete into callers and then sees free() on what it takes
// for operator new's pointer (-Wmismatched-new-delete): both are ours and pair malloc with free.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (boomgov::testing::counting) ++boomgov::testing::allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow family too (std::stable_sort's temporary buffer uses it): a replaced plain delete
// freeing the sanitizer's own nothrow new is an alloc-dealloc mismatch under ASan.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (boomgov::testing::counting) ++boomgov::testing::allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
