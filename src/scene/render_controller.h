/* render_controller — render controllers (§6) as loaded data: resource arrays, geometry and
 * texture choices, per-bone materials and visibility, colours, uv_anim, lighting flags.
 * Every expression is compiled once; src/anim/ evaluates them per frame. */
#ifndef MR_RENDER_CONTROLLER_H
#define MR_RENDER_CONTROLLER_H

#include <stdbool.h>

#include "animation.h" /* scn_expr */
#include "molang.h"

/* An ordered {bone_pattern: expr} list; later matches override earlier ones (§6). */
typedef struct scn_bone_rule {
  const char *pattern;       /* lower case; '*' matches any run of characters */
  const mol_program *expr;   /* material: resource expression; visibility: number */
} scn_bone_rule;

typedef struct scn_rgba_expr {
  bool present;
  scn_expr rgba[4];          /* `this` = the engine default of that channel */
} scn_rgba_expr;

typedef struct scn_render_controller {
  const char *identifier;    /* "controller.render.pig" */
  const char *file;
  const char *source;        /* the file as diagnostics name it (pack folder/path) */
  const char *json_path;     /* render_controllers.<id> */
  mol_array *arrays;         /* textures, materials and geometries arrays, nested arrays flattened */
  int n_arrays;
  const mol_program *geometry;     /* yields "geometry.<short>" */
  const mol_program **textures;    /* slot i yields "texture.<short>" */
  int n_textures;
  scn_bone_rule *materials;        /* yields "material.<short>" */
  int n_materials;
  scn_bone_rule *part_visibility;  /* number (0 hides) */
  int n_part_visibility;
  scn_rgba_expr color, overlay_color, is_hurt_color, on_fire_color;
  bool has_uv_anim;
  scn_expr uv_offset[2], uv_scale[2];
  bool ignore_lighting;
  scn_expr light_color_multiplier; /* default constant 1 */
  bool filter_lighting;
  bool rebuild_animation_matrices;
} scn_render_controller;

/* Case-insensitive wildcard match of a lower-case pattern against a bone name (§6). The one
 * implementation of the rule; anim uses it for materials and part_visibility. */
bool scn_pattern_match(const char *pattern_lower, const char *name);

#endif
