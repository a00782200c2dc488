/* arena — bump allocator for the three lifetimes of DESIGN.md (pack, frame, per-thread scratch).
 * Owns: chunked memory handed out by mr_arena_alloc and released all at once by reset/fini.
 * A pointer from an arena is borrowed until that arena is reset or finalised. */
#ifndef MR_ARENA_H
#define MR_ARENA_H

#include <stddef.h>

typedef struct mr_arena_chunk mr_arena_chunk;
typedef struct mr_arena {
  mr_arena_chunk *head;   /* current chunk; older chunks follow */
  size_t chunk_size;      /* default size of a new chunk */
  size_t used_total;      /* bytes handed out since the last reset */
} mr_arena;

void mr_arena_init(mr_arena *a, size_t chunk_size); /* chunk_size 0 = 64 KiB */
void mr_arena_fini(mr_arena *a);
/* Frees every chunk but the first, so a per-frame arena settles at its peak size. */
void mr_arena_reset(mr_arena *a);
/* Returns zeroed memory aligned to `align` (a power of two), or NULL when out of memory. */
void *mr_arena_alloc(mr_arena *a, size_t size, size_t align);
char *mr_arena_strdup(mr_arena *a, const char *s);
char *mr_arena_strndup(mr_arena *a, const char *s, size_t n);

#define MR_ARENA_NEW(a, T, n) ((T *)mr_arena_alloc((a), sizeof(T) * (size_t)(n), _Alignof(T)))

#endif
