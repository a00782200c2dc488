/* test_fuzz.c — robustness: 20,000 deterministic random expressions built from Molang
 * fragments (and raw bytes) must compile or fail with exactly one error diagnostic, and every
 * compiled one must evaluate (twice, identically) within its budget. Run under ASan/UBSan too. */
#include <stdlib.h>

#include "mol_test.h"

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint32_t next_rand(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (uint32_t)(rng_state >> 11);
}

static const char *const fragments[] = {
    "v.a", "v.b", "v.a.x", "t.i", "t.s.y", "c.ctx", "q.anim_time", "q.add(", "q.id(", "q.unknown_here",
    "math.sin(", "math.clamp(", "math.random(", "math.die_roll(", "math.mod(", "math.pi", "math.ease_in_out_bounce(",
    "array.skins[", "texture.a", "geometry.b", "this", "true", "false", "'str'", "1", "0", "2.5", ".5", "10.", "3f",
    "-", "!", "+", "*", "/", "<", ">=", "==", "!=", "&&", "||", "?", ":", "??", "=", "->", "(", ")", "{", "}",
    "[", "]", ",", ";", "return ", "break", "continue", "loop(", "for_each(", " ", "\n", "1e3", "#", "'",
};

/* ---- a small grammar of valid Molang, then mutated ------------------------------------ */
typedef struct out {
  char *buf;
  size_t o, cap;
} out;
static void put(out *w, const char *t) {
  size_t l = strlen(t);
  if (w->o + l + 1 < w->cap) memcpy(w->buf + w->o, t, l), w->o += l;
  w->buf[w->o] = '\0';
}
static const char *const names[] = {"v.a", "v.b", "v.a.x", "v.b.x", "t.i", "t.s", "t.s.y", "c.ctx"};
static const char *const leaves[] = {"1", "0", "2.5", ".5", "3f", "q.anim_time", "q.unknown_here", "this",
                                     "math.pi", "true", "-0", "q.variant"};
static const char *const binops[] = {" + ", " - ", " * ", " / ", " < ", " >= ", " == ", " != ", " && ", " || ", " ?? "};
static void gen_stmts(out *w, int depth);
static void gen_expr(out *w, int depth) {
  int k = depth > 6 ? (int)(next_rand() % 3) : (int)(next_rand() % 14);
  switch (k) {
    case 0: put(w, leaves[next_rand() % (sizeof leaves / sizeof leaves[0])]); break;
    case 1: put(w, names[next_rand() % (sizeof names / sizeof names[0])]); break;
    case 2: put(w, "'s' == 's'"); break;
    case 3: put(w, next_rand() % 2 ? "-" : "!"), gen_expr(w, depth + 1); break;
    case 4: case 5:
      gen_expr(w, depth + 1), put(w, binops[next_rand() % (sizeof binops / sizeof binops[0])]), gen_expr(w, depth + 1);
      break;
    case 6: gen_expr(w, depth + 1), put(w, " ? "), gen_expr(w, depth + 1), put(w, " : "), gen_expr(w, depth + 1); break;
    case 7: put(w, "("), gen_expr(w, depth + 1), put(w, ")"); break;
    case 8: put(w, "math.clamp("), gen_expr(w, depth + 1), put(w, ", 0, "), gen_expr(w, depth + 1), put(w, ")"); break;
    case 9: put(w, next_rand() % 2 ? "math.sin(" : "math.random(0, "), gen_expr(w, depth + 1), put(w, ")"); break;
    case 10: put(w, "array.skins["), gen_expr(w, depth + 1), put(w, "]"); break;
    case 11: put(w, "q.add("), gen_expr(w, depth + 1), put(w, ", "), gen_expr(w, depth + 1), put(w, ")"); break;
    case 12: put(w, "{ "), gen_stmts(w, depth + 1), put(w, " }"); break;
    default:
      put(w, "loop("), gen_expr(w, depth + 1), put(w, ", { "), gen_stmts(w, depth + 1);
      put(w, next_rand() % 3 ? " t.i > 3 ? break;" : " continue;"), put(w, " })");
      break;
  }
}
static void gen_stmts(out *w, int depth) {
  int n = 1 + (int)(next_rand() % 4);
  for (int i = 0; i < n; i++) {
    int k = (int)(next_rand() % 5);
    if (k <= 2) put(w, names[next_rand() % (sizeof names / sizeof names[0])]), put(w, " = "), gen_expr(w, depth + 1);
    else if (k == 3) put(w, "return "), gen_expr(w, depth + 1);
    else gen_expr(w, depth + 1);
    put(w, "; ");
  }
}

