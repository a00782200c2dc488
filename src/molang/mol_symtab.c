/* mol_symtab.c — names and strings: the interner, the three id spaces (variable, query,
 * context), canonical names, and the struct-copy pairs that keep `v.a = v.b` member lists
 * complete as names are added. All hashing of the module happens here, at compile time. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "mol_internal.h"

/* An open-addressing map from (string bytes) to an int, keys owned by the interner. */
typedef struct strmap {
  const char **keys;  /* interned; NULL = empty */
  int *vals;
  uint32_t *hashes;
  int cap, count;     /* cap is a power of two */
} strmap;

typedef struct idspace {
  strmap map;             /* interned canonical name → id */
  const char **names;     /* id → interned name */
  int count, cap;
} idspace;

struct mol_symtab {
  strmap strings;         /* the interner: value unused */
  mr_arena arena;         /* interned bytes */
  idspace vars, queries, contexts;
  int *var_parent;        /* id → parent variable id or -1 (variable.a for variable.a.b) */
  const char **var_leaf;  /* id → interned last component ("b") */
  mol_copy_pair *pairs;
  int npairs, cap_pairs;
  int creating_depth;     /* guards recursive twin creation */
};

static uint32_t hash_bytes(const char *s, size_t n) {
  uint32_t h = 2166136261u; /* FNV-1a */
  for (size_t i = 0; i < n; i++) h = (h ^ (uint8_t)s[i]) * 16777619u;
  return h;
}

static int map_grow(strmap *m) {
  int ncap = m->cap ? m->cap * 2 : 64;
  const char **keys = calloc((size_t)ncap, sizeof *keys);
  int *vals = calloc((size_t)ncap, sizeof *vals);
  uint32_t *hashes = calloc((size_t)ncap, sizeof *hashes);
  if (!keys || !vals || !hashes) {
    free(keys), free(vals), free(hashes);
    return -1;
  }
  for (int i = 0; i < m->cap; i++) {
    if (!m->keys[i]) continue;
    uint32_t j = m->hashes[i] & (uint32_t)(ncap - 1);
    while (keys[j]) j = (j + 1) & (uint32_t)(ncap - 1);
    keys[j] = m->keys[i], vals[j] = m->vals[i], hashes[j] = m->hashes[i];
  }
  free(m->keys), free(m->vals), free(m->hashes);
  m->keys = keys, m->vals = vals, m->hashes = hashes, m->cap = ncap;
  return 0;
}

/* Slot of key s[0..n) (found or empty). */
static int map_slot(const strmap *m, const char *s, size_t n, uint32_t h) {
  uint32_t j = h & (uint32_t)(m->cap - 1);
  for (;;) {
    const char *k = m->keys[j];
    if (!k) return (int)j;
    if (m->hashes[j] == h && strncmp(k, s, n) == 0 && k[n] == '\0') return (int)j;
    j = (j + 1) & (uint32_t)(m->cap - 1);
  }
}

static void map_free(strmap *m) {
  free(m->keys), free(m->vals), free(m->hashes);
  memset(m, 0, sizeof *m);
}

const char *mol_symtab_intern(mol_symtab *s, const char *str, size_t len) {
  if (!s) return NULL;
  if (s->strings.count * 2 >= s->strings.cap && map_grow(&s->strings) != 0) return NULL;
  uint32_t h = hash_bytes(str, len);
  int j = map_slot(&s->strings, str, len, h);
  if (s->strings.keys[j]) return s->strings.keys[j];
  char *copy = mr_arena_strndup(&s->arena, str, len);
  if (!copy) return NULL;
  s->strings.keys[j] = copy;
  s->strings.hashes[j] = h;
  s->strings.count++;
  return copy;
}

mol_symtab *mol_symtab_create(void) {
  mol_symtab *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  mr_arena_init(&s->arena, 0);
  return s;
}

static void space_free(idspace *sp) {
  map_free(&sp->map);
  free(sp->names);
}

void mol_symtab_destroy(mol_symtab *s) {
  if (!s) return;
  map_free(&s->strings);
  space_free(&s->vars), space_free(&s->queries), space_free(&s->contexts);
  free(s->var_parent), free(s->var_leaf);
  for (int i = 0; i < s->npairs; i++) free(s->pairs[i].members);
  free(s->pairs);
  mr_arena_fini(&s->arena);
  free(s);
}

static int space_find(const idspace *sp, const char *name, size_t n) {
  if (!sp->map.cap) return -1;
  int j = map_slot(&sp->map, name, n, hash_bytes(name, n));
  return sp->map.keys[j] ? sp->map.vals[j] : -1;
}

