/* fixture.h — small constructors for anim tests: geometry, animations, controllers and
 * entities built in C (no loader), Molang compiled with a test symtab. Header only. */
#ifndef MR_TEST_ANIM_FIXTURE_H
#define MR_TEST_ANIM_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "anim_internal.h"
#include "check.h"

typedef struct fx {
  mol_symtab *syms;
  mr_arena arena;
  mr_diags diags;
} fx;

static inline void fx_init(fx *f) {
  f->syms = mol_symtab_create();
  mr_arena_init(&f->arena, 0);
  mr_diags_init(&f->diags);
}
static inline void fx_fini(fx *f) {
  mr_diags_fini(&f->diags);
  mr_arena_fini(&f->arena);
  mol_symtab_destroy(f->syms);
}

static inline const mol_program *fx_prog(fx *f, const char *src) {
  mol_origin o = {"test", 1, 1, NULL};
  mol_program *p = mol_compile(f->syms, &f->arena, src, strlen(src), &o, &f->diags);
  if (!p) {
    fprintf(stderr, "fixture: cannot compile '%s'\n", src);
    for (int i = 0; i < f->diags.count; i++) fprintf(stderr, "  %s\n", f->diags.items[i].message);
    exit(1);
  }
  return p;
}
static inline scn_expr fx_num(float v) {
  scn_expr e = {NULL, v};
  return e;
}
static inline scn_expr fx_expr(fx *f, const char *src) {
  scn_expr e = {fx_prog(f, src), 0.0f};
  float v;
  if (mol_program_constant(e.prog, &v)) e.prog = NULL, e.value = v;
  return e;
}

/* ---- geometry ---------------------------------------------------------------------------- */

static inline geo_model *fx_geo(fx *f, int n_bones) {
  geo_model *g = MR_ARENA_NEW(&f->arena, geo_model, 1);
  g->identifier = "geometry.test";
  g->texture_width = g->texture_height = 64;
  g->bones = MR_ARENA_NEW(&f->arena, geo_bone, n_bones);
  g->n_bones = n_bones;
  return g;
}
static inline geo_bone *fx_bone(fx *f, geo_model *g, int i, const char *name, int parent, float px, float py,
                                float pz) {
  geo_bone *b = &g->bones[i];
  b->name = name;
  char *low = mr_arena_strdup(&f->arena, name);
  for (char *c = low; *c; c++)
    if (*c >= 'A' && *c <= 'Z') *c = (char)(*c + 32);
  b->name_lower = low;
  b->parent = parent;
  b->pivot[0] = px, b->pivot[1] = py, b->pivot[2] = pz;
  return b;
}

/* ---- animations -------------------------------------------------------------------------- */

static inline scn_animation *fx_anim(fx *f, const char *id, scn_loop loop, float length, int n_bones) {
  scn_animation *a = MR_ARENA_NEW(&f->arena, scn_animation, 1);
  a->identifier = id;
  a->loop = loop;
  a->length = length;
  a->blend_weight = fx_num(1.0f);
  a->bones = MR_ARENA_NEW(&f->arena, scn_bone_anim, n_bones);
  a->n_bones = n_bones;
  return a;
}
/* Channel `ch` of bone slot `i` with n keys; returns the keys to fill (default linear, value 0). */
static inline scn_keyframe *fx_keys(fx *f, scn_animation *a, int i, const char *bone, scn_channel_id ch, int n) {
  a->bones[i].bone = bone;
  scn_keyframe *k = MR_ARENA_NEW(&f->arena, scn_keyframe, n);
  a->bones[i].channels[ch].keys = k;
  a->bones[i].channels[ch].n_keys = n;
  return k;
}
static inline void fx_key3(scn_keyframe *k, float t, float x, float y, float z) {
  k->time = t;
  k->pre[0] = k->post[0] = fx_num(x);
  k->pre[1] = k->post[1] = fx_num(y);
  k->pre[2] = k->post[2] = fx_num(z);
}
static inline void fx_key_expr(fx *f, scn_keyframe *k, float t, const char *x, const char *y, const char *z) {
  k->time = t;
  k->pre[0] = k->post[0] = fx_expr(f, x);
  k->pre[1] = k->post[1] = fx_expr(f, y);
  k->pre[2] = k->post[2] = fx_expr(f, z);
}

/* ---- controllers ------------------------------------------------------------------------- */

