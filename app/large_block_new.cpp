// The ossa program's global operator new and delete: blocks of 2 MiB or more get
// a mapping of their own in transparent huge pages (ossa/core/large_pages.hpp);
// everything else is malloc's, as before.
//
// Why: importing a large file touches tens of MiB of fresh memory (the meshes,
// the parsed number arrays, the influence lists), and on this project's VMs each
// 4 KiB page's first-touch fault costs several microseconds: they were about half
// of `ossa inspect large_polylist.dae`'s CPU time (docs/performance.md, "Large
// blocks in huge pages"). glibc can do the same for all of malloc, but only when
// the environment sets GLIBC_TUNABLES before the process starts. Frames allocate
// nothing (RenderAlloc.*), so this only changes imports. Only the program does it:
// the library leaves the process's allocator alone.
//
// Not in sanitizer builds: there ASan's own operator new keeps its checks.
#if !defined(__SANITIZE_ADDRESS__)
#include <cstdlib>
#include <new>

#include "ossa/core/large_pages.hpp"

namespace {

void* allocate(std::size_t n) noexcept {
  if (n >= ossa::kLargePageBlock)
    if (void* p = ossa::allocateLargePages(n)) return p;
  return std::malloc(n ? n : 1);
}

void* allocateAligned(std::size_t n, std::align_val_t al) noexcept {
  const auto a = static_cast<std::size_t>(al);
  if (n >= ossa::kLargePageBlock && a <= ossa::kLargePageBlock)
    if (void* p = ossa::allocateLargePages(n)) return p;
  void* p = nullptr;
  return posix_memalign(&p, a < sizeof(void*) ? sizeof(void*) : a, n ? n : 1) == 0 ? p : nullptr;
}

void release(void* p) noexcept {
  if (!ossa::freeLargePages(p)) std::free(p);
}

}  // namespace

void* operator new(std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = allocateAligned(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = allocateAligned(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return allocateAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return allocateAligned(n, a); }

void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
#endif  // !__SANITIZE_ADDRESS__
