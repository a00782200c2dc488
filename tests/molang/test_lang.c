/* test_lang.c — the Molang language: literals, every operator and precedence level of
 * bedrock-format.md §7.2, names and aliases, queries, ??, ->, resources and arrays,
 * statements, blocks, loops, struct copies. Expected values worked by hand. */
#include "mol_test.h"

static void literals(mt_env *e) {
  EXPECT_NUM(e, "12", 12);
  EXPECT_NUM(e, "1.5", 1.5);
  EXPECT_NUM(e, ".5", 0.5);
  EXPECT_NUM(e, "10.", 10);
  EXPECT_NUM(e, "1.0f", 1);
  EXPECT_NUM(e, "2.5F * 2", 5);
  EXPECT_NUM(e, "0.1", 0.1f); /* single precision, as the game */
  EXPECT_NUM(e, "true", 1);
  EXPECT_NUM(e, "TRUE + False", 1);
  EXPECT_STR(e, "'Hello'", "Hello"); /* case kept inside strings */
  EXPECT_NUM(e, "", 0);              /* empty text reads 0 */
  EXPECT_NUM(e, "  \n\t 3 ", 3);
}

static void operators(mt_env *e) {
  /* arithmetic */
  EXPECT_NUM(e, "7 + 2", 9);
  EXPECT_NUM(e, "7 - 2", 5);
  EXPECT_NUM(e, "7 * 2", 14);
  EXPECT_NUM(e, "7 / 2", 3.5);
  EXPECT_NUM(e, "-7", -7);
  EXPECT_NUM(e, "--7", 7);
  EXPECT_NUM(e, "- -7", 7);
  EXPECT_NUM(e, "!0", 1);
  EXPECT_NUM(e, "!5", 0);
  EXPECT_NUM(e, "!!5", 1);
  /* comparison and equality: 1.0 / 0.0 */
  EXPECT_NUM(e, "1 < 2", 1);
  EXPECT_NUM(e, "2 < 2", 0);
  EXPECT_NUM(e, "2 <= 2", 1);
  EXPECT_NUM(e, "3 <= 2", 0);
  EXPECT_NUM(e, "3 > 2", 1);
  EXPECT_NUM(e, "2 > 2", 0);
  EXPECT_NUM(e, "2 >= 2", 1);
  EXPECT_NUM(e, "1 >= 2", 0);
  EXPECT_NUM(e, "2 == 2", 1);
  EXPECT_NUM(e, "2 == 3", 0);
  EXPECT_NUM(e, "2 != 3", 1);
  EXPECT_NUM(e, "2 != 2", 0);
  /* logic returns 1/0, any non-zero is true */
  EXPECT_NUM(e, "5 && 3", 1);
  EXPECT_NUM(e, "5 && 0", 0);
  EXPECT_NUM(e, "0 || 0.5", 1);
  EXPECT_NUM(e, "0 || 0", 0);
  EXPECT_NUM(e, "q.life_time && q.anim_time", 1);
  EXPECT_NUM(e, "q.life_time && 0", 0);
  EXPECT_NUM(e, "0 || q.anim_time", 1);
  /* short circuit: the right side is not evaluated (no write) */
  EXPECT_NUM(e, "0 && (v.x = 5); return v.x ?? 9;", 9);
  EXPECT_NUM(e, "1 || (v.x = 5); return v.x ?? 9;", 9);
  EXPECT_NUM(e, "1 && (v.x = 5); return v.x ?? 9;", 5);
  /* ternary and binary ?: */
  EXPECT_NUM(e, "1 ? 2 : 3", 2);
  EXPECT_NUM(e, "0 ? 2 : 3", 3);
  EXPECT_NUM(e, "q.is_baby ? 2", 2);
  EXPECT_NUM(e, "(q.is_baby - 1) ? 2", 0);
  /* only one branch runs */
  EXPECT_NUM(e, "1 ? (v.a = 1) : (v.b = 2); return (v.a ?? 0) * 10 + (v.b ?? 0);", 10);
}

