/* test_vm.c — the engine around the language: folded and unfolded code agree bit for bit
 * (NaN, -0.0 and division by zero are never folded), mol_program_constant, the symtab and
 * canonical names, the variable store, caller hooks (temp_init, on_write, context writes),
 * random call sites, and the VM on deep but legal stacks. */
#include <stdlib.h>

#include "mol_test.h"

static uint32_t bits(float x) {
  uint32_t b;
  memcpy(&b, &x, sizeof b);
  return b;
}

/* Each pair computes the same thing with literals (foldable) and through query.id (not). */
static void folding(mt_env *e) {
  static const struct {
    const char *folded, *runtime;
    bool constant; /* is the folded form a constant program? */
  } pairs[] = {
      {"1/3", "q.id(1)/q.id(3)", true},
      {"0.1 + 0.2", "q.id(0.1) + q.id(0.2)", true},
      {"16777216 + 1", "q.id(16777216) + q.id(1)", true}, /* float rounding, not double */
      {"2 - 5 * 3", "q.id(2) - q.id(5) * q.id(3)", true},
      {"-0", "-q.id(0)", false},                          /* -0.0 is not folded */
      {"0 * -1", "q.id(0) * q.id(-1)", false},            /* a -0.0 result is not folded */
      {"1/0", "q.id(1)/q.id(0)", false},                  /* division by zero: counted at run time */
      {"0/0", "q.id(0)/q.id(0)", false},
      {"math.sqrt(-1)", "math.sqrt(q.id(-1))", false},    /* NaN */
      {"math.ln(0)", "math.ln(q.id(0))", true},           /* -inf is a value like any other */
      {"math.sin(30)", "math.sin(q.id(30))", true},
      {"math.cos(123.4)", "math.cos(q.id(123.4))", true},
      {"math.pow(2, 0.5)", "math.pow(q.id(2), q.id(0.5))", true},
      {"math.mod(-7.5, 2)", "math.mod(q.id(-7.5), q.id(2))", true},
      {"math.mod(1, 0)", "math.mod(q.id(1), q.id(0))", false},
      {"math.ease_in_out_back(0, 1, 0.3)", "math.ease_in_out_back(q.id(0), q.id(1), q.id(0.3))", true},
      {"math.lerprotate(170, -170, 0.25)", "math.lerprotate(q.id(170), q.id(-170), q.id(0.25))", true},
      {"1 < 2 && 3 >= 3", "q.id(1) < q.id(2) && q.id(3) >= q.id(3)", true},
      {"!0 || 0", "!q.id(0) || q.id(0)", true},
      {"'a' == 'a'", "q.id('a') == q.id('a')", true},
      {"math.round(-2.5) * math.sign(0)", "math.round(q.id(-2.5)) * math.sign(q.id(0))", true},
      {"math.abs(-0)", "math.abs(q.id(-0))", false}, /* the argument -0 is not a constant */
  };
  for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
    mol_program *p = mt_compile(e, pairs[i].folded);
    CHECK_MSG(p != NULL, "%s does not compile", pairs[i].folded);
    if (!p) continue;
    float k;
    bool is_const = mol_program_constant(p, &k);
    CHECK_MSG(is_const == pairs[i].constant, "%s: constant %d, want %d", pairs[i].folded, is_const, pairs[i].constant);
    mol_value a = mt_eval(e, pairs[i].folded), b = mt_eval(e, pairs[i].runtime);
    bool same = a.kind == b.kind && (isnan(a.num) ? isnan(b.num) : bits(a.num) == bits(b.num));
    CHECK_MSG(same, "%s = %.9g (%08x), %s = %.9g (%08x)", pairs[i].folded, (double)a.num, bits(a.num), pairs[i].runtime,
              (double)b.num, bits(b.num));
    if (is_const) CHECK_MSG(bits(k) == bits(a.num), "%s: constant differs from evaluation", pairs[i].folded);
  }
  /* -0 really is negative zero at run time */
  CHECK(signbit(mt_num(e, "-0")));
  uint32_t dz = e->ctx.stats.div_by_zero;
  CHECK_NEAR(mt_num(e, "1/0"), 0, 0);
  CHECK_INT(e->ctx.stats.div_by_zero, dz + 1);
  /* string constants */
  mol_value v;
  mol_program *p = mt_compile(e, "texture.default");
  CHECK(p && mol_program_constant_value(p, &v) && v.kind == MOL_STR && strcmp(v.str, "texture.default") == 0);
  CHECK(p && !mol_program_constant(p, NULL)); /* not a float */
  p = mt_compile(e, "q.anim_time");
  CHECK(p && !mol_program_constant_value(p, NULL));
  p = mt_compile(e, "v.x = 1; return 1;");
  CHECK(p && !mol_program_constant(p, NULL)); /* side effects are never constant */
  p = mt_compile(e, "{ v.x = 1; } + 2");
  CHECK(p && !mol_program_constant(p, NULL));
  float k;
  p = mt_compile(e, "(2 + 3) * 4 - math.pi * 0");
  CHECK(p && mol_program_constant(p, &k) && k == 20.0f);
  CHECK(mt_compile(e, "12.5") && mol_program_constant(mt_compile(e, "12.5"), &k) && k == 12.5f);
  CHECK(mol_program_constant(mt_compile(e, "1; 2;"), &k) && k == 0.0f); /* complex, no return: 0 */
  CHECK(!mol_program_constant(mt_compile(e, "q.add(1, 2); 2;"), &k)); /* a query call is not dropped */
}

