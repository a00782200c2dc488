/* util.c — small helpers the scene loaders share: saved locations, lower-case copies, the
 * case-insensitive string map, Molang compilation with JSON origins. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

char *scn_lower(mr_arena *a, const char *s) {
  char *p = mr_arena_strdup(a, s ? s : "");
  if (!p) return NULL;
  for (char *q = p; *q; q++)
    if (*q >= 'A' && *q <= 'Z') *q = (char)(*q + 32);
  return p;
}

scn_where scn_where_of(scn_load *L, const cJSON *node) {
  scn_where w = {0};
  w.file = L->display;
  if (node && L->doc) {
    char path[512];
    scn_json_path(L->doc, node, path, sizeof path);
    w.path = path[0] ? mr_arena_strdup(L->arena, path) : NULL;
    scn_json_pos(L->doc, node, node->string != NULL, &w.line, &w.col);
  }
  return w;
}

mr_level scn_diag_where(mr_diags *d, mr_level level, int code, const scn_where *w, const char *fmt, ...) {
  mr_loc loc = {0};
  if (w) {
    loc.file = w->file;
    loc.line = w->line;
    loc.col = w->col;
    loc.json_path = w->path;
  }
  va_list ap;
  va_start(ap, fmt);
  mr_level l = mr_diag_vpush(d, level, code, &loc, fmt, ap);
  va_end(ap);
  return l;
}

/* ---- map ---------------------------------------------------------------------------------- */

static uint32_t hash_str(const char *s) {
  uint32_t h = 2166136261u;
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c >= 'A' && c <= 'Z') c = (unsigned char)(c + 32);
    h = (h ^ c) * 16777619u;
  }
  return h;
}

void scn_map_init(scn_map *m) { memset(m, 0, sizeof *m); }

void scn_map_fini(scn_map *m) {
  for (int i = 0; i < m->count; i++) free(m->keys[i]);
  free(m->keys);
  free(m->vals);
  free(m->slots);
  memset(m, 0, sizeof *m);
}

static int map_index(const scn_map *m, const char *key) {
  if (!m->n_slots) return -1;
  uint32_t h = hash_str(key) & (uint32_t)(m->n_slots - 1);
  while (m->slots[h]) {
    int i = m->slots[h] - 1;
    if (scn_json_key_eq(m->keys[i], key)) return i;
    h = (h + 1) & (uint32_t)(m->n_slots - 1);
  }
  return -1;
}

void **scn_map_find(const scn_map *m, const char *key) {
  int i = map_index(m, key);
  return i < 0 ? NULL : &m->vals[i];
}

static void map_rehash(scn_map *m) {
  memset(m->slots, 0, (size_t)m->n_slots * sizeof *m->slots);
  for (int i = 0; i < m->count; i++) {
    uint32_t h = hash_str(m->keys[i]) & (uint32_t)(m->n_slots - 1);
    while (m->slots[h]) h = (h + 1) & (uint32_t)(m->n_slots - 1);
    m->slots[h] = i + 1;
  }
}

void *scn_map_put(scn_map *m, const char *key, void *val) {
  int i = map_index(m, key);
  if (i >= 0) {
    void *old = m->vals[i];
    m->vals[i] = val;
    return old;
  }
  if (m->count == m->cap) {
    int ncap = m->cap ? m->cap * 2 : 64;
    char **k = realloc(m->keys, (size_t)ncap * sizeof *k);
    if (!k) return NULL;
    m->keys = k;
    void **v = realloc(m->vals, (size_t)ncap * sizeof *v);
    if (!v) return NULL;
    m->vals = v;
    m->cap = ncap;
  }
  if ((m->count + 1) * 2 > m->n_slots) {
    int ns = m->n_slots ? m->n_slots * 2 : 128;
    int *sl = realloc(m->slots, (size_t)ns * sizeof *sl);
    if (!sl) return NULL;
    m->slots = sl;
    m->n_slots = ns;
    map_rehash(m);
  }
  size_t n = strlen(key);
  char *k = malloc(n + 1);
  if (!k) return NULL;
  for (size_t c = 0; c <= n; c++) k[c] = (key[c] >= 'A' && key[c] <= 'Z') ? (char)(key[c] + 32) : key[c];
  m->keys[m->count] = k;
  m->vals[m->count] = val;
  uint32_t h = hash_str(k) & (uint32_t)(m->n_slots - 1);
  while (m->slots[h]) h = (h + 1) & (uint32_t)(m->n_slots - 1);
  m->slots[h] = ++m->count;
  return NULL;
}

