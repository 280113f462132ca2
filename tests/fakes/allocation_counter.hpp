#pragma once
// Counts the heap calls of the calling thread while `heap::counting` is set: the proof that
// real-time code paths allocate nothing. Every way to the heap is seen, not only operator new:
// malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign and free are interposed (and
// operator new, which calls malloc, with them). Under a sanitizer, which owns malloc, its
// allocator hooks count instead (realloc then shows as an allocation and a free), helped under
// ThreadSanitizer where its hooks do not reach.
//
// Include it in exactly ONE source file of a test binary (it defines malloc and friends), which
// is why each allocation test is an executable of its own. Other threads (a fake's server thread,
// SDL's pump thread) may allocate as they like and are not counted.
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#if defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
// Clang's <mm_malloc.h> (which Eigen's SIMD headers include) declares posix_memalign without
// glibc's noexcept; after this file's definition that is an error, before it (beside glibc's own
// declaration, both system headers) it is not.
#include <mm_malloc.h>
#endif

#include "contourd/util/sanitizers.hpp"

namespace contourd::fakes::heap {

inline thread_local bool counting = false;
inline thread_local std::size_t allocations = 0;  ///< malloc, calloc, realloc, aligned, new
inline thread_local std::size_t frees = 0;        ///< free of a non-null pointer, delete
inline thread_local std::size_t bytes = 0;

inline void note_allocation(std::size_t size) {
  if (counting) {
    ++allocations;
    bytes += size;
  }
}
inline void note_free() {
  if (counting) ++frees;
}

}  // namespace contourd::fakes::heap

#if defined(CONTOURD_ASAN) || defined(CONTOURD_TSAN)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace contourd::fakes::heap {
inline void sanitizer_malloc_hook(const volatile void*, std::size_t size) { note_allocation(size); }
inline void sanitizer_free_hook(const volatile void* p) {
  if (p != nullptr) note_free();
}
inline const int hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(sanitizer_malloc_hook, sanitizer_free_hook);
}  // namespace contourd::fakes::heap

#if defined(CONTOURD_TSAN)
// ThreadSanitizer up to LLVM 14 runs the hooks from malloc, calloc and realloc only, not from the
// aligned allocations. Its interceptors are weak aliases of __interceptor_NAME, so these
// definitions take their place, count, and go on to the sanitizer's allocator. (A runtime that
// also hooks them counts such a call twice: a count is only ever compared against zero.)
extern "C" {
void* __interceptor_memalign(std::size_t alignment, std::size_t size);
void* __interceptor_aligned_alloc(std::size_t alignment, std::size_t size);
int __interceptor_posix_memalign(void** out, std::size_t alignment, std::size_t size);

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __interceptor_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __interceptor_aligned_alloc(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __interceptor_posix_memalign(out, alignment, size);
}
}
#endif
#else
#include "glibc_heap.hpp"

extern "C" {
void* malloc(std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  contourd::fakes::heap::note_allocation(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept {
  if (p != nullptr) contourd::fakes::heap::note_free();
  __libc_free(p);
}
}
#endif
