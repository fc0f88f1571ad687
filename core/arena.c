/* The arena of core.h: a chain of blocks, bump allocation, everything freed at once. */
#include "core/core.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define ARENA_ALIGN 64            /* bytes: cache lines, and AVX loads of any array */
#define ARENA_BLOCK_DEFAULT 65536 /* bytes of the first block when the creator does not say */

typedef struct arena_block {
  struct arena_block *next;
  size_t cap, used; /* bytes of data[] and how many are taken */
  unsigned char *data;
} arena_block;

struct hexi_arena {
  arena_block *head;   /* the block allocations come from; older ones follow */
  size_t block_bytes;  /* size of the next new block (doubles each time, up to the request) */
  int failed;
};

static arena_block *block_new(size_t cap) {
  arena_block *b = malloc(sizeof *b);
  if (!b) return NULL;
  b->data = aligned_alloc(ARENA_ALIGN, cap);
  if (!b->data) {
    free(b);
    return NULL;
  }
  b->cap = cap;
  b->used = 0;
  b->next = NULL;
  return b;
}

static size_t round_up(size_t n) { return (n + ARENA_ALIGN - 1) / ARENA_ALIGN * ARENA_ALIGN; }

hexi_arena *hexi_arena_create(size_t block_bytes) {
  hexi_arena *a = calloc(1, sizeof *a);
  if (!a) return NULL;
  a->block_bytes = round_up(block_bytes ? block_bytes : ARENA_BLOCK_DEFAULT);
  return a;
}

void *hexi_arena_alloc(hexi_arena *a, size_t count, size_t size) {
  if (!a) return NULL;
  if (size && count > (SIZE_MAX - ARENA_ALIGN) / size) {
    a->failed = 1;
    return NULL;
  }
  size_t bytes = count * size, n = round_up(bytes ? bytes : 1);
  if (!a->head || a->head->cap - a->head->used < n) {
    size_t cap = a->block_bytes;
    while (cap < n && cap <= SIZE_MAX / 2) cap *= 2;
    if (cap < n) cap = n; /* n is a multiple of ARENA_ALIGN, as aligned_alloc wants */
    arena_block *b = block_new(cap);
    if (!b) {
      a->failed = 1;
      return NULL;
    }
    b->next = a->head;
    a->head = b;
    if (a->block_bytes < (SIZE_MAX >> 2)) a->block_bytes *= 2;
  }
  void *p = a->head->data + a->head->used;
  a->head->used += n;
  memset(p, 0, n);
  return p;
}

char *hexi_arena_strdup(hexi_arena *a, const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *p = hexi_arena_alloc(a, n, 1);
  if (p) memcpy(p, s, n);
  return p;
}

int hexi_arena_failed(const hexi_arena *a) { return !a || a->failed; }

void hexi_arena_destroy(hexi_arena *a) {
  if (!a) return;
  for (arena_block *b = a->head, *next; b; b = next) {
    next = b->next;
    free(b->data);
    free(b);
  }
  free(a);
}

/* ---------------------------------------------------------------- library calls */

static _Thread_local int library_depth;

void hexi_library_call_begin(void) { library_depth++; }
void hexi_library_call_end(void) { library_depth--; }
int hexi_library_call_depth(void) { return library_depth; }