typedef struct kv {
  char *k;
  void *v;
} kv;
static int kv_cmp(const void *a, const void *b) { return strcmp(((const kv *)a)->k, ((const kv *)b)->k); }

void scn_map_sort(scn_map *m) {
  if (m->count < 2) return;
  kv *t = malloc((size_t)m->count * sizeof *t);
  if (!t) return;
  for (int i = 0; i < m->count; i++) t[i] = (kv){m->keys[i], m->vals[i]};
  qsort(t, (size_t)m->count, sizeof *t, kv_cmp);
  for (int i = 0; i < m->count; i++) {
    m->keys[i] = t[i].k;
    m->vals[i] = t[i].v;
  }
  free(t);
  map_rehash(m);
}

/* ---- Molang ------------------------------------------------------------------------------ */

const mol_program *scn_compile(scn_load *L, const cJSON *node, const char *src) {
  mol_origin o = {0};
  char path[512];
  o.file = L->display;
  if (node && L->doc) {
    scn_json_path(L->doc, node, path, sizeof path);
    o.json_path = path[0] ? path : NULL;
    if (scn_json_pos(L->doc, node, false, &o.line, &o.col) && cJSON_IsString(node)) o.col++; /* past the quote */
  }
  return mol_compile(L->syms, L->arena, src, strlen(src), &o, L->diags);
}

const mol_program *scn_program_read(scn_load *L, const cJSON *v) {
  if (!v) return NULL;
  if (cJSON_IsNumber(v)) {
    char buf[64];
    snprintf(buf, sizeof buf, "%.9g", v->valuedouble);
    return scn_compile(L, v, buf);
  }
  const char *s = NULL;
  if (!scn_json_string(L->doc, L->diags, v, &s)) return NULL;
  return scn_compile(L, v, s);
}

bool scn_expr_read(scn_load *L, const cJSON *v, scn_expr *out) {
  out->prog = NULL;
  out->value = 0;
  if (cJSON_IsNumber(v) || cJSON_IsBool(v)) return scn_json_number(L->doc, L->diags, v, &out->value);
  if (!cJSON_IsString(v)) {
    scn_json_diag(L->doc, L->diags, MR_ERROR, SCN_E_TYPE, v, "expected a number or a Molang string, found %s",
                  scn_json_type_name(v));
    return false;
  }
  if (scn_json_parse_float(v->valuestring, &out->value)) return true;
  const mol_program *p = scn_compile(L, v, v->valuestring);
  if (!p) return false;
  float c;
  if (mol_program_constant(p, &c)) out->value = c;
  else out->prog = p;
  return true;
}

/* Brace balance of a Molang fragment, ignoring 'string literals'. */
static int brace_balance(const char *s) {
  int b = 0;
  bool str = false;
  for (; *s; s++) {
    if (*s == '\'') str = !str;
    else if (!str && *s == '{') b++;
    else if (!str && *s == '}') b--;
  }
  return b;
}

typedef struct stmt_chunk {
  const cJSON *first;
  char *text; /* malloc'd */
} stmt_chunk;

/* Statement lists. The entries of one list share their temps (vanilla pig.entity.json sets
 * t.variant in one pre_animation entry and reads it in the next), and a { } block may span
 * entries (husk.entity.json): the whole list is compiled as ONE program. Each brace-balanced
 * chunk is first compiled on its own into a scratch sink, so a syntax error is reported at its
 * own entry's position and only that chunk is dropped. */