static void precedence(mt_env *e) {
  EXPECT_NUM(e, "1 + 2 * 3", 7);          /* * over + */
  EXPECT_NUM(e, "(1 + 2) * 3", 9);
  EXPECT_NUM(e, "10 - 4 - 3", 3);         /* left to right */
  EXPECT_NUM(e, "16 / 4 / 2", 2);
  EXPECT_NUM(e, "2 * 3 / 4", 1.5);
  EXPECT_NUM(e, "-2 * 3", -6);            /* unary over * */
  EXPECT_NUM(e, "-(2 + 3)", -5);
  EXPECT_NUM(e, "!0 + 1", 2);             /* (!0) + 1 */
  EXPECT_NUM(e, "1 + 2 < 4", 1);          /* + over < : 3 < 4 */
  EXPECT_NUM(e, "1 < 2 == 1", 1);         /* < over == : (1<2) == 1 */
  EXPECT_NUM(e, "2 == 2 && 0", 0);        /* == over && */
  EXPECT_NUM(e, "1 || 0 && 0", 1);        /* && over || : 1 || (0 && 0) */
  EXPECT_NUM(e, "0 && 0 || 1", 1);        /* (0 && 0) || 1 */
  EXPECT_NUM(e, "1 || 0 ? 5 : 6", 5);     /* || over ?: */
  EXPECT_NUM(e, "0 ? 1 : 0 ? 2 : 3", 3);  /* right associative: 0 ? 1 : (0 ? 2 : 3) */
  EXPECT_NUM(e, "1 ? 0 ? 7 : 8 : 9", 8);  /* nested in the middle */
  EXPECT_NUM(e, "1 ? 2 : 3 + 10", 2);     /* + binds inside the else branch */
  EXPECT_NUM(e, "0 ? 2 : 3 + 10", 13);
  EXPECT_NUM(e, "v.u ?? 1 ? 5 : 6", 5);   /* ?? lowest: v.u ?? (1 ? 5 : 6) */
  EXPECT_NUM(e, "v.u ?? 2 + 3", 5);       /* v.u ?? (2 + 3) */
  EXPECT_NUM(e, "2 - -3", 5);
  EXPECT_NUM(e, "2*-3", -6);
  EXPECT_NUM(e, "1 - 2 + 3", 2);
  EXPECT_NUM(e, "2 + 3 * 4 - 6 / 2", 11);
  EXPECT_NUM(e, "3 > 2 > 0", 1);          /* (3 > 2) > 0 */
}

static void names(mt_env *e) {
  EXPECT_NUM(e, "query.anim_time", 0.75);
  EXPECT_NUM(e, "q.anim_time", 0.75);
  EXPECT_NUM(e, "Query.Anim_Time", 0.75);  /* case-insensitive */
  EXPECT_NUM(e, "global.anim_time", 0.75); /* legacy 1.8 alias */
  EXPECT_NUM(e, "q.add(2, 3.5)", 5.5);
  EXPECT_NUM(e, "q.add(q.add(1, 1), 1)", 3);
  EXPECT_NUM(e, "q.count_args(1, 'a', 3)", 3);
  EXPECT_NUM(e, "q.count_args()", 0);
  EXPECT_NUM(e, "q.is_name('Steve')", 1);
  EXPECT_NUM(e, "q.is_name('steve')", 0);  /* string arguments keep their case */
  EXPECT_NUM(e, "q.bone_origin('leg').y", 3);
  EXPECT_NUM(e, "q.bone_origin('leg').x", 1);
  EXPECT_NUM(e, "q.get_name == 'toast'", 1);
  EXPECT_NUM(e, "q.get_name != 'toast'", 0);
  EXPECT_NUM(e, "q.get_name == 'Toast'", 0);
  EXPECT_NUM(e, "'a' == 'a'", 1);
  EXPECT_NUM(e, "'a' != 'b'", 1);
  EXPECT_NUM(e, "'a' == 1", 0);
  /* unknown query: 0 and counted */
  uint32_t before = e->ctx.stats.unknown_query;
  EXPECT_NUM(e, "q.no_such_query + 1", 1);
  CHECK_INT(e->ctx.stats.unknown_query, before + 1);
  EXPECT_NUM(e, "q.unknown_here ?? 4", 4); /* a handler's NULL is unset for ?? */
  EXPECT_NUM(e, "q.anim_time ?? 4", 0.75);
  /* variables, temps, context */
  EXPECT_NUM(e, "v.x = 2; return variable.X * 3;", 6);
  EXPECT_NUM(e, "t.x = 2; return temp.x + 1;", 3);
  EXPECT_NUM(e, "t.a = 1; t.b = t.a + 1; t.c = t.b * t.b; return t.c;", 4);
  before = e->ctx.stats.unset_variable;
  EXPECT_NUM(e, "v.never_set + 1", 1);
  CHECK_INT(e->ctx.stats.unset_variable, before + 1);
  EXPECT_NUM(e, "t.never_set", 0);
  EXPECT_NUM(e, "c.none", 0); /* no context store: reads 0 */
  /* this */
  e->ctx.this_value = 0.25f;
  EXPECT_NUM(e, "this * 4", 1);
  e->ctx.this_value = 0.0f;
  /* resources */
  EXPECT_STR(e, "geometry.default", "geometry.default");
  EXPECT_STR(e, "Texture.Baby", "texture.baby");
  EXPECT_STR(e, "material.default", "material.default");
  EXPECT_STR(e, "q.is_baby ? Geometry.baby : Geometry.default", "geometry.baby");
  EXPECT_NUM(e, "texture.a == texture.a", 1);
  EXPECT_NUM(e, "texture.a == texture.b", 0);
}