static void names(mt_env *e) {
  char out[64];
  CHECK(mol_canonical_name("Q.Anim_Time", 11, out, sizeof out) == 15 && strcmp(out, "query.anim_time") == 0);
  mol_canonical_name("v.Location.X", 12, out, sizeof out);
  CHECK_STR(out, "variable.location.x");
  mol_canonical_name("t.a", 3, out, sizeof out);
  CHECK_STR(out, "temp.a");
  mol_canonical_name("C.item_slot", 11, out, sizeof out);
  CHECK_STR(out, "context.item_slot");
  mol_canonical_name("global.frame_alpha", 18, out, sizeof out);
  CHECK_STR(out, "query.frame_alpha");
  mol_canonical_name("Math.Sin", 8, out, sizeof out);
  CHECK_STR(out, "math.sin");
  mol_canonical_name("vx.a", 4, out, sizeof out); /* only whole first components are aliases */
  CHECK_STR(out, "vx.a");
  mol_canonical_name("query.q.v", 9, out, sizeof out);
  CHECK_STR(out, "query.q.v");
  CHECK_INT(mol_canonical_name("variable.abcdef", 15, out, 8), -1);

  mol_symtab *s = e->syms;
  int a = mol_symtab_variable(s, "variable.vmtest");
  CHECK(a >= 0 && mol_symtab_variable(s, "variable.vmtest") == a);
  CHECK_INT(mol_symtab_find_variable(s, "variable.vmtest"), a);
  CHECK_INT(mol_symtab_find_variable(s, "variable.vmtest_absent"), -1);
  CHECK_STR(mol_symtab_variable_name(s, a), "variable.vmtest");
  CHECK(mol_symtab_variable_name(s, -1) == NULL);
  CHECK(mol_symtab_variable_name(s, mol_symtab_variable_count(s)) == NULL);
  int q = mol_symtab_query(s, "query.vmtest");
  CHECK(q >= 0 && mol_symtab_find_query(s, "query.vmtest") == q);
  CHECK_STR(mol_symtab_query_name(s, q), "query.vmtest");
  int c = mol_symtab_context(s, "context.vmtest");
  CHECK(c >= 0 && mol_symtab_find_context(s, "context.vmtest") == c && c < mol_symtab_context_count(s));
  const char *i1 = mol_symtab_intern(s, "Hello there", 5), *i2 = mol_symtab_intern(s, "Hello", 5);
  CHECK(i1 == i2 && strcmp(i1, "Hello") == 0);
  CHECK(mol_symtab_intern(s, "hello", 5) != i1); /* strings keep their case */
  /* names used by a program resolve to the same ids, through aliases and case */
  mol_program *p = mt_compile(e, "V.VmTest + Q.VmTest + c.vmtest");
  CHECK(p != NULL);
  CHECK_INT(mol_symtab_find_variable(s, "variable.vmtest"), a);
  /* struct members have their parents */
  CHECK(mt_compile(e, "v.sa.sb.sc = 1;") != NULL);
  CHECK(mol_symtab_find_variable(s, "variable.sa.sb") >= 0 && mol_symtab_find_variable(s, "variable.sa") >= 0);
}

static mol_value one_query(void *user, const mol_call *call) {
  (void)user, (void)call;
  return mol_num(1.0f);
}

struct writes {
  int n;
  int space[8], id[8];
  float value[8];
};
static void on_write(void *user, int space, int id, mol_value v) {
  struct writes *w = user;
  if (w->n < 8) w->space[w->n] = space, w->id[w->n] = id, w->value[w->n] = v.num, w->n++;
}