static inline scn_controller *fx_ctrl(fx *f, const char *id, int n_states) {
  scn_controller *c = MR_ARENA_NEW(&f->arena, scn_controller, 1);
  c->identifier = id;
  c->states = MR_ARENA_NEW(&f->arena, scn_state, n_states);
  c->n_states = n_states;
  return c;
}
static inline void fx_state_anims(fx *f, scn_state *s, int n, const char *const *names, const char *const *weights) {
  s->anims = MR_ARENA_NEW(&f->arena, scn_state_anim, n);
  s->n_anims = n;
  for (int i = 0; i < n; i++) {
    s->anims[i].name = names[i];
    s->anims[i].weight = weights && weights[i] ? fx_prog(f, weights[i]) : NULL;
  }
}
static inline void fx_state_transitions(fx *f, scn_state *s, int n, const int *targets, const char *const *conds) {
  s->transitions = MR_ARENA_NEW(&f->arena, scn_transition, n);
  s->n_transitions = n;
  for (int i = 0; i < n; i++) {
    s->transitions[i].target = targets[i];
    s->transitions[i].condition = fx_prog(f, conds[i]);
  }
}

/* ---- entities ---------------------------------------------------------------------------- */

static inline scn_entity *fx_entity(fx *f, const char *id, const geo_model *g) {
  scn_entity *e = MR_ARENA_NEW(&f->arena, scn_entity, 1);
  e->identifier = id;
  e->file = "test.entity.json";
  e->geometries = MR_ARENA_NEW(&f->arena, scn_named_geometry, 1);
  e->geometries[0].short_name = "default";
  e->geometries[0].model = g;
  e->n_geometries = 1;
  e->materials = MR_ARENA_NEW(&f->arena, scn_named_material, 1);
  e->materials[0].short_name = "default";
  e->materials[0].material = "entity_alphatest";
  e->n_materials = 1;
  e->anims = MR_ARENA_NEW(&f->arena, scn_anim_ref, 16);
  e->animate = MR_ARENA_NEW(&f->arena, scn_animate_entry, 16);
  return e;
}
static inline int fx_entity_anim(scn_entity *e, const char *short_name, const scn_animation *a,
                                 const scn_controller *c) {
  scn_anim_ref *r = &e->anims[e->n_anims];
  r->short_name = short_name;
  r->target = a ? a->identifier : c ? c->identifier : "missing";
  r->anim = a;
  r->controller = c;
  return e->n_anims++;
}
static inline void fx_animate(fx *f, scn_entity *e, int ref, const char *blend) {
  e->animate[e->n_animate].ref = ref;
  e->animate[e->n_animate].blend = blend ? fx_prog(f, blend) : NULL;
  e->n_animate++;
}

/* One frame of a fresh instance: the bone `bone` of layer 0. */
typedef struct fx_run {
  anim_instance *inst;
  mr_arena frame_arena;
  anim_frame fr;
} fx_run;

static inline bool fx_run_begin(fx *f, fx_run *r, const scn_entity *e, const scn_scene_entity *pl, float fps) {
  anim_options o = {.placement = pl, .fps = fps};
  r->inst = anim_instance_create_syms(NULL, f->syms, e, &o, &f->diags);
  mr_arena_init(&r->frame_arena, 0);
  memset(&r->fr, 0, sizeof r->fr);
  return r->inst != NULL;
}
static inline const anim_bone *fx_frame_bone(fx_run *r, int frame, int bone, fx *f) {
  mr_arena_reset(&r->frame_arena);
  if (!anim_instance_frame(r->inst, frame, &r->frame_arena, &r->fr, &f->diags)) return NULL;
  if (r->fr.n_layers < 1 || !r->fr.layers[0].bones) return NULL;
  return &r->fr.layers[0].bones[bone];
}
static inline void fx_run_end(fx_run *r) {
  anim_instance_destroy(r->inst);
  mr_arena_fini(&r->frame_arena);
}

/* Stand-ins while src/scene/ has not defined these yet (weak: the real ones win). */
__attribute__((weak)) bool scn_pattern_match(const char *p, const char *s) {
  if (!*p) return !*s;
  if (*p == '*') return scn_pattern_match(p + 1, s) || (*s && scn_pattern_match(p, s + 1));
  char a = *p, b = *s;
  if (b >= 'A' && b <= 'Z') b = (char)(b + 32);
  return b && a == b && scn_pattern_match(p + 1, s + 1);
}
__attribute__((weak)) mol_symtab *scn_pack_symtab(const scn_pack *p) {
  (void)p;
  return NULL;
}
__attribute__((weak)) const scn_animation *scn_pack_animation(const scn_pack *p, const char *id) {
  (void)p, (void)id;
  return NULL;
}
__attribute__((weak)) const scn_controller *scn_pack_controller(const scn_pack *p, const char *id) {
  (void)p, (void)id;
  return NULL;
}

#endif
