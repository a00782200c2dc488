/* render_controller.c — render controllers (§6) read into data: arrays flattened (nested
 * arrays expanded in order), resource expressions compiled once, bone rules with lower-case
 * patterns, colours, uv_anim, lighting flags; and the one wildcard matcher for bone patterns. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

#define SCN_MAX_ARRAY_NEST 16

static const char *const known_rc_file[] = {"format_version", "render_controllers", NULL};
static const char *const known_rc[] = {"arrays", "geometry", "textures", "materials", "part_visibility", "color",
                                       "overlay_color", "is_hurt_color", "on_fire_color", "uv_anim", "ignore_lighting",
                                       "light_color_multiplier", "filter_lighting", "rebuild_animation_matrices",
                                       "enable_attachables", NULL};
static const char *const known_arrays[] = {"textures", "materials", "geometries", NULL};
static const char *const known_rgba[] = {"r", "g", "b", "a", NULL};
static const char *const known_uv_anim[] = {"offset", "scale", NULL};

bool scn_pattern_match(const char *p, const char *s) {
  /* iterative glob with one backtrack point: linear in practice, never recursive */
  const char *star = NULL, *resume = NULL;
  while (*s) {
    char c = *s;
    if (c >= 'A' && c <= 'Z') c = (char)(c + 32);
    if (*p == '*') {
      star = p++;
      resume = s;
    } else if (*p == c) {
      p++;
      s++;
    } else if (star) {
      p = star + 1;
      s = ++resume;
    } else {
      return false;
    }
  }
  while (*p == '*') p++;
  return *p == 0;
}

/* "Texture.default" → "texture.default", interned. */
static const char *canonical_resource(scn_load *L, const char *s) {
  char buf[512];
  size_t n = strlen(s);
  if (n >= sizeof buf) n = sizeof buf - 1;
  for (size_t i = 0; i < n; i++) buf[i] = (s[i] >= 'A' && s[i] <= 'Z') ? (char)(s[i] + 32) : s[i];
  buf[n] = 0;
  return mol_symtab_intern(L->syms, buf, n);
}

typedef struct raw_array {
  const char *name; /* canonical */
  const cJSON *items;
  const mol_array *done;
  bool busy;
} raw_array;

static const mol_array *flatten(scn_load *L, raw_array *all, int n_all, int i, int depth, mol_array *out) {
  raw_array *r = &all[i];
  if (r->done) return r->done;
  if (r->busy || depth > SCN_MAX_ARRAY_NEST) {
    SCN_DIAG(L, MR_ERROR, SCN_E_LIMIT, r->items, "arrays nested deeper than %d or in a cycle (\"%s\")",
             SCN_MAX_ARRAY_NEST, r->name);
    return NULL;
  }
  r->busy = true;
  /* count first, expanding nested arrays */
  int cap = 0;
  for (const cJSON *c = r->items->child; c; c = c->next) {
    if (!cJSON_IsString(c)) continue;
    const char *cn = canonical_resource(L, c->valuestring);
    int k = -1;
    if (strncmp(cn, "array.", 6) == 0)
      for (int j = 0; j < n_all; j++)
        if (all[j].name == cn) k = j;
    if (k >= 0) {
      const mol_array *sub = flatten(L, all, n_all, k, depth + 1, NULL);
      cap += sub ? sub->count : 0;
    } else {
      cap++;
    }
  }
  const char **items = MR_ARENA_NEW(L->arena, const char *, cap > 0 ? cap : 1);
  mol_array *a = out ? out : MR_ARENA_NEW(L->arena, mol_array, 1);
  if (!items || !a) return NULL;
  a->name = r->name;
  a->count = 0;
  for (const cJSON *c = r->items->child; c; c = c->next) {
    if (!cJSON_IsString(c)) {
      SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, c, "expected a resource name, found %s", scn_json_type_name(c));
      continue;
    }
    const char *cn = canonical_resource(L, c->valuestring);
    int k = -1;
    if (strncmp(cn, "array.", 6) == 0)
      for (int j = 0; j < n_all; j++)
        if (all[j].name == cn) k = j;
    if (k >= 0) {
      const mol_array *sub = all[k].done;
      for (int m = 0; sub && m < sub->count && a->count < cap; m++) items[a->count++] = sub->items[m];
    } else if (a->count < cap) {
      items[a->count++] = cn;
    }
  }
  a->items = items;
  r->busy = false;
  r->done = a;
  return a;
}