static void coalesce(mt_env *e) {
  EXPECT_NUM(e, "v.unset ?? 3", 3);
  EXPECT_NUM(e, "v.s = 2; return v.s ?? 3;", 2);
  EXPECT_NUM(e, "v.s = 0; return v.s ?? 3;", 0); /* set to 0 is set */
  EXPECT_NUM(e, "t.u ?? 5", 5);
  EXPECT_NUM(e, "v.a ?? v.b ?? 6", 6);
  EXPECT_NUM(e, "v.b = 7; return v.a ?? v.b ?? 6;", 7);
  EXPECT_NUM(e, "(1 + 1) ?? 9", 2);
  EXPECT_NUM(e, "!(v.last ?? true)", 0);
  uint32_t before = e->ctx.stats.unset_variable;
  EXPECT_NUM(e, "v.unset ?? 1", 1);
  CHECK_INT(e->ctx.stats.unset_variable, before); /* guarded: not counted */
}

static const char *const skins[] = {"texture.a", "texture.b", "texture.c", "texture.d"};

static void arrays_and_arrow(mt_env *e) {
  mol_array arr = {mol_symtab_intern(e->syms, "array.skins", 11), 4, skins};
  e->ctx.arrays = &arr;
  e->ctx.n_arrays = 1;
  /* index rule: truncate, negative → 0, modulo the length (bedrock-format.md §6) */
  EXPECT_STR(e, "array.skins[0]", "texture.a");
  EXPECT_STR(e, "Array.Skins[q.variant]", "texture.b"); /* 5 mod 4 = 1 */
  EXPECT_STR(e, "array.skins[-2]", "texture.a");
  EXPECT_STR(e, "array.skins[2.7]", "texture.c");
  EXPECT_STR(e, "array.skins[3.99]", "texture.d");
  EXPECT_STR(e, "array.skins[1 + 1]", "texture.c");
  EXPECT_STR(e, "q.is_baby ? array.skins[3] : texture.x", "texture.d");
  uint32_t before = e->ctx.stats.bad_reference;
  EXPECT_NUM(e, "array.other[1]", 0);
  CHECK_INT(e->ctx.stats.bad_reference, before + 1);
  e->ctx.arrays = NULL;
  e->ctx.n_arrays = 0;
  /* -> on a non-entity reads 0 */
  EXPECT_NUM(e, "v.e->v.x", 0);
  EXPECT_NUM(e, "-20 + c.owning_entity->v.angle", -20);
}

