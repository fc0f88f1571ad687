/* The allocation audit of alloc_count.h. Compiled with -fno-builtin (tests/CMakeLists.txt) so
 * that the compiler does not treat the definitions below, or the self-test's malloc/free
 * pair, as the built-in functions it may fold away. */
#include "alloc_count.h"

#include <errno.h>
#include <stddef.h>
#include <stdlib.h>

#include "core/core.h"

#if defined(__SANITIZE_ADDRESS__)
#define ALLOC_COUNT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ALLOC_COUNT_ASAN 1
#endif
#endif

static long count_hexi, count_library, count_free; /* updated atomically (relaxed) */

static void count_allocation(void) {
  if (hexi_library_call_depth() > 0) __atomic_fetch_add(&count_library, 1, __ATOMIC_RELAXED);
  else __atomic_fetch_add(&count_hexi, 1, __ATOMIC_RELAXED);
}

void alloc_count_reset(void) {
  __atomic_store_n(&count_hexi, 0, __ATOMIC_RELAXED);
  __atomic_store_n(&count_library, 0, __ATOMIC_RELAXED);
  __atomic_store_n(&count_free, 0, __ATOMIC_RELAXED);
}
long alloc_count_get(void) { return __atomic_load_n(&count_hexi, __ATOMIC_RELAXED); }
long alloc_count_library(void) { return __atomic_load_n(&count_library, __ATOMIC_RELAXED); }
long alloc_count_frees(void) { return __atomic_load_n(&count_free, __ATOMIC_RELAXED); }

#if defined(ALLOC_COUNT_ASAN)

/* ASan owns malloc: defining it here would bypass its allocator (and its checks). Its hooks
 * run after every allocation and before every free, whoever allocates. */
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void *, size_t),
                                              void (*free_hook)(const volatile void *));
static void asan_malloc_hook(const volatile void *p, size_t size) {
  (void)p, (void)size;
  count_allocation();
}
static void asan_free_hook(const volatile void *p) {
  (void)p;
  __atomic_fetch_add(&count_free, 1, __ATOMIC_RELAXED);
}

alloc_count_mode alloc_count_available(void) {
  static int installed = -1;
  if (installed < 0) installed = __sanitizer_install_malloc_and_free_hooks(asan_malloc_hook, asan_free_hook) != 0;
  return installed ? ALLOC_COUNT_SANITIZER : ALLOC_COUNT_NONE;
}
const char *alloc_count_why(void) {
  return alloc_count_available() ? "AddressSanitizer build: allocations counted through ASan's allocation hooks"
                                 : "AddressSanitizer build: ASan replaces malloc and refused to install allocation "
                                   "hooks, so allocations cannot be counted";
}

#else

/* glibc's allocator under its internal names: everything below forwards to it, so memory
 * allocated here and freed by glibc (or the other way round) stays consistent. */
void *__libc_malloc(size_t size);
void *__libc_calloc(size_t count, size_t size);
void *__libc_realloc(void *p, size_t size);
void __libc_free(void *p);
void *__libc_memalign(size_t alignment, size_t size);
void *memalign(size_t alignment, size_t size);

void *malloc(size_t size) {
  count_allocation();
  return __libc_malloc(size);
}
void *calloc(size_t count, size_t size) {
  count_allocation();
  return __libc_calloc(count, size);
}
void *realloc(void *p, size_t size) {
  count_allocation();
  return __libc_realloc(p, size);
}
void free(void *p) {
  if (p) __atomic_fetch_add(&count_free, 1, __ATOMIC_RELAXED);
  __libc_free(p);
}
void *aligned_alloc(size_t alignment, size_t size) {
  count_allocation();
  return __libc_memalign(alignment, size);
}
void *memalign(size_t alignment, size_t size) {
  count_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void **out, size_t alignment, size_t size) {
  count_allocation();
  if (alignment % sizeof(void *) || (alignment & (alignment - 1))) return EINVAL;
  void *p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}

alloc_count_mode alloc_count_available(void) { return ALLOC_COUNT_INTERPOSED; }
const char *alloc_count_why(void) {
  return "malloc, calloc, realloc, free, aligned_alloc, posix_memalign and memalign interposed in the test "
         "executable, forwarded to glibc";
}

#endif

int alloc_count_selftest(void) {
  if (!alloc_count_available()) return 0;
  void *(*volatile get)(size_t) = malloc; /* through a volatile pointer: no folding */
  alloc_count_reset();
  void *p = get(24);
  int got = p != NULL;
  long seen = alloc_count_get();
  free(p);
  hexi_library_call_begin();
  p = get(24);
  got &= p != NULL;
  long seen_library = alloc_count_library();
  free(p);
  hexi_library_call_end();
  int ok = got && seen == 1 && seen_library == 1;
  alloc_count_reset();
  return ok;
}