/* Returns the id of name (created when absent), *created set when new; -1 on OOM. */
static int space_get(mol_symtab *s, idspace *sp, const char *name, size_t n, bool *created) {
  *created = false;
  if (sp->map.count * 2 >= sp->map.cap && map_grow(&sp->map) != 0) return -1;
  uint32_t h = hash_bytes(name, n);
  int j = map_slot(&sp->map, name, n, h);
  if (sp->map.keys[j]) return sp->map.vals[j];
  const char *in = mol_symtab_intern(s, name, n);
  if (!in) return -1;
  if (sp->count == sp->cap) {
    int ncap = sp->cap ? sp->cap * 2 : 64;
    const char **nn = realloc(sp->names, (size_t)ncap * sizeof *nn);
    if (!nn) return -1;
    sp->names = nn, sp->cap = ncap;
  }
  int id = sp->count++;
  sp->names[id] = in;
  sp->map.keys[j] = in, sp->map.vals[j] = id, sp->map.hashes[j] = h;
  sp->map.count++;
  *created = true;
  return id;
}

static int pair_add_member(mol_copy_pair *p, int dst, int src) {
  for (int i = 0; i < p->n; i++)
    if (p->members[2 * i] == dst && p->members[2 * i + 1] == src) return 0;
  if (p->n == p->cap) {
    int ncap = p->cap ? p->cap * 2 : 8;
    int *m = realloc(p->members, (size_t)ncap * 2 * sizeof *m);
    if (!m) return -1;
    p->members = m, p->cap = ncap;
  }
  p->members[2 * p->n] = dst, p->members[2 * p->n + 1] = src;
  p->n++;
  return 0;
}

/* The twin of variable `id` under pair p: dst + (name of id minus the src prefix). */
static void make_twin(mol_symtab *s, int pi, int id) {
  const char *name = s->vars.names[id];
  const char *src = s->vars.names[s->pairs[pi].src], *dst = s->vars.names[s->pairs[pi].dst];
  size_t ls = strlen(src), ld = strlen(dst), ln = strlen(name);
  char buf[MOL_MAX_NAME + 1];
  if (ld + (ln - ls) > MOL_MAX_NAME) return;
  memcpy(buf, dst, ld);
  memcpy(buf + ld, name + ls, ln - ls);
  buf[ld + ln - ls] = '\0';
  int twin = mol_symtab_variable(s, buf);
  if (twin >= 0) pair_add_member(&s->pairs[pi], twin, id);
}

static bool var_is_within(const mol_symtab *s, int id, int ancestor) {
  for (int a = id; a >= 0; a = s->var_parent[a])
    if (a == ancestor) return true;
  return false;
}

int mol_symtab_variable(mol_symtab *s, const char *canonical) {
  return molS_variable_n(s, canonical, strlen(canonical));
}

int molS_variable_n(mol_symtab *s, const char *canonical, size_t n) {
  bool created;
  if (n > MOL_MAX_NAME) return -1;
  int id = space_get(s, &s->vars, canonical, n, &created);
  if (id < 0 || !created) return id;
  /* parent / leaf bookkeeping */
  int *np = realloc(s->var_parent, (size_t)s->vars.cap * sizeof *np);
  if (np) s->var_parent = np;
  const char **nl = realloc(s->var_leaf, (size_t)s->vars.cap * sizeof *nl);
  if (nl) s->var_leaf = nl;
  if (!np || !nl) return -1;
  const char *dot = strrchr(canonical, '.');
  s->var_parent[id] = -1;
  s->var_leaf[id] = mol_symtab_intern(s, dot ? dot + 1 : canonical, dot ? strlen(dot + 1) : n);
  /* variable.a.b has parent variable.a only when that is itself below "variable." */
  if (dot && (size_t)(dot - canonical) > strlen("variable")) {
    char buf[MOL_MAX_NAME + 1];
    memcpy(buf, canonical, (size_t)(dot - canonical));
    buf[dot - canonical] = '\0';
    int parent = mol_symtab_variable(s, buf);
    s->var_parent[id] = parent;
  }
  /* a new member of a copied struct gets its twins */
  if (s->creating_depth < 64) {
    s->creating_depth++;
    for (int a = s->var_parent[id]; a >= 0; a = s->var_parent[a])
      for (int pi = 0; pi < s->npairs; pi++)
        if (s->pairs[pi].src == a) make_twin(s, pi, id);
    s->creating_depth--;
  }
  return id;
}

