/* fuzz_molang — mol_compile + mol_eval (src/molang/molang.h) on arbitrary text, with a small
 * query table, variables, an array, an arrow handler and a bounded budget: must never hang
 * or crash, and evaluating twice with the same seed must give the same result. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "molang.h"

#define FUZZ_BUDGET 20000u

static mol_value q_const(void *user, const mol_call *call) {
  (void)user;
  return mol_num(0.25f + (float)call->query_id + (float)call->nargs);
}
static mol_value q_args(void *user, const mol_call *call) {
  (void)user;
  float sum = 0.0f;
  for (int i = 0; i < call->nargs; i++) sum += call->args[i].kind == MOL_NUM ? call->args[i].num : 1.0f;
  if (call->member && call->member[0] == 'y') sum += 2.0f;
  return mol_num(sum);
}
static mol_value q_null(void *user, const mol_call *call) {
  (void)user, (void)call;
  mol_value v = {MOL_NULL, 0.0f, NULL};
  return v;
}
static mol_value q_entity(void *user, const mol_call *call) {
  (void)user, (void)call;
  mol_value v = {MOL_ENTITY, 7.0f, NULL};
  return v;
}
static mol_value q_string(void *user, const mol_call *call) {
  (void)call;
  return mol_str((const char *)user);
}
static mol_value arrow(void *user, mol_value entity, const char *canonical_name) {
  (void)user;
  return mol_num(entity.num + (float)strlen(canonical_name));
}

static int same(mol_value a, mol_value b) {
  if (a.kind != b.kind || a.str != b.str) return 0;
  return memcmp(&a.num, &b.num, sizeof a.num) == 0; /* bitwise: NaN == NaN */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mol_symtab *syms = mol_symtab_create();
  if (!syms) return 0;
  mr_arena arena;
  mr_arena_init(&arena, 0);
  mr_diags d;
  mr_diags_init(&d);
  /* Queries registered before compiling so they get handlers; others stay unknown. */
  static const char *const names[] = {"query.anim_time", "query.life_time", "query.bone_origin",
                                      "query.is_baby", "query.target", "query.skin_name"};
  mol_query_fn fns[] = {q_const, q_const, q_args, q_null, q_entity, q_string};
  int n_q = 0;
  for (int i = 0; i < (int)(sizeof names / sizeof *names); i++) {
    int id = mol_symtab_query(syms, names[i]);
    if (id + 1 > n_q) n_q = id + 1;
  }
  mol_query_fn table[16] = {0};
  if (n_q > 16) n_q = 16;
  for (int i = 0; i < (int)(sizeof names / sizeof *names); i++) {
    int id = mol_symtab_find_query(syms, names[i]);
    if (id >= 0 && id < n_q) table[id] = fns[i];
  }
  const char *skin = mol_symtab_intern(syms, "texture.default", 15);
  const char *items[] = {skin, mol_symtab_intern(syms, "texture.other", 13)};
  mol_array arr = {mol_symtab_intern(syms, "array.skins", 11), 2, items};

  mol_origin origin = {"fuzz.json", 3, 10, "fuzz[0]"};
  mol_program *p = mol_compile(syms, &arena, (const char *)data, size, &origin, &d);
  if (p) {
    float k;
    mol_value kv;
    int constant = mol_program_constant(p, &k);
    mol_program_constant_value(p, &kv);
    for (int i = 0; i < mol_program_temp_count(p); i++) (void)mol_program_temp_name(p, i);
    (void)mol_program_size(p);
    (void)mol_program_source(p);
    (void)mol_program_has_side_effects(p);

    mol_vars vars, vars2;
    mol_vars_init(&vars, syms);
    mol_vars_init(&vars2, syms);
    mol_ctx c;
    mol_ctx_init(&c, syms);
    c.vars = &vars;
    c.queries = table;
    c.n_queries = n_q;
    c.user = (void *)skin;
    c.this_value = 0.5f;
    c.arrays = &arr;
    c.n_arrays = 1;
    c.seed = 42;
    c.budget = FUZZ_BUDGET;
    c.arrow = arrow;
    mol_value r1 = mol_eval(p, &c);
    (void)mol_eval_num(p, &c); /* second run sees the variables the first one wrote */
    mol_stats_report(&c.stats, p, &origin, &d);

    /* Determinism: a fresh store and the same seed give the same value. */
    mol_ctx c2 = c;
    c2.vars = &vars2;
    memset(&c2.stats, 0, sizeof c2.stats);
    mol_value r2 = mol_eval(p, &c2);
    if (!same(r1, r2)) abort();
    if (constant && !c.stats.budget_exceeded && r1.kind == MOL_NUM && memcmp(&k, &r1.num, sizeof k) != 0 &&
        !(isnan(k) && isnan(r1.num)))
      abort(); /* folded and evaluated agree */
    mol_vars_fini(&vars);
    mol_vars_fini(&vars2);
  }
  mr_diags_fini(&d);
  mr_arena_fini(&arena);
  mol_symtab_destroy(syms);
  return 0;
}