static void read_arrays(scn_load *L, const cJSON *arrays, scn_render_controller *rc) {
  if (!cJSON_IsObject(arrays)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, arrays, "expected an object of arrays, found %s", scn_json_type_name(arrays));
    return;
  }
  scn_json_check_keys(L->doc, L->diags, arrays, known_arrays, "arrays");
  int n = 0;
  for (const cJSON *kind = arrays->child; kind; kind = kind->next)
    if (cJSON_IsObject(kind)) n += cJSON_GetArraySize(kind);
  raw_array *all = calloc((size_t)(n > 0 ? n : 1), sizeof *all);
  if (!all) return;
  int k = 0;
  for (const cJSON *kind = arrays->child; kind; kind = kind->next) {
    if (!cJSON_IsObject(kind)) {
      SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, kind, "expected an object {\"Array.name\": [...]}, found %s",
               scn_json_type_name(kind));
      continue;
    }
    for (const cJSON *a = kind->child; a; a = a->next) {
      if (!cJSON_IsArray(a)) {
        SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, a, "expected an array of resource names, found %s", scn_json_type_name(a));
        continue;
      }
      const char *name = canonical_resource(L, a->string);
      if (strncmp(name, "array.", 6) != 0) {
        SCN_DIAG(L, MR_WARNING, SCN_W_UNKNOWN_KEY, a, "array name \"%s\" does not start with \"Array.\"", a->string);
      }
      int dup = -1;
      for (int j = 0; j < k; j++)
        if (all[j].name == name) dup = j;
      if (dup >= 0) all[dup].items = a; /* the later definition wins */
      else all[k++] = (raw_array){name, a, NULL, false};
    }
  }
  rc->arrays = MR_ARENA_NEW(L->arena, mol_array, k > 0 ? k : 1);
  if (rc->arrays) {
    for (int i = 0; i < k; i++) flatten(L, all, k, i, 0, NULL);
    for (int i = 0; i < k; i++)
      if (all[i].done) rc->arrays[rc->n_arrays++] = *all[i].done;
  }
  free(all);
}

static const mol_program *program_of(scn_load *L, const cJSON *v) {
  if (cJSON_IsString(v)) return scn_compile(L, v, v->valuestring);
  if (cJSON_IsBool(v)) return scn_compile(L, v, cJSON_IsTrue(v) ? "1.0" : "0.0");
  if (cJSON_IsNumber(v)) {
    char buf[64];
    snprintf(buf, sizeof buf, "%.9g", v->valuedouble);
    return scn_compile(L, v, buf);
  }
  SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, v, "expected a Molang string, found %s", scn_json_type_name(v));
  return NULL;
}

static scn_bone_rule *read_rules(scn_load *L, const cJSON *list, int *n) {
  *n = 0;
  if (!list) return NULL;
  if (!cJSON_IsArray(list)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, list, "expected an array of {bone_pattern: value}, found %s",
             scn_json_type_name(list));
    return NULL;
  }
  int cap = 0;
  for (const cJSON *e = list->child; e; e = e->next) cap += cJSON_IsObject(e) ? cJSON_GetArraySize(e) : 0;
  scn_bone_rule *r = MR_ARENA_NEW(L->arena, scn_bone_rule, cap > 0 ? cap : 1);
  if (!r) return NULL;
  for (const cJSON *e = list->child; e; e = e->next) {
    if (!cJSON_IsObject(e)) {
      SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, e, "expected {bone_pattern: value}, found %s", scn_json_type_name(e));
      continue;
    }
    for (const cJSON *k = e->child; k; k = k->next) {
      const mol_program *p = program_of(L, k);
      if (!p) continue;
      r[*n].pattern = scn_lower(L->arena, k->string);
      r[*n].expr = p;
      (*n)++;
    }
  }
  return r;
}

static void read_rgba(scn_load *L, const cJSON *o, scn_rgba_expr *out) {
  if (!o) return;
  if (!cJSON_IsObject(o)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, o, "expected {r, g, b, a}, found %s", scn_json_type_name(o));
    return;
  }
  scn_json_check_keys(L->doc, L->diags, o, known_rgba, "colour");
  static const char *ch[4] = {"r", "g", "b", "a"};
  out->present = true;
  for (int i = 0; i < 4; i++) {
    const cJSON *v = scn_json_get(o, ch[i]);
    if (!v) { /* a missing channel keeps the engine default: `this` */
      out->rgba[i].prog = scn_compile(L, o, "this");
      continue;
    }
    scn_expr_read(L, v, &out->rgba[i]);
  }
}

static void read_pair(scn_load *L, const cJSON *v, scn_expr out[2], float def) {
  out[0].value = out[1].value = def;
  if (!v) return;
  if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, v, "expected an array of 2 values, found %s", scn_json_type_name(v));
    return;
  }
  scn_expr_read(L, cJSON_GetArrayItem(v, 0), &out[0]);
  scn_expr_read(L, cJSON_GetArrayItem(v, 1), &out[1]);
}

