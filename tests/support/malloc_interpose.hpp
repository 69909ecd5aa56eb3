#pragma once
// malloc, calloc, realloc, memalign, aligned_alloc, posix_memalign and operator new,
// defined to forward to glibc's __libc_* entry points after calling allocNote(caller),
// where caller is the return address of the allocation call. Include it in exactly one
// translation unit of a program (or preloaded library), after declaring
//   void allocNote(const void* caller);
// in the global namespace. Used by the allocation counters in tests/alloc.
#include <cerrno>
#include <cstddef>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  allocNote(__builtin_return_address(0));
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) noexcept {
  allocNote(__builtin_return_address(0));
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) noexcept {
  allocNote(__builtin_return_address(0));
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  allocNote(__builtin_return_address(0));
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  allocNote(__builtin_return_address(0));
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  allocNote(__builtin_return_address(0));
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept { __libc_free(p); }
}

namespace ossa_alloc_detail {
inline void* newBlock(std::size_t n, const void* caller) {
  allocNote(caller);
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace ossa_alloc_detail

// operator new calls __libc_malloc itself, so that its caller, not libstdc++, is the one noted.
void* operator new(std::size_t n) { return ossa_alloc_detail::newBlock(n, __builtin_return_address(0)); }
void* operator new[](std::size_t n) { return ossa_alloc_detail::newBlock(n, __builtin_return_address(0)); }
void* operator new(std::size_t n, std::align_val_t a) {
  allocNote(__builtin_return_address(0));
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