static void stores_and_hooks(mt_env *e) {
  mol_symtab *s = e->syms;
  mol_program *p = mt_compile(e, "v.hx = t.in * 2; t.out = 5; c.cw = 7; return v.hx;");
  CHECK(p != NULL);
  if (!p) return;
  CHECK_INT(mol_program_temp_count(p), 2);
  CHECK_STR(mol_program_temp_name(p, 0), "temp.in");
  CHECK_STR(mol_program_temp_name(p, 1), "temp.out");
  CHECK(mol_program_temp_name(p, 2) == NULL);
  mol_vars vars, ctxv;
  mol_vars_init(&vars, s);
  ctxv.count = mol_symtab_context_count(s);
  ctxv.slots = calloc((size_t)ctxv.count, sizeof *ctxv.slots);
  mol_vars_clear(&ctxv);
  mol_value temps[2] = {mol_num(1.5f), {MOL_NULL, 0, NULL}};
  struct writes w = {0};
  mol_ctx c;
  mol_ctx_init(&c, s);
  CHECK_INT(c.budget, MOL_DEFAULT_BUDGET);
  c.vars = &vars;
  c.context = &ctxv;
  c.temp_init = temps;
  c.n_temp_init = 2;
  c.on_write = on_write;
  c.user = &w;
  CHECK_NEAR(mol_eval_num(p, &c), 3, 0);
  CHECK_INT(w.n, 3);
  CHECK(w.space[0] == MOL_SPACE_VARIABLE && w.id[0] == mol_symtab_find_variable(s, "variable.hx") && w.value[0] == 3);
  CHECK(w.space[1] == MOL_SPACE_TEMP && w.id[1] == 1 && w.value[1] == 5);
  CHECK(w.space[2] == MOL_SPACE_CONTEXT && w.id[2] == mol_symtab_find_context(s, "context.cw") && w.value[2] == 7);
  int cw = mol_symtab_find_context(s, "context.cw");
  CHECK(ctxv.slots[cw].kind == MOL_NUM && ctxv.slots[cw].num == 7);
  /* the store keeps values between evaluations (per entity), temps do not */
  int hx = mol_symtab_find_variable(s, "variable.hx");
  CHECK(vars.slots[hx].kind == MOL_NUM && vars.slots[hx].num == 3);
  /* copy, clear, resize */
  mol_vars other;
  mol_vars_init(&other, s);
  mol_vars_copy(&other, &vars);
  CHECK(other.slots[hx].num == 3);
  mol_vars_clear(&other);
  CHECK(other.slots[hx].kind == MOL_NULL);
  int before = other.count;
  CHECK(mt_compile(e, "v.brand_new_after_init = 1;") != NULL);
  CHECK(mol_vars_resize(&other, s) && other.count == before + 1 && other.slots[before].kind == MOL_NULL);
  /* a store sized before a name existed: writes past it are ignored, reads are unset */
  mol_program *late = mt_compile(e, "v.later_name = 4; return v.later_name ?? -1;");
  c.vars = &other;
  c.on_write = NULL;
  CHECK_NEAR(mol_eval_num(late, &c), -1, 0);
  mol_vars_fini(&other);
  mol_vars_fini(&vars);
  free(ctxv.slots);
  /* NULL vars: reads are 0, writes ignored */
  mol_ctx_init(&c, s);
  CHECK_NEAR(mol_eval_num(mt_compile(e, "v.z = 3; return v.z;"), &c), 0, 0);
  /* NULL program */
  CHECK_NEAR(mol_eval_num(NULL, &c), 0, 0);
  /* a string read as a number is bad_type */
  mol_ctx_init(&c, s);
  CHECK_NEAR(mol_eval_num(mt_compile(e, "texture.x"), &c), 0, 0);
  CHECK_INT(c.stats.bad_type, 1);
  CHECK_NEAR(mol_eval_num(mt_compile(e, "'abc' + 1"), &c), 1, 0);
  CHECK_INT(c.stats.bad_type, 2);
  /* query table shorter than the ids: unknown, counted */
  mol_query_fn table[1] = {one_query};
  mol_ctx_init(&c, s);
  c.queries = table;
  c.n_queries = 1;
  mol_program *qp = mt_compile(e, "q.vm_unknown_query_x");
  CHECK_NEAR(mol_eval_num(qp, &c), 0, 0);
  CHECK_INT(c.stats.unknown_query, 1);
}

static void random_sites(mt_env *e) {
  e->ctx.seed = 7;
  /* two call sites of one expression draw different numbers */
  CHECK(mt_num(e, "math.random(0, 1) - math.random(0, 1)") != 0.0f);
  /* the draw depends on (seed, site, index) only: evaluating twice gives the same */
  mol_program *p = mt_compile(e, "math.random(0, 100)");
  mol_ctx c;
  mol_ctx_init(&c, e->syms);
  c.seed = 99;
  float a = mol_eval_num(p, &c), b = mol_eval_num(p, &c);
  CHECK(a == b);
  /* uniform enough: the mean of 2000 seeds is near 50 */
  double sum = 0;
  for (int s = 0; s < 2000; s++) {
    c.seed = (uint64_t)s * 7919u;
    sum += mol_eval_num(p, &c);
  }
  CHECK_NEAR(sum / 2000, 50, 3);
  e->ctx.seed = 0;
}

static void deep_stacks(mt_env *e) {
  /* a right-nested chain keeps every left operand on the stack: 200 deep */
  char *s = malloc(200 * 16 + 16), *p = s;
  for (int i = 0; i < 200; i++) p += sprintf(p, "q.is_baby+(");
  p += sprintf(p, "0");
  for (int i = 0; i < 200; i++) *p++ = ')';
  *p = '\0';
  EXPECT_NUM(e, s, 200);
  free(s);
  /* many arguments at many levels */
  EXPECT_NUM(e, "math.clamp(math.clamp(q.variant, 0, 3), math.min(1, 2), math.max(q.is_baby, 2.5))", 2.5);
}

int main(void) {
  mt_env e;
  mt_init(&e);
  folding(&e);
  names(&e);
  stores_and_hooks(&e);
  random_sites(&e);
  deep_stacks(&e);
  mt_fini(&e);
  return check_summary("molang.vm");
}
