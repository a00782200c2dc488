/* test_corpus.c — every distinct Molang expression of the vanilla pack
 * (MR_SHARED_DIR/molang/vanilla-corpus.jsonl) compiles without a diagnostic and evaluates
 * under the bindings of env.tsv; evaluation is deterministic. Prints the counts. */
#include <stdlib.h>

#include "mol_test.h"

/* ---- a small reader for the corpus lines: {"id": "...", "expr": "...", "arrays": {...}} -- */

/* Reads a JSON string at *p (which points at the opening quote) into out; advances *p. */
static bool json_string(const char **p, char *out, size_t outsize, size_t *outlen) {
  const char *s = *p;
  if (*s != '"') return false;
  s++;
  size_t o = 0;
  while (*s && *s != '"') {
    char c = *s++;
    if (c == '\\') {
      char esc = *s++;
      switch (esc) {
        case 'n': c = '\n'; break;
        case 't': c = '\t'; break;
        case 'r': c = '\r'; break;
        case 'b': c = '\b'; break;
        case 'f': c = '\f'; break;
        case 'u': {
          unsigned v = 0;
          for (int i = 0; i < 4 && *s; i++, s++) v = v * 16 + (unsigned)(*s <= '9' ? *s - '0' : (*s | 32) - 'a' + 10);
          c = v < 0x80 ? (char)v : '?';
          break;
        }
        default: c = esc; break;
      }
    }
    if (o + 1 < outsize) out[o++] = c;
  }
  if (*s != '"') return false;
  out[o] = '\0';
  *outlen = o;
  *p = s + 1;
  return true;
}

static const char *skip_ws(const char *s) {
  while (*s == ' ' || *s == '\t' || *s == ',' || *s == ':') s++;
  return s;
}

#define MAX_ARRAYS 8
#define MAX_ITEMS 64
typedef struct corpus_case {
  char id[64];
  char *expr;
  size_t len;
  mol_array arrays[MAX_ARRAYS];
  const char *items[MAX_ARRAYS][MAX_ITEMS];
  int narrays;
} corpus_case;

static bool parse_case(const char *line, corpus_case *c, mol_symtab *syms, char *buf, size_t bufsize) {
  memset(c->arrays, 0, sizeof c->arrays);
  c->narrays = 0;
  c->id[0] = '\0';
  c->expr = NULL;
  const char *p = strchr(line, '{');
  if (!p) return false;
  p++;
  char key[64];
  size_t kl;
  for (;;) {
    p = skip_ws(p);
    if (*p == '}' || !*p) break;
    if (!json_string(&p, key, sizeof key, &kl)) return false;
    p = skip_ws(p);
    if (strcmp(key, "id") == 0) {
      if (!json_string(&p, c->id, sizeof c->id, &kl)) return false;
    } else if (strcmp(key, "expr") == 0) {
      if (!json_string(&p, buf, bufsize, &c->len)) return false;
      c->expr = buf;
    } else if (strcmp(key, "arrays") == 0) {
      if (*p++ != '{') return false;
      for (;;) {
        p = skip_ws(p);
        if (*p == '}') {
          p++;
          break;
        }
        char name[256], item[256];
        size_t nl, il;
        if (!json_string(&p, name, sizeof name, &nl)) return false;
        p = skip_ws(p);
        if (*p++ != '[') return false;
        mol_array *a = c->narrays < MAX_ARRAYS ? &c->arrays[c->narrays] : NULL;
        int n = 0;
        for (;;) {
          p = skip_ws(p);
          if (*p == ']') {
            p++;
            break;
          }
          if (!json_string(&p, item, sizeof item, &il)) return false;
          char canon[300];
          int cl = mol_canonical_name(item, il, canon, sizeof canon);
          if (a && n < MAX_ITEMS && cl >= 0) c->items[c->narrays][n++] = mol_symtab_intern(syms, canon, (size_t)cl);
        }
        if (a) {
          char canon[300];
          int cl = mol_canonical_name(name, nl, canon, sizeof canon);
          a->name = mol_symtab_intern(syms, canon, cl > 0 ? (size_t)cl : 0);
          a->count = n;
          a->items = c->items[c->narrays];
          c->narrays++;
        }
      }
    } else {
      return false;
    }
  }
  return c->expr != NULL;
}

/* ---- env.tsv: NAME<TAB>VALUE ----------------------------------------------------------- */

typedef struct envline {
  char name[256];
  mol_value value;
  char str[64];
} envline;