int molS_copy_pair(mol_symtab *s, int dst, int src) {
  if (dst == src || var_is_within(s, dst, src) || var_is_within(s, src, dst)) return -1;
  for (int i = 0; i < s->npairs; i++)
    if (s->pairs[i].dst == dst && s->pairs[i].src == src) return i;
  if (s->npairs == s->cap_pairs) {
    int ncap = s->cap_pairs ? s->cap_pairs * 2 : 8;
    mol_copy_pair *np = realloc(s->pairs, (size_t)ncap * sizeof *np);
    if (!np) return -1;
    s->pairs = np, s->cap_pairs = ncap;
  }
  int pi = s->npairs++;
  memset(&s->pairs[pi], 0, sizeof s->pairs[pi]);
  s->pairs[pi].dst = dst, s->pairs[pi].src = src;
  int existing = s->vars.count;
  for (int id = 0; id < existing; id++)
    if (id != src && var_is_within(s, id, src)) make_twin(s, pi, id);
  return pi;
}

const mol_copy_pair *molS_pair(const mol_symtab *s, int index) {
  return index >= 0 && index < s->npairs ? &s->pairs[index] : NULL;
}
int molS_pair_count(const mol_symtab *s) { return s->npairs; }

int mol_symtab_query(mol_symtab *s, const char *canonical) { return molS_query_n(s, canonical, strlen(canonical)); }
int mol_symtab_context(mol_symtab *s, const char *canonical) { return molS_context_n(s, canonical, strlen(canonical)); }
int molS_query_n(mol_symtab *s, const char *canonical, size_t n) {
  bool created;
  return space_get(s, &s->queries, canonical, n, &created);
}
int molS_context_n(mol_symtab *s, const char *canonical, size_t n) {
  bool created;
  return space_get(s, &s->contexts, canonical, n, &created);
}
int mol_symtab_variable_count(const mol_symtab *s) { return s->vars.count; }
int mol_symtab_query_count(const mol_symtab *s) { return s->queries.count; }
int mol_symtab_context_count(const mol_symtab *s) { return s->contexts.count; }

static const char *space_name(const idspace *sp, int id) {
  return id >= 0 && id < sp->count ? sp->names[id] : NULL;
}
const char *mol_symtab_variable_name(const mol_symtab *s, int id) { return space_name(&s->vars, id); }
const char *mol_symtab_query_name(const mol_symtab *s, int id) { return space_name(&s->queries, id); }
const char *mol_symtab_context_name(const mol_symtab *s, int id) { return space_name(&s->contexts, id); }
int mol_symtab_find_variable(const mol_symtab *s, const char *canonical) {
  return space_find(&s->vars, canonical, strlen(canonical));
}
int mol_symtab_find_query(const mol_symtab *s, const char *canonical) {
  return space_find(&s->queries, canonical, strlen(canonical));
}
int mol_symtab_find_context(const mol_symtab *s, const char *canonical) {
  return space_find(&s->contexts, canonical, strlen(canonical));
}

/* Alias table for the first component of a name. ORDER: longest names need no care, the
 * match is on the whole component. */
static const struct {
  const char *from, *to;
  uint8_t from_len, to_len;
} aliases[] = {
    {"q", "query", 1, 5}, {"v", "variable", 1, 8}, {"t", "temp", 1, 4}, {"c", "context", 1, 7},
    {"global", "query", 6, 5},
};

static inline char ascii_lower(char c) { return c >= 'A' && c <= 'Z' ? (char)(c + ('a' - 'A')) : c; }

int mol_canonical_name(const char *name, size_t len, char *out, size_t outsize) {
  size_t first = 0;
  while (first < len && name[first] != '.') first++;
  size_t o = 0;
  const char *rep = NULL;
  size_t rl = 0;
  if (first < len && (first == 1 || first == 6)) {
    for (size_t i = 0; i < sizeof aliases / sizeof aliases[0]; i++) {
      size_t al = aliases[i].from_len;
      if (al != first) continue;
      size_t j = 0;
      while (j < al && ascii_lower(name[j]) == aliases[i].from[j]) j++;
      if (j == al) rep = aliases[i].to, rl = aliases[i].to_len;
    }
  }
  size_t start = 0;
  if (rep) {
    if (rl >= outsize) return -1;
    memcpy(out, rep, rl);
    o = rl;
    start = first;
  }
  for (size_t i = start; i < len; i++) {
    if (o + 1 >= outsize) return -1;
    out[o++] = ascii_lower(name[i]);
  }
  out[o] = '\0';
  return (int)o;
}