static bool read_rc(scn_load *L, const cJSON *rj, scn_render_controller *rc) {
  rc->identifier = mr_arena_strdup(L->arena, rj->string);
  rc->file = L->rel;
  rc->source = L->display;
  char path[512];
  scn_json_path(L->doc, rj, path, sizeof path);
  rc->json_path = mr_arena_strdup(L->arena, path);
  rc->light_color_multiplier.value = 1;
  rc->uv_scale[0].value = rc->uv_scale[1].value = 1;
  if (!cJSON_IsObject(rj)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, rj, "expected a render controller object, found %s", scn_json_type_name(rj));
    return false;
  }
  scn_json_check_keys(L->doc, L->diags, rj, known_rc, "render controller");
  const cJSON *arrays = scn_json_get(rj, "arrays");
  if (arrays) read_arrays(L, arrays, rc);
  const cJSON *geo = scn_json_get(rj, "geometry");
  if (!geo) {
    SCN_DIAG(L, MR_ERROR, SCN_E_MISSING, rj, "render controller without \"geometry\"");
    return false;
  }
  rc->geometry = program_of(L, geo);
  if (!rc->geometry) return false;
  const cJSON *tex = scn_json_get(rj, "textures");
  if (tex && !cJSON_IsArray(tex)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, tex, "expected an array of texture expressions, found %s", scn_json_type_name(tex));
  } else if (tex) {
    int n = cJSON_GetArraySize(tex);
    rc->textures = MR_ARENA_NEW(L->arena, const mol_program *, n > 0 ? n : 1);
    for (const cJSON *t = tex->child; t && rc->textures; t = t->next) {
      const mol_program *p = program_of(L, t);
      if (p) rc->textures[rc->n_textures++] = p;
    }
  }
  rc->materials = read_rules(L, scn_json_get(rj, "materials"), &rc->n_materials);
  rc->part_visibility = read_rules(L, scn_json_get(rj, "part_visibility"), &rc->n_part_visibility);
  read_rgba(L, scn_json_get(rj, "color"), &rc->color);
  read_rgba(L, scn_json_get(rj, "overlay_color"), &rc->overlay_color);
  read_rgba(L, scn_json_get(rj, "is_hurt_color"), &rc->is_hurt_color);
  read_rgba(L, scn_json_get(rj, "on_fire_color"), &rc->on_fire_color);
  const cJSON *uv = scn_json_get(rj, "uv_anim");
  if (uv) {
    if (!cJSON_IsObject(uv)) {
      SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, uv, "expected {offset, scale}, found %s", scn_json_type_name(uv));
    } else {
      scn_json_check_keys(L->doc, L->diags, uv, known_uv_anim, "uv_anim");
      rc->has_uv_anim = true;
      read_pair(L, scn_json_get(uv, "offset"), rc->uv_offset, 0);
      read_pair(L, scn_json_get(uv, "scale"), rc->uv_scale, 1);
    }
  }
  scn_json_bool(L->doc, L->diags, scn_json_get(rj, "ignore_lighting"), &rc->ignore_lighting);
  scn_json_bool(L->doc, L->diags, scn_json_get(rj, "filter_lighting"), &rc->filter_lighting);
  scn_json_bool(L->doc, L->diags, scn_json_get(rj, "rebuild_animation_matrices"), &rc->rebuild_animation_matrices);
  const cJSON *lcm = scn_json_get(rj, "light_color_multiplier");
  if (lcm) scn_expr_read(L, lcm, &rc->light_color_multiplier);
  return true;
}

scn_render_controller **scn_render_controllers_read(scn_load *L, const cJSON *root, int *n) {
  *n = 0;
  if (!cJSON_IsObject(root)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, root, "expected an object, found %s", scn_json_type_name(root));
    return NULL;
  }
  scn_json_check_keys(L->doc, L->diags, root, known_rc_file, "render controller file");
  const cJSON *rcs = scn_json_get(root, "render_controllers");
  if (!rcs) {
    SCN_DIAG(L, MR_ERROR, SCN_E_MISSING, root, "render controller file without \"render_controllers\"");
    return NULL;
  }
  if (!cJSON_IsObject(rcs)) {
    SCN_DIAG(L, MR_ERROR, SCN_E_TYPE, rcs, "expected an object of render controllers, found %s", scn_json_type_name(rcs));
    return NULL;
  }
  int cap = cJSON_GetArraySize(rcs);
  scn_render_controller **out = MR_ARENA_NEW(L->arena, scn_render_controller *, cap > 0 ? cap : 1);
  if (!out) return NULL;
  for (const cJSON *r = rcs->child; r; r = r->next) {
    scn_render_controller *x = MR_ARENA_NEW(L->arena, scn_render_controller, 1);
    if (!x) break;
    if (read_rc(L, r, x)) out[(*n)++] = x;
  }
  return out;
}