typedef struct corpus_env {
  envline *lines;
  int n;
  mol_symtab *syms;
  int *plain; /* query id → env line (plain name, else name(*)), -1 */
  int nq;
} corpus_env;

static mol_value env_query(void *user, const mol_call *call) {
  corpus_env *e = user;
  mol_value none = {MOL_NULL, 0.0f, NULL};
  if (call->query_id >= e->nq || e->plain[call->query_id] < 0) return none;
  return e->lines[e->plain[call->query_id]].value;
}

static mol_value env_arrow(void *user, mol_value entity, const char *name) {
  corpus_env *e = user;
  (void)entity;
  char key[300];
  snprintf(key, sizeof key, "context.owning_entity->%s", name);
  for (int i = 0; i < e->n; i++)
    if (strcmp(e->lines[i].name, key) == 0) return e->lines[i].value;
  mol_value none = {MOL_NULL, 0.0f, NULL};
  return none;
}

static int load_env(corpus_env *e, const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[1024];
  int cap = 0;
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\r\n")] = '\0';
    if (!line[0] || line[0] == '#') continue;
    char *tab = strchr(line, '\t');
    if (!tab) continue;
    *tab = '\0';
    if (e->n == cap) {
      cap = cap ? cap * 2 : 1024;
      e->lines = realloc(e->lines, (size_t)cap * sizeof *e->lines);
    }
    envline *l = &e->lines[e->n++];
    snprintf(l->name, sizeof l->name, "%.255s", line);
    const char *v = tab + 1;
    if (v[0] == '\'') {
      snprintf(l->str, sizeof l->str, "%.63s", v + 1);
      char *q = strchr(l->str, '\'');
      if (q) *q = '\0';
      l->value = mol_str(l->str);
    } else {
      l->value = mol_num(strtof(v, NULL));
    }
  }
  fclose(f);
  return 0;
}

static int env_index(const corpus_env *e, const char *name) {
  for (int i = 0; i < e->n; i++)
    if (strcmp(e->lines[i].name, name) == 0) return i;
  return -1;
}

