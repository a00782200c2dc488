/* test_vanilla.c — the whole vanilla resource pack loads: every client entity resolves its
 * geometry, animations, controllers and render controllers with zero errors. Prints the counts
 * and every warning; fails when a count drops below the figures measured when this was written. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "pack.h"

/* Measured on the 1.26.40 extract (docs/benchmarks/scene.md); a drop means something stopped loading. */
#define MIN_ENTITIES 185     /* 130 client-entity identifiers + 55 attachables */
#define MIN_CLIENT_ENTITIES 130
#define MIN_GEOMETRIES 242   /* 245 geometry objects, 3 duplicate identifiers */
#define MIN_ANIMATIONS 536   /* 539 animations, 3 duplicates */
#define MIN_CONTROLLERS 179  /* 181 controllers, 2 duplicates */
#define MIN_RCS 212
#define MIN_BONES 2319       /* bones of the geometries the entities reference (counted per reference) */
/* References the extract itself lacks (checked by grep: no file defines them). */
#define MIN_DECODED_TEXTURES 282 /* references resolving to a decoded image */
#define MAX_MISSING_GEOMETRY 2   /* geometry.boat, geometry.chest_boat */
#define MAX_MISSING_ANIM 14      /* e.g. animation.vex.move, controller.animation.player.base */
#define MAX_MISSING_RC 1         /* controller.render.iron_golem */

int main(void) {
  char root[1024];
  snprintf(root, sizeof root, "%s/vanilla/resource_pack", MR_SHARED_DIR);
  struct stat st;
  if (stat(root, &st) != 0) CHECK_SKIP("vanilla pack not found at %s", root);
  mr_diags d;
  mr_diags_init(&d);
  const char *dirs[] = {root};
  scn_pack *p = scn_pack_open(dirs, 1, &d);
  CHECK(p != NULL);
  if (!p) return check_summary("scene.vanilla");
  int ne = scn_pack_entity_count(p), ng = scn_pack_geometry_count(p), na = scn_pack_animation_count(p),
      nc = scn_pack_controller_count(p), nr = scn_pack_render_controller_count(p);
  int engine[3];
  scn_pack_engine_version(p, engine);
  printf("engine version %d.%d.%d\n", engine[0], engine[1], engine[2]);
  printf("entities %d, geometries %d, animations %d, controllers %d, render controllers %d\n", ne, ng, na, nc, nr);
  printf("diagnostics: %d notes, %d warnings, %d errors\n", d.n_notes, d.n_warnings, d.n_errors);
  for (int i = 0; i < d.count; i++) {
    const mr_diag *g = &d.items[i];
    if (g->level == MR_NOTE) continue;
    printf("  %s %s:%d:%d: %s [E%d]\n", g->level == MR_ERROR ? "error" : "warning", g->file ? g->file : "-", g->line,
           g->col, g->message, g->code);
  }
  CHECK_INT(d.n_errors, 0);
  CHECK(ne >= MIN_ENTITIES);
  CHECK(ng >= MIN_GEOMETRIES);
  CHECK(na >= MIN_ANIMATIONS);
  CHECK(nc >= MIN_CONTROLLERS);
  CHECK(nr >= MIN_RCS);

  /* every entity's references resolve */
  int missing_geo = 0, missing_anim = 0, missing_rc = 0, bones = 0, cubes = 0, n_entities = 0;
  for (int i = 0; i < ne; i++) {
    const scn_entity *e = scn_pack_entity_at(p, i);
    if (!e->is_attachable) n_entities++;
    for (int k = 0; k < e->n_geometries; k++) {
      if (!e->geometries[k].model) missing_geo++, printf("  unresolved geometry %s: %s\n", e->identifier, e->geometries[k].short_name);
      else bones += e->geometries[k].model->n_bones, cubes += e->geometries[k].model->n_cubes;
    }
    for (int k = 0; k < e->n_anims; k++)
      if (!e->anims[k].anim && !e->anims[k].controller)
        missing_anim++, printf("  unresolved animation %s: %s -> %s\n", e->identifier, e->anims[k].short_name, e->anims[k].target);
    for (int k = 0; k < e->n_textures; k++) CHECK(e->textures[k].texture != NULL);
    if (e->n_render_controllers == 0 && !e->is_attachable) printf("  no render controller listed: %s\n", e->identifier);
  }
  printf("client entities %d; referenced geometry: %d bones, %d cubes\n", n_entities, bones, cubes);
  for (int i = 0; i < d.count; i++) missing_rc += d.items[i].code == 3302; /* SCN_W_MISSING_RC */
  printf("unresolved: %d geometries, %d animations/controllers, %d render controllers\n", missing_geo,
         missing_anim, missing_rc);
  CHECK(missing_geo <= MAX_MISSING_GEOMETRY);
  CHECK(missing_anim <= MAX_MISSING_ANIM);
  CHECK(missing_rc <= MAX_MISSING_RC);
  CHECK(n_entities >= MIN_CLIENT_ENTITIES);
  CHECK(bones >= MIN_BONES);

  /* every texture of every entity: decoded, or a placeholder with a warning (the extract ships
   * the textures of only 17 mobs, NOTICE.md) */
  mr_diags td;
  mr_diags_init(&td);
  int placeholders = 0, refs = 0;
  for (int i = 0; i < ne; i++) {
    placeholders += scn_pack_load_textures(p, scn_pack_entity_at(p, i), &td);
    refs += scn_pack_entity_at(p, i)->n_textures;
  }
  printf("textures: %d references, %d placeholders; %d warnings, %d errors\n", refs, placeholders, td.n_warnings, td.n_errors);
  CHECK_INT(td.n_errors, 0);
  for (int i = 0; i < td.count; i++)
    if (td.items[i].code != 3303) /* "not found" is expected here; anything else is printed */
      printf("  texture %s: %s [E%d]\n", td.items[i].file, td.items[i].message, td.items[i].code);
  CHECK(refs - placeholders >= MIN_DECODED_TEXTURES);
  const scn_texture *pigtex = scn_entity_texture(scn_pack_entity(p, "minecraft:pig"), "default");
  CHECK(pigtex && !pigtex->placeholder && pigtex->image.width > 0);
  mr_diags_fini(&td);

  /* spot checks against the files */
  const scn_entity *pig = scn_pack_entity(p, "minecraft:pig");
  CHECK(pig != NULL);
  if (pig) {
    CHECK(scn_entity_geometry(pig, "default") != NULL);
    CHECK(scn_entity_find_anim(pig, "walk") >= 0);
    printf("pig from %s, min_engine_version %d.%d.%d\n", pig->file, pig->min_engine_version[0], pig->min_engine_version[1],
           pig->min_engine_version[2]);
  }
  const scn_animation *look = scn_pack_animation(p, "animation.common.look_at_target");
  CHECK(look != NULL);
  const scn_entity *sheep = scn_pack_entity(p, "minecraft:sheep");
  CHECK(sheep != NULL);
  if (sheep) {
    const geo_model *g = scn_entity_geometry(sheep, "default");
    CHECK(g != NULL);
    if (g) printf("sheep default geometry %s: %d bones %d cubes\n", g->identifier, g->n_bones, g->n_cubes);
  }
  scn_pack_close(p);
  mr_diags_fini(&d);
  return check_summary("scene.vanilla");
}