/* Half the cases: a generated program (a third of those mutated); half: fragment soup. */
static void build(char *buf, size_t cap) {
  if (next_rand() % 2) {
    out w = {buf, 0, cap};
    buf[0] = '\0';
    if (next_rand() % 2) gen_expr(&w, 0);
    else gen_stmts(&w, 0);
    if (next_rand() % 3 == 0 && w.o > 0) { /* mutate: drop or overwrite one byte */
      size_t at = next_rand() % w.o;
      if (next_rand() % 2) memmove(buf + at, buf + at + 1, w.o - at), w.o--;
      else buf[at] = "(){}[];?:=,.'-!"[next_rand() % 15];
    }
    return;
  }
  size_t o = 0;
  int n = 1 + (int)(next_rand() % 40);
  for (int i = 0; i < n; i++) {
    if (next_rand() % 50 == 0) { /* a raw byte now and then */
      if (o + 1 < cap) buf[o++] = (char)(1 + next_rand() % 255);
      continue;
    }
    const char *f = fragments[next_rand() % (sizeof fragments / sizeof fragments[0])];
    size_t l = strlen(f);
    if (o + l + 1 >= cap) break;
    memcpy(buf + o, f, l);
    o += l;
  }
  buf[o] = '\0';
}

int main(void) {
  mt_env e;
  mt_init(&e);
  static const char *const skins[] = {"texture.a", "texture.b"};
  mol_array arr = {mol_symtab_intern(e.syms, "array.skins", 11), 2, skins};
  int compiled = 0, failed = 0, bad_diag = 0, nondet = 0;
  char buf[1024];
  for (int i = 0; i < 20000; i++) {
    build(buf, sizeof buf);
    mr_diags_clear(&e.diags);
    mr_arena_reset(&e.arena);
    mol_program *p = mol_compile(e.syms, &e.arena, buf, strlen(buf), NULL, &e.diags);
    if (!p) {
      failed++;
      bad_diag += !(e.diags.n_errors == 1 && e.diags.count == 1 && e.diags.items[0].code >= 2001 &&
                    e.diags.items[0].code <= 2006 && e.diags.items[0].col >= 1);
      continue;
    }
    compiled++;
    bad_diag += e.diags.count != 0;
    mol_vars_fini(&e.vars);
    mol_vars_init(&e.vars, e.syms);
    mol_value r[2];
    for (int pass = 0; pass < 2; pass++) {
      mol_vars_clear(&e.vars);
      mol_ctx c;
      mol_ctx_init(&c, e.syms);
      c.vars = &e.vars;
      c.queries = e.queries;
      c.n_queries = 256;
      c.user = &e;
      c.arrays = &arr;
      c.n_arrays = 1;
      c.seed = (uint64_t)i;
      c.budget = 20000;
      r[pass] = mol_eval(p, &c);
    }
    bool same = r[0].kind == r[1].kind &&
                (r[0].kind == MOL_STR ? r[0].str == r[1].str
                                      : (isnan(r[0].num) ? isnan(r[1].num) : memcmp(&r[0].num, &r[1].num, 4) == 0));
    nondet += !same;
  }
  printf("fuzz: %d compiled, %d rejected, %d bad diagnostics, %d non-deterministic\n", compiled, failed, bad_diag,
         nondet);
  CHECK(compiled > 1000); /* the generator does produce valid Molang */
  CHECK_INT(bad_diag, 0);
  CHECK_INT(nondet, 0);
  mt_fini(&e);
  return check_summary("molang.fuzz");
}