int main(void) {
  const char *corpus_path = MR_SHARED_DIR "/molang/vanilla-corpus.jsonl";
  const char *env_path = MR_SHARED_DIR "/molang/env.tsv";
  FILE *f = fopen(corpus_path, "r");
  if (!f) CHECK_SKIP("%s is absent", corpus_path);
  corpus_env env = {0};
  if (load_env(&env, env_path) != 0) CHECK_SKIP("%s is absent", env_path);

  mol_symtab *syms = mol_symtab_create();
  mr_arena arena;
  mr_arena_init(&arena, 1 << 20);
  mr_diags diags;
  mr_diags_init(&diags);
  env.syms = syms;

  /* compile everything first (names are interned as they come) */
  int ncases = 0, failed = 0, constants = 0, side = 0;
  size_t bytes = 0;
  char line[70000], buf[70000];
  corpus_case *cases = calloc(4096, sizeof *cases);
  mol_program **progs = calloc(4096, sizeof *progs);
  while (fgets(line, sizeof line, f) && ncases < 4096) {
    if (line[0] != '{') continue;
    corpus_case *c = &cases[ncases];
    if (!parse_case(line, c, syms, buf, sizeof buf)) {
      CHECK_FAIL_("unreadable corpus line %d", ncases + 1);
      continue;
    }
    int before = diags.count;
    mol_origin origin = {"vanilla-corpus.jsonl", 0, 0, c->id};
    progs[ncases] = mol_compile(syms, &arena, c->expr, c->len, &origin, &diags);
    if (!progs[ncases]) {
      failed++;
      if (failed <= 10 && diags.count > before)
        fprintf(stderr, "%s: %d:%d: %s\n", c->id, diags.items[before].line, diags.items[before].col,
                diags.items[before].message);
    } else {
      constants += mol_program_constant_value(progs[ncases], NULL);
      side += mol_program_has_side_effects(progs[ncases]);
    }
    bytes += c->len;
    ncases++;
  }
  fclose(f);
  CHECK_INT(ncases, 2319);
  CHECK_INT(failed, 0);
  CHECK_INT(diags.count, 0);

  /* bindings: queries by id (plain name, else name(*)), variables, contexts, temps, this */
  env.nq = mol_symtab_query_count(syms);
  env.plain = malloc((size_t)(env.nq ? env.nq : 1) * sizeof *env.plain);
  mol_query_fn *queries = malloc((size_t)(env.nq ? env.nq : 1) * sizeof *queries);
  int bound_queries = 0;
  for (int q = 0; q < env.nq; q++) {
    char star[300];
    const char *name = mol_symtab_query_name(syms, q);
    snprintf(star, sizeof star, "%s(*)", name);
    env.plain[q] = env_index(&env, name);
    if (env.plain[q] < 0) env.plain[q] = env_index(&env, star);
    bound_queries += env.plain[q] >= 0;
    queries[q] = env_query;
  }
  mol_vars base;
  mol_vars_init(&base, syms);
  mol_vars context;
  context.count = mol_symtab_context_count(syms);
  context.slots = calloc((size_t)(context.count ? context.count : 1), sizeof *context.slots);
  mol_vars_clear(&context);
  float this_value = 0.0f;
  for (int i = 0; i < env.n; i++) {
    const envline *l = &env.lines[i];
    int id;
    if ((id = mol_symtab_find_variable(syms, l->name)) >= 0 && id < base.count) base.slots[id] = l->value;
    if ((id = mol_symtab_find_context(syms, l->name)) >= 0 && id < context.count) context.slots[id] = l->value;
    if (strcmp(l->name, "this") == 0) this_value = l->value.num;
  }
  int ent = mol_symtab_find_context(syms, "context.owning_entity");
  if (ent >= 0 && ent < context.count) context.slots[ent].kind = MOL_ENTITY, context.slots[ent].num = 0.0f;

  /* evaluate each case twice from the bindings alone: the results must agree bit for bit */
  mol_vars vars;
  mol_vars_init(&vars, syms);
  mol_stats total = {0};
  int evaluated = 0, strings = 0, nonfinite = 0, mismatched = 0;
  for (int i = 0; i < ncases; i++) {
    if (!progs[i]) continue;
    mol_value temps[256];
    int nt = mol_program_temp_count(progs[i]);
    for (int t = 0; t < nt && t < 256; t++) {
      int k = env_index(&env, mol_program_temp_name(progs[i], t));
      temps[t] = k >= 0 ? env.lines[k].value : (mol_value){MOL_NULL, 0.0f, NULL};
    }
    mol_value r[2];
    for (int pass = 0; pass < 2; pass++) {
      mol_vars_copy(&vars, &base);
      mol_ctx c;
      mol_ctx_init(&c, syms);
      c.vars = &vars;
      c.context = &context;
      c.queries = queries;
      c.n_queries = env.nq;
      c.user = &env;
      c.this_value = this_value;
      c.arrays = cases[i].arrays;
      c.n_arrays = cases[i].narrays;
      c.arrow = env_arrow;
      c.temp_init = temps;
      c.n_temp_init = nt;
      c.seed = 1234;
      r[pass] = mol_eval(progs[i], &c);
      if (pass == 0) {
        total.unknown_query += c.stats.unknown_query;
        total.unset_variable += c.stats.unset_variable;
        total.div_by_zero += c.stats.div_by_zero;
        total.budget_exceeded += c.stats.budget_exceeded;
        total.bad_type += c.stats.bad_type;
        total.bad_reference += c.stats.bad_reference;
      }
    }
    evaluated++;
    if (r[0].kind == MOL_STR) strings++;
    else if (!isfinite(r[0].num)) nonfinite++;
    bool same = r[0].kind == r[1].kind &&
                (r[0].kind == MOL_STR ? r[0].str == r[1].str : memcmp(&r[0].num, &r[1].num, sizeof(float)) == 0);
    mismatched += !same;
  }
  CHECK_INT(evaluated, 2319);
  CHECK_INT(mismatched, 0);
  CHECK_INT(total.budget_exceeded, 0);
  /* render-controller arrays always resolve */
  CHECK_INT(total.bad_reference, 0);
  printf("corpus: %d expressions (%zu bytes), %d compiled, %d syntax errors, %d evaluated, %d constants, "
         "%d with statements, %d string results, %d non-finite\n",
         ncases, bytes, ncases - failed, failed, evaluated, constants, side, strings, nonfinite);
  printf("queries: %d distinct, %d bound by env.tsv; runtime events: %u unknown query, %u unset variable, "
         "%u division by zero, %u bad type\n",
         env.nq, bound_queries, total.unknown_query, total.unset_variable, total.div_by_zero, total.bad_type);

  mol_vars_fini(&vars);
  mol_vars_fini(&base);
  free(context.slots);
  free(queries);
  free(env.plain);
  free(env.lines);
  free(cases);
  free(progs);
  mr_diags_fini(&diags);
  mr_arena_fini(&arena);
  mol_symtab_destroy(syms);
  return check_summary("molang.corpus");
}
