/* diag.c — diagnostic sink: storage, counting, strict promotion. */
#include "diag.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *dup_or_null(const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s);
  char *p = malloc(n + 1);
  if (p) memcpy(p, s, n + 1);
  return p;
}

void mr_diags_init(mr_diags *d) { memset(d, 0, sizeof *d); }

static void diag_free(mr_diag *g) {
  free(g->file);
  free(g->json_path);
  free(g->source_line);
  free(g->message);
}

void mr_diags_clear(mr_diags *d) {
  for (int i = 0; i < d->count; i++) diag_free(&d->items[i]);
  d->count = 0;
  d->n_notes = d->n_warnings = d->n_errors = d->dropped = 0;
}

void mr_diags_fini(mr_diags *d) {
  mr_diags_clear(d);
  free(d->items);
  d->items = NULL;
  d->cap = 0;
}

static void count(mr_diags *d, mr_level level) {
  if (level == MR_ERROR) d->n_errors++;
  else if (level == MR_WARNING) d->n_warnings++;
  else d->n_notes++;
}

mr_level mr_diag_vpush(mr_diags *d, mr_level level, int code, const mr_loc *loc, const char *fmt, va_list ap) {
  if (level == MR_WARNING && d->strict) level = MR_ERROR;
  count(d, level);
  if (d->count >= MR_DIAG_KEEP) {
    d->dropped++;
    return level;
  }
  if (d->count == d->cap) {
    int ncap = d->cap ? d->cap * 2 : 16;
    mr_diag *n = realloc(d->items, (size_t)ncap * sizeof *n);
    if (!n) {
      d->dropped++;
      return level;
    }
    d->items = n;
    d->cap = ncap;
  }
  char buf[1024];
  vsnprintf(buf, sizeof buf, fmt, ap);
  mr_diag *g = &d->items[d->count++];
  memset(g, 0, sizeof *g);
  g->level = level;
  g->code = code;
  g->message = dup_or_null(buf);
  if (loc) {
    g->file = dup_or_null(loc->file);
    g->line = loc->line;
    g->col = loc->col;
    g->json_path = dup_or_null(loc->json_path);
    g->source_line = dup_or_null(loc->source_line);
  }
  return level;
}

mr_level mr_diag_push(mr_diags *d, mr_level level, int code, const mr_loc *loc, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  mr_level l = mr_diag_vpush(d, level, code, loc, fmt, ap);
  va_end(ap);
  return l;
}

void mr_diags_append(mr_diags *dst, mr_diags *src) {
  /* counts move as they are (they include records src could not store) */
  dst->n_notes += src->n_notes;
  dst->n_warnings += src->n_warnings;
  dst->n_errors += src->n_errors;
  dst->dropped += src->dropped;
  for (int i = 0; i < src->count; i++) {
    mr_diag *g = &src->items[i];
    if (dst->count >= MR_DIAG_KEEP) {
      dst->dropped++;
      diag_free(g);
      continue;
    }
    if (dst->count == dst->cap) {
      int ncap = dst->cap ? dst->cap * 2 : 16;
      mr_diag *n = realloc(dst->items, (size_t)ncap * sizeof *n);
      if (!n) {
        dst->dropped++;
        diag_free(g);
        continue;
      }
      dst->items = n;
      dst->cap = ncap;
    }
    dst->items[dst->count++] = *g;
  }
  src->count = 0;
  src->n_notes = src->n_warnings = src->n_errors = src->dropped = 0;
}

void mr_text_position(const char *text, size_t len, size_t offset, int *line, int *col,
                      size_t *line_start, size_t *line_len) {
  if (offset > len) offset = len;
  int ln = 1;
  size_t start = 0;
  for (size_t i = 0; i < offset; i++) {
    if (text[i] == '\n') {
      ln++;
      start = i + 1;
    }
  }
  size_t end = start;
  while (end < len && text[end] != '\n' && text[end] != '\r') end++;
  if (line) *line = ln;
  if (col) *col = (int)(offset - start) + 1;
  if (line_start) *line_start = start;
  if (line_len) *line_len = end - start;
}