static void statements(mt_env *e) {
  EXPECT_NUM(e, "v.x = 1;", 0);                     /* complex without return: 0 */
  EXPECT_NUM(e, "v.x = 1; v.y = 2;", 0);
  EXPECT_NUM(e, "v.x = 1; return v.x + 1;", 2);
  EXPECT_NUM(e, "return 5;", 5);
  EXPECT_NUM(e, "return 5; return 6;", 5);         /* the first executed return */
  EXPECT_NUM(e, "v.x = 3", 3);                      /* simple assignment: its value */
  EXPECT_NUM(e, "v.x = 1; v.x = v.x + 1; v.x = v.x * 5; return v.x;", 10);
  EXPECT_NUM(e, ";;v.x = 1;; return v.x;;", 1);
  EXPECT_NUM(e, "v.a = 1; v.b = 2; return v.a + v.b", 3); /* last ; optional */
  /* blocks are expressions (value 0) and group statements */
  EXPECT_NUM(e, "{ v.a = 4; v.b = 5; }; return v.a + v.b;", 9);
  EXPECT_NUM(e, "q.is_baby ? { v.a = 1; } : { v.a = 2; }; return v.a;", 1);
  EXPECT_NUM(e, "(q.is_baby - 1) ? { v.a = 1; } : { v.a = 2; }; return v.a;", 2);
  EXPECT_NUM(e, "q.is_baby ? { return 7; }; return 8;", 7);
  EXPECT_NUM(e, "{ v.a = 1; } + 3", 3);
  EXPECT_NUM(e, "{ { { t.deep = 2; }; }; }; return t.deep;", 2);
  EXPECT_NUM(e, "{}; return 1;", 1);
  /* loops */
  EXPECT_NUM(e, "t.i = 0; loop(10, { t.i = t.i + 1; }); return t.i;", 10);
  EXPECT_NUM(e, "t.i = 0; loop(0, { t.i = t.i + 1; }); return t.i;", 0);
  EXPECT_NUM(e, "t.i = 0; loop(-3, { t.i = t.i + 1; }); return t.i;", 0);
  EXPECT_NUM(e, "t.i = 0; loop(2.9, { t.i = t.i + 1; }); return t.i;", 2);
  EXPECT_NUM(e, "t.i = 0; loop(10, { t.i = t.i + 1; t.i >= 4 ? break; }); return t.i;", 4);
  EXPECT_NUM(e, "t.i = 0; loop(10, { t.i = t.i + 1; (t.i >= 4) ? { break; }; }); return t.i;", 4);
  EXPECT_NUM(e, "t.i = 0; t.n = 0; loop(10, { t.i = t.i + 1; t.i > 5 ? continue; t.n = t.n + 1; }); return t.n * 100 + t.i;",
             510);
  /* Mojang's Fibonacci example: 1 1 2 3 5 8 13 21 → stops at the first value over 20 */
  EXPECT_NUM(e, "v.x = 0; v.y = 1; loop(10, { t.x = v.x + v.y; v.x = v.y; v.y = t.x; (v.y > 20) ? break; }); return v.y;", 21);
  /* nested loops: break leaves only the inner one */
  EXPECT_NUM(e, "t.n = 0; loop(3, { loop(5, { t.n = t.n + 1; break; }); }); return t.n;", 3);
  EXPECT_NUM(e, "t.n = 0; loop(3, { loop(4, { t.n = t.n + 1; }); }); return t.n;", 12);
  /* break from inside an operand leaves a clean stack */
  EXPECT_NUM(e, "t.n = 0; loop(5, { t.n = t.n + 1; t.z = 1 + (t.n == 2 ? { break; } : 0); }); return t.n;", 2);
  /* return from inside a loop */
  EXPECT_NUM(e, "t.i = 0; loop(100, { t.i = t.i + 1; t.i == 7 ? { return t.i * 2; }; }); return -1;", 14);
  /* the cap: 10,000 iterations run 1024 times, counted */
  uint32_t capped = e->ctx.stats.loop_capped;
  EXPECT_NUM(e, "t.i = 0; loop(10000, { t.i = t.i + 1; }); return t.i;", 1024);
  CHECK_INT(e->ctx.stats.loop_capped, capped + 1);
  /* for_each: offline, collections are empty unless an entity */
  EXPECT_NUM(e, "t.n = 0; for_each(t.e, q.no_entities, { t.n = t.n + 1; }); return t.n;", 0);
  EXPECT_NUM(e, "t.n = 0; for_each(v.e, 5, { t.n = t.n + 1; break; }); return t.n + 1;", 1);
}

