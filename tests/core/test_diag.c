/* Tests of the diagnostics sink and the arena (src/core/). */
#include "arena.h"
#include "check.h"
#include "diag.h"

static void test_push_and_strict(void) {
  mr_diags d;
  mr_diags_init(&d);
  mr_loc loc = {.file = "a.json", .line = 3, .col = 7, .json_path = "x.y"};
  CHECK_INT(mr_warning(&d, 3001, &loc, "unknown key '%s'", "foo"), MR_WARNING);
  CHECK_INT(d.n_warnings, 1);
  CHECK_STR(d.items[0].message, "unknown key 'foo'");
  CHECK_STR(d.items[0].file, "a.json");
  CHECK_STR(d.items[0].json_path, "x.y");
  CHECK_INT(d.items[0].line, 3);
  CHECK_INT(d.items[0].col, 7);
  d.strict = 1;
  CHECK_INT(mr_warning(&d, 3001, NULL, "again"), MR_ERROR);
  CHECK_INT(d.n_errors, 1);
  CHECK(d.items[1].file == NULL);
  mr_diags other;
  mr_diags_init(&other);
  mr_error(&other, 1, NULL, "e");
  mr_diags_append(&d, &other);
  CHECK_INT(d.count, 3);
  CHECK_INT(d.n_errors, 2);
  CHECK_INT(other.count, 0);
  mr_diags_fini(&other);
  mr_diags_fini(&d);
}

static void test_cap(void) {
  mr_diags d;
  mr_diags_init(&d);
  for (int i = 0; i < MR_DIAG_KEEP + 5; i++) mr_warning(&d, 1, NULL, "w%d", i);
  CHECK_INT(d.count, MR_DIAG_KEEP);
  CHECK_INT(d.dropped, 5);
  CHECK_INT(d.n_warnings, MR_DIAG_KEEP + 5);
  mr_diags_fini(&d);
}

static void test_position(void) {
  const char *t = "ab\ncde\n\nf";
  int line, col;
  size_t ls, ll;
  mr_text_position(t, strlen(t), 4, &line, &col, &ls, &ll);
  CHECK_INT(line, 2);
  CHECK_INT(col, 2);
  CHECK_INT(ls, 3);
  CHECK_INT(ll, 3);
  mr_text_position(t, strlen(t), 0, &line, &col, &ls, &ll);
  CHECK_INT(line, 1);
  CHECK_INT(col, 1);
  mr_text_position(t, strlen(t), strlen(t), &line, &col, &ls, &ll);
  CHECK_INT(line, 4);
  CHECK_INT(col, 2);
}

static void test_arena(void) {
  mr_arena a;
  mr_arena_init(&a, 64);
  int *x = MR_ARENA_NEW(&a, int, 10);
  CHECK(x != NULL && ((size_t)x % _Alignof(int)) == 0);
  for (int i = 0; i < 10; i++) CHECK_INT(x[i], 0);
  double *big = MR_ARENA_NEW(&a, double, 1000);
  CHECK(big != NULL && ((size_t)big % 8) == 0);
  big[999] = 1.0;
  char *s = mr_arena_strdup(&a, "hello");
  CHECK_STR(s, "hello");
  CHECK(a.used_total >= 8000);
  mr_arena_reset(&a);
  CHECK_INT(a.used_total, 0);
  char *t = mr_arena_strndup(&a, "abcdef", 3);
  CHECK_STR(t, "abc");
  mr_arena_fini(&a);
}

int main(void) {
  test_push_and_strict();
  test_cap();
  test_position();
  test_arena();
  return check_summary("core.diag");
}
