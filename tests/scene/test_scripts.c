/* test_scripts.c — statement lists (initialize, pre_animation, on_entry, timeline): one program
 * per list so temps carry across entries (vanilla pig), blocks spanning entries (vanilla husk),
 * a broken entry reported at its own position and dropped alone, commands skipped. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "scene_internal.h"

static const mol_program **run(const char *text, bool commands, int *n, mr_diags *d, mr_arena *a, mol_symtab *s) {
  scn_json *j = scn_json_parse("s.json", text, strlen(text), d);
  if (!j) return NULL;
  scn_load L = {a, s, d, j, "s.json", "s.json", 0};
  const mol_program **p = scn_statements_read(&L, scn_json_get(scn_json_root(j), "x"), n, commands);
  scn_json_destroy(j);
  return p;
}

int main(void) {
  mr_arena a;
  mr_arena_init(&a, 0);
  mol_symtab *s = mol_symtab_create();
  mr_diags d;
  mr_diags_init(&d);
  int n = 0;
  const mol_program **p = run("{\"x\": [\"t.a = 1;\", \"v.b = t.a;\", \"v.d = 2\"]}", false, &n, &d, &a, s);
  CHECK_INT(n, 1);
  CHECK_INT(d.count, 0);
  if (n == 1) CHECK_STR(mol_program_source(p[0]), "t.a = 1; v.b = t.a; v.d = 2; ");
  /* a block spanning entries, as vanilla husk.entity.json writes it */
  p = run("{\"x\": [\"v.x = 1;\", \"(v.x) ? {\", \"  t.a = 1;\", \"};\", \"v.y = 3;\"]}", false, &n, &d, &a, s);
  CHECK_INT(n, 1);
  CHECK_INT(d.count, 0);
  if (n == 1) CHECK_STR(mol_program_source(p[0]), "v.x = 1; (v.x) ? {   t.a = 1; }; v.y = 3; ");
  /* a broken entry: its own error position, the others still compiled */
  p = run("{\"x\": [\"v.a = 1;\",\n  \"v.b = (;\",\n  \"v.c = 3;\"]}", false, &n, &d, &a, s);
  CHECK_INT(n, 1);
  CHECK_INT(d.n_errors, 1);
  if (d.count >= 1) {
    printf("  %s:%d:%d: %s\n", d.items[0].file, d.items[0].line, d.items[0].col, d.items[0].message);
    CHECK_INT(d.items[0].line, 2);
    CHECK(d.items[0].col >= 4 && d.items[0].col <= 12); /* inside the second entry's string */
    CHECK_STR(d.items[0].json_path, "x[1]");
  }
  if (n == 1) CHECK_STR(mol_program_source(p[0]), "v.a = 1; v.c = 3; ");
  mr_diags_clear(&d);
  /* events and commands are skipped (controllers' on_entry), one string is a list of one */
  p = run("{\"x\": [\"@s minecraft:event\", \"/say hi\", \"v.e = 1;\"]}", true, &n, &d, &a, s);
  CHECK_INT(n, 1);
  CHECK_INT(d.n_notes, 2);
  if (n == 1) CHECK_STR(mol_program_source(p[0]), "v.e = 1;");
  p = run("{\"x\": \"v.f = 2;\"}", false, &n, &d, &a, s);
  CHECK_INT(n, 1);
  p = run("{\"x\": 5}", false, &n, &d, &a, s);
  CHECK_INT(n, 0);
  CHECK_INT(d.n_errors, 1);
  mr_diags_fini(&d);
  mol_symtab_destroy(s);
  mr_arena_fini(&a);
  return check_summary("scene.scripts");
}