const mol_program **scn_statements_read(scn_load *L, const cJSON *v, int *n, bool skip_commands) {
  *n = 0;
  if (!v) return NULL;
  if (!cJSON_IsArray(v) && !cJSON_IsString(v)) {
    scn_json_diag(L->doc, L->diags, MR_ERROR, SCN_E_TYPE, v, "expected a Molang string or an array of them, found %s",
                  scn_json_type_name(v));
    return NULL;
  }
  int cap = cJSON_IsArray(v) ? cJSON_GetArraySize(v) : 1;
  const mol_program **out = MR_ARENA_NEW(L->arena, const mol_program *, 1);
  stmt_chunk *chunks = calloc((size_t)(cap > 0 ? cap : 1), sizeof *chunks);
  if (!out || !chunks) {
    free(chunks);
    return out;
  }
  int nc = 0;
  size_t total = 0;
  const cJSON *c = cJSON_IsArray(v) ? v->child : v;
  while (c) {
    if (!cJSON_IsString(c)) {
      scn_json_diag(L->doc, L->diags, MR_ERROR, SCN_E_TYPE, c, "expected a Molang string, found %s", scn_json_type_name(c));
      c = cJSON_IsArray(v) ? c->next : NULL;
      continue;
    }
    const char *s = c->valuestring;
    while (*s == ' ' || *s == '\t') s++;
    if (skip_commands && (s[0] == '@' || s[0] == '/')) {
      scn_json_diag(L->doc, L->diags, MR_NOTE, SCN_W_COMMAND, c, "event or command \"%s\" skipped (offline rendering)", s);
      c = cJSON_IsArray(v) ? c->next : NULL;
      continue;
    }
    if (!*s) { /* an empty entry */
      c = cJSON_IsArray(v) ? c->next : NULL;
      continue;
    }
    const cJSON *last = c;
    int bal = brace_balance(c->valuestring);
    size_t len = strlen(c->valuestring);
    while (bal > 0 && cJSON_IsArray(v) && last->next && cJSON_IsString(last->next)) {
      last = last->next;
      len += 1 + strlen(last->valuestring);
      bal += brace_balance(last->valuestring);
    }
    char *buf = malloc(len + 1);
    if (!buf) break;
    size_t o = 0;
    for (const cJSON *k = c;; k = k->next) {
      size_t m = strlen(k->valuestring);
      memcpy(buf + o, k->valuestring, m);
      o += m;
      if (k == last) break;
      buf[o++] = ' ';
    }
    buf[o] = 0;
    chunks[nc++] = (stmt_chunk){c, buf};
    total += o + 2;
    c = cJSON_IsArray(v) ? last->next : NULL;
  }
  if (nc == 1) {
    const mol_program *p = scn_compile(L, chunks[0].first, chunks[0].text);
    if (p) out[(*n)++] = p;
  } else if (nc > 1) {
    mr_arena scratch;
    mr_arena_init(&scratch, 4096);
    mr_diags sd;
    mr_diags_init(&sd);
    sd.strict = L->diags->strict;
    char *joined = malloc(total + 1);
    size_t o = 0;
    const cJSON *origin = NULL;
    for (int i = 0; i < nc && joined; i++) {
      scn_load S = *L;
      S.arena = &scratch;
      S.diags = &sd;
      if (!scn_compile(&S, chunks[i].first, chunks[i].text)) {
        mr_diags_append(L->diags, &sd); /* the chunk's own errors, at its own position */
        continue;
      }
      mr_diags_clear(&sd); /* warnings come again from the joined compile */
      if (!origin) origin = chunks[i].first;
      size_t m = strlen(chunks[i].text);
      while (m && (chunks[i].text[m - 1] == ' ' || chunks[i].text[m - 1] == '\t')) m--;
      memcpy(joined + o, chunks[i].text, m);
      o += m;
      if (m && chunks[i].text[m - 1] != ';') joined[o++] = ';';
      joined[o++] = ' ';
    }
    if (joined && origin) {
      joined[o] = 0;
      const mol_program *p = scn_compile(L, origin, joined);
      if (p) out[(*n)++] = p;
    }
    free(joined);
    mr_diags_fini(&sd);
    mr_arena_fini(&scratch);
  }
  for (int i = 0; i < nc; i++) free(chunks[i].text);
  free(chunks);
  return out;
}

/* ---- last member per key ------------------------------------------------------------------ */

void scn_key_index_init(scn_key_index *x, const cJSON *obj) {
  x->obj = obj;
  scn_map_init(&x->map);
  x->ok = true;
  if (!cJSON_IsObject(obj)) return;
  for (const cJSON *c = obj->child; c && x->ok; c = c->next)
    if (c->string && !scn_map_put(&x->map, c->string, (void *)c) && !scn_map_find(&x->map, c->string))
      x->ok = false; /* out of memory */
}

void scn_key_index_fini(scn_key_index *x) { scn_map_fini(&x->map); }

const cJSON *scn_key_index_get(const scn_key_index *x, const char *key) {
  if (!x->ok || !key) return scn_json_get(x->obj, key);
  if (!cJSON_IsObject(x->obj)) return NULL;
  void **v = scn_map_find(&x->map, key);
  return v ? (const cJSON *)*v : NULL;
}
