/* alloc_count.h — an allocation audit for tests: counts the heap allocations made in the
 * test executable, split into hexi's own and those made inside a bracketed library call
 * (hexi_library_call_begin/end of core.h: Ipopt's and GLPK's working memory).
 *
 * How: in a normal build tests/alloc_count.c defines malloc, calloc, realloc, free,
 * aligned_alloc, posix_memalign and memalign in the executable, which shared libraries then
 * call too (glibc's own strdup and friends call malloc), and forwards them to glibc's
 * __libc_* functions. Under AddressSanitizer, which replaces the allocator itself, it
 * installs ASan's allocation hooks instead (__sanitizer_install_malloc_and_free_hooks). Link
 * it only into the tests that need it (tests/CMakeLists.txt, HEXI_ALLOC_COUNT_TESTS). */
#ifndef HEXI_TEST_ALLOC_COUNT_H
#define HEXI_TEST_ALLOC_COUNT_H

typedef enum alloc_count_mode {
  ALLOC_COUNT_NONE = 0,       /* allocations are not seen (alloc_count_why says why) */
  ALLOC_COUNT_INTERPOSED = 1, /* malloc and friends defined in the executable */
  ALLOC_COUNT_SANITIZER = 2   /* AddressSanitizer's allocation hooks */
} alloc_count_mode;

/* How allocations are seen in this build (installs the sanitizer hooks on first call). */
alloc_count_mode alloc_count_available(void);
/* A sentence on how (or why not) allocations are counted. */
const char *alloc_count_why(void);
/* Start counting from zero. */
void alloc_count_reset(void);
/* Allocations since the last reset made while hexi_library_call_depth() == 0: hexi's own. */
long alloc_count_get(void);
/* Allocations since the last reset made inside bracketed library calls (for information). */
long alloc_count_library(void);
/* Frees since the last reset, any depth (for information). */
long alloc_count_frees(void);
/* Allocate and free one block outside any library call; 1 when the counter saw it (the
 * audit works), 0 otherwise. Resets the counts. */
int alloc_count_selftest(void);

#endif
