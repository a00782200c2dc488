/* mol_test.h — helpers shared by the Molang tests: a fake entity (a few queries), compile-and-
 * evaluate in one call, and expectation macros on numbers, strings and diagnostics. */
#ifndef MR_MOL_TEST_H
#define MR_MOL_TEST_H

#include <math.h>
#include <string.h>

#include "check.h"
#include "molang.h"

typedef struct mt_env {
  mol_symtab *syms;
  mr_arena arena;
  mr_diags diags;
  mol_vars vars;
  mol_ctx ctx;
  mol_query_fn queries[256];
} mt_env;

/* Fake queries: query.anim_time = 0.75, query.life_time = 2, query.is_baby = 1,
 * query.variant = 5, query.get_name = 'toast', query.add(a, b) = a + b,
 * query.count_args(...) = nargs, query.bone_origin('x').y = 3 (member y) else 1,
 * query.id(x) = x, query.unknown_here returns NULL (unbound). Everything else has no handler. */
static mol_value mt_query(void *user, const mol_call *call) {
  mt_env *e = user;
  const char *n = mol_symtab_query_name(e->syms, call->query_id);
  if (strcmp(n, "query.anim_time") == 0) return mol_num(0.75f);
  if (strcmp(n, "query.life_time") == 0) return mol_num(2.0f);
  if (strcmp(n, "query.is_baby") == 0) return mol_num(1.0f);
  if (strcmp(n, "query.variant") == 0) return mol_num(5.0f);
  if (strcmp(n, "query.get_name") == 0) return mol_str("toast");
  if (strcmp(n, "query.add") == 0 && call->nargs == 2) return mol_num(call->args[0].num + call->args[1].num);
  if (strcmp(n, "query.id") == 0 && call->nargs == 1) return call->args[0];
  if (strcmp(n, "query.count_args") == 0) return mol_num((float)call->nargs);
  if (strcmp(n, "query.is_name") == 0 && call->nargs == 1 && call->args[0].kind == MOL_STR)
    return mol_num(strcmp(call->args[0].str, "Steve") == 0 ? 1.0f : 0.0f);
  if (strcmp(n, "query.bone_origin") == 0) return mol_num(call->member && strcmp(call->member, "y") == 0 ? 3.0f : 1.0f);
  mol_value none = {MOL_NULL, 0.0f, NULL};
  return none;
}

static inline void mt_init(mt_env *e) {
  memset(e, 0, sizeof *e);
  e->syms = mol_symtab_create();
  mr_arena_init(&e->arena, 0);
  mr_diags_init(&e->diags);
  static const char *const known[] = {"query.anim_time", "query.life_time", "query.is_baby", "query.variant",
                                      "query.get_name", "query.add", "query.count_args", "query.is_name",
                                      "query.bone_origin", "query.unknown_here", "query.id"};
  for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
    int id = mol_symtab_query(e->syms, known[i]);
    if (id >= 0 && id < 256) e->queries[id] = mt_query;
  }
}

static inline void mt_fini(mt_env *e) {
  mol_vars_fini(&e->vars);
  mr_diags_fini(&e->diags);
  mr_arena_fini(&e->arena);
  mol_symtab_destroy(e->syms);
}

static inline mol_program *mt_compile(mt_env *e, const char *src) {
  mr_diags_clear(&e->diags);
  return mol_compile(e->syms, &e->arena, src, strlen(src), NULL, &e->diags);
}

/* Compiles and evaluates src with a fresh variable store; NaN kind MOL_NULL on a compile error. */
static inline mol_value mt_eval(mt_env *e, const char *src) {
  mol_program *p = mt_compile(e, src);
  if (!p) {
    mol_value bad = {MOL_NULL, NAN, NULL};
    return bad;
  }
  mol_vars_fini(&e->vars);
  mol_vars_init(&e->vars, e->syms);
  mol_stats keep = e->ctx.stats;
  uint64_t seed = e->ctx.seed;
  float this_value = e->ctx.this_value;
  const mol_array *arrays = e->ctx.arrays;
  int n_arrays = e->ctx.n_arrays;
  mol_ctx_init(&e->ctx, e->syms);
  e->ctx.stats = keep;
  e->ctx.seed = seed;
  e->ctx.this_value = this_value;
  e->ctx.arrays = arrays;
  e->ctx.n_arrays = n_arrays;
  e->ctx.vars = &e->vars;
  e->ctx.queries = e->queries;
  e->ctx.n_queries = 256;
  e->ctx.user = e;
  return mol_eval(p, &e->ctx);
}

static inline float mt_num(mt_env *e, const char *src) {
  mol_value v = mt_eval(e, src);
  return v.kind == MOL_NUM ? v.num : NAN;
}

/* Exact (bit-level for non-NaN) equality of a result with an expected float. */
#define EXPECT_NUM(env, src, want)                                                        \
  do {                                                                                    \
    mol_value v_ = mt_eval((env), (src));                                                 \
    float w_ = (float)(want);                                                             \
    if (v_.kind == MOL_NUM && (v_.num == w_ || (isnan(v_.num) && isnan(w_)))) check_passed_++; \
    else if (v_.kind == MOL_NULL && isnan(v_.num) && (env)->diags.count)                  \
      CHECK_FAIL_("%.80s: compile error %s", (src), (env)->diags.items[0].message);          \
    else CHECK_FAIL_("%.80s => kind %d %.9g, want %.9g", (src), (int)v_.kind, (double)v_.num, (double)w_); \
  } while (0)

#define EXPECT_NEAR(env, src, want, eps)                                                  \
  do {                                                                                    \
    mol_value v_ = mt_eval((env), (src));                                                 \
    double w_ = (double)(want);                                                           \
    if (v_.kind == MOL_NUM && fabs((double)v_.num - w_) <= (eps)) check_passed_++;        \
    else if (v_.kind == MOL_NULL && (env)->diags.count)                                   \
      CHECK_FAIL_("%.80s: compile error %s", (src), (env)->diags.items[0].message);          \
    else CHECK_FAIL_("%.80s => kind %d %.9g, want %.9g", (src), (int)v_.kind, (double)v_.num, w_); \
  } while (0)

#define EXPECT_STR(env, src, want)                                                        \
  do {                                                                                    \
    mol_value v_ = mt_eval((env), (src));                                                 \
    if (v_.kind == MOL_STR && v_.str && strcmp(v_.str, (want)) == 0) check_passed_++;     \
    else CHECK_FAIL_("%.80s => kind %d '%s', want '%s'", (src), (int)v_.kind, v_.kind == MOL_STR && v_.str ? v_.str : "", (want)); \
  } while (0)

#endif
