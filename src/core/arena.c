/* arena.c — chunked bump allocator. */
#include "arena.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct mr_arena_chunk {
  mr_arena_chunk *next;
  size_t size, used;
  _Alignas(16) unsigned char data[];
};

void mr_arena_init(mr_arena *a, size_t chunk_size) {
  a->head = NULL;
  a->chunk_size = chunk_size ? chunk_size : 64 * 1024;
  a->used_total = 0;
}

void mr_arena_fini(mr_arena *a) {
  mr_arena_chunk *c = a->head;
  while (c) {
    mr_arena_chunk *n = c->next;
    free(c);
    c = n;
  }
  a->head = NULL;
  a->used_total = 0;
}

void mr_arena_reset(mr_arena *a) {
  if (!a->head) return;
  /* keep the largest (most recent) chunk, drop the rest */
  mr_arena_chunk *keep = a->head, *c = keep->next;
  while (c) {
    mr_arena_chunk *n = c->next;
    free(c);
    c = n;
  }
  keep->next = NULL;
  keep->used = 0;
  a->used_total = 0;
}

void *mr_arena_alloc(mr_arena *a, size_t size, size_t align) {
  if (align < 1) align = 1;
  mr_arena_chunk *c = a->head;
  if (c) {
    size_t off = (c->used + (align - 1)) & ~(align - 1);
    if (off <= c->size && size <= c->size - off) {
      c->used = off + size;
      a->used_total += size;
      void *p = c->data + off;
      memset(p, 0, size);
      return p;
    }
  }
  size_t need = size + align;
  size_t csize = a->chunk_size;
  if (c && c->size * 2 > csize && c->size < (SIZE_MAX / 4)) csize = c->size * 2; /* grow geometrically */
  if (csize < need) csize = need;
  if (csize > SIZE_MAX - sizeof(mr_arena_chunk)) return NULL;
  mr_arena_chunk *n = malloc(sizeof(mr_arena_chunk) + csize);
  if (!n) return NULL;
  n->size = csize;
  n->used = 0;
  n->next = a->head;
  a->head = n;
  size_t off = 0;
  uintptr_t base = (uintptr_t)n->data;
  off = ((base + (align - 1)) & ~(uintptr_t)(align - 1)) - base;
  n->used = off + size;
  a->used_total += size;
  void *p = n->data + off;
  memset(p, 0, size);
  return p;
}

char *mr_arena_strndup(mr_arena *a, const char *s, size_t n) {
  char *p = mr_arena_alloc(a, n + 1, 1);
  if (!p) return NULL;
  memcpy(p, s, n);
  p[n] = 0;
  return p;
}

char *mr_arena_strdup(mr_arena *a, const char *s) { return mr_arena_strndup(a, s, strlen(s)); }