static void structs(mt_env *e) {
  EXPECT_NUM(e, "v.location.x = 1; v.location.y = 2; return v.location.x + v.location.y;", 3);
  EXPECT_NUM(e, "v.a.x = 1; v.a.y = 2; v.b = v.a; return v.b.x * 10 + v.b.y;", 12);
  /* the copy is a copy: changing the source later does not change it */
  EXPECT_NUM(e, "v.a.x = 1; v.b = v.a; v.a.x = 5; return v.b.x;", 1);
  /* deeper members */
  EXPECT_NUM(e, "v.p.q.r = 4; v.c = v.p; return v.c.q.r;", 4);
  /* a member named only in a later program is still copied (symtab keeps the pair) */
  mol_program *p1 = mt_compile(e, "v.dst = v.src; return v.dst.late ?? -1;");
  mol_program *p2 = mt_compile(e, "v.src.late = 8;");
  CHECK(p1 && p2);
  if (p1 && p2) {
    mol_vars vars;
    mol_vars_init(&vars, e->syms);
    mol_ctx c;
    mol_ctx_init(&c, e->syms);
    c.vars = &vars;
    mol_eval(p2, &c);
    CHECK_NEAR(mol_eval_num(p1, &c), 8, 0);
    mol_vars_fini(&vars);
  }
  /* temps */
  EXPECT_NUM(e, "t.a.x = 3; t.a.y = 4; t.b = t.a; return t.b.x * t.b.y;", 12);
  /* self copy and copying into a member of itself do not loop */
  EXPECT_NUM(e, "v.s.x = 1; v.s = v.s; return v.s.x;", 1);
  EXPECT_NUM(e, "v.r.x = 2; v.r.in = v.r; return v.r.x;", 2);

  /* A struct copy reads the struct, not only its value: a source whose members are set is no
   * unset read (it was one, fatal under --strict). The value itself reads 0 as before; a source
   * with nothing set at all is still one unset read. */
  static const struct {
    const char *src;
    float want;
    unsigned unset;
  } copies[] = {
      {"v.a.x = 1; v.a.y = 2; v.c = v.a; return v.c.y;", 2, 0},
      {"v.a.x = 1; v.c = v.a; return v.c;", 0, 0},            /* the copied value: 0, set */
      {"v.a.x = 1; v.c = v.a; return v.c ?? 7;", 0, 0},
      {"v.k = 5; v.c = v.k; return v.c;", 5, 0},
      {"v.c = v.nothing_here; return v.c;", 0, 1},            /* nothing to copy */
      {"t.a.x = 3; t.c = t.a; return t.c.x;", 3, 0},
      {"t.a.x = 3; t.c = t.a; return t.a.x;", 3, 0},          /* a member without a twin */
      {"t.c = t.nothing_here; return 1;", 1, 1},
      {"v.a.x = 1; v.c = v.a; return v.c.y;", 0, 1},          /* v.c.y: a real unset read */
  };
  for (size_t i = 0; i < sizeof copies / sizeof copies[0]; i++) {
    memset(&e->ctx.stats, 0, sizeof e->ctx.stats);
    EXPECT_NUM(e, copies[i].src, copies[i].want);
    CHECK_MSG(e->ctx.stats.unset_variable == copies[i].unset, "%s: %u unset reads, want %u", copies[i].src,
              (unsigned)e->ctx.stats.unset_variable, copies[i].unset);
  }
  memset(&e->ctx.stats, 0, sizeof e->ctx.stats);
}

static void side_effect_flags(mt_env *e) {
  mol_program *p = mt_compile(e, "v.x = 1;");
  CHECK(p && mol_program_has_side_effects(p));
  p = mt_compile(e, "q.anim_time * 2");
  CHECK(p && !mol_program_has_side_effects(p));
  CHECK_STR(mol_program_source(p), "q.anim_time * 2");
}

int main(void) {
  mt_env e;
  mt_init(&e);
  literals(&e);
  operators(&e);
  precedence(&e);
  names(&e);
  coalesce(&e);
  arrays_and_arrow(&e);
  statements(&e);
  structs(&e);
  side_effect_flags(&e);
  mt_fini(&e);
  return check_summary("molang.lang");
}
