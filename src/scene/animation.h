/* animation — animations (§4) and animation controllers (§5) as loaded, immutable data.
 * Owns: keyframe channels, loop modes, controller states and transitions. Every Molang
 * string is compiled once at load (scn_expr); nothing here is evaluated per frame — that
 * is src/anim/'s job. Bone names are stored lower case for case-insensitive matching. */
#ifndef MR_ANIMATION_H
#define MR_ANIMATION_H

#include <stdbool.h>

#include "molang.h"

/* A number that is either constant (prog == NULL) or Molang to evaluate. */
typedef struct scn_expr {
  const mol_program *prog;
  float value;
} scn_expr;

typedef enum scn_lerp { SCN_LERP_LINEAR = 0, SCN_LERP_CATMULLROM, SCN_LERP_STEP } scn_lerp;

/* Keyframes per channel and timeline entries per animation; more is SCN_E_LIMIT (3014) and the
 * channel or timeline is ignored. Vanilla's largest channel has 52 keys (bee wings). */
#define SCN_MAX_KEYFRAMES 65536

typedef struct scn_keyframe {
  float time;          /* seconds; keys sorted ascending, unique */
  scn_expr pre[3];     /* missing pre = post (resolved at load) */
  scn_expr post[3];    /* missing post = pre (resolved at load) */
  bool has_pre_post;   /* the file gave distinct pre and post (matters for Catmull-Rom, §4.3) */
  scn_lerp lerp;
} scn_keyframe;

/* A channel (rotation, position or scale). A plain value (number, string, array) is stored
 * as ONE key at time 0. n_keys == 0: the animation does not touch this channel. */
typedef struct scn_channel {
  scn_keyframe *keys;
  int n_keys;
} scn_channel;

typedef enum scn_channel_id { SCN_ROTATION = 0, SCN_POSITION, SCN_SCALE, SCN_CHANNELS } scn_channel_id;

typedef struct scn_bone_anim {
  const char *bone;                 /* lower case */
  scn_channel channels[SCN_CHANNELS];
  bool rotation_relative_to_entity; /* relative_to: {rotation: entity} */
} scn_bone_anim;

typedef struct scn_timeline_entry {
  float time;
  const mol_program **stmts;
  int n_stmts;
} scn_timeline_entry;

typedef enum scn_loop { SCN_LOOP_ONCE = 0, SCN_LOOP_REPEAT, SCN_LOOP_HOLD } scn_loop;

typedef struct scn_animation {
  const char *identifier;           /* "animation.pig.walk" (as written) */
  const char *file;                 /* pack-relative path */
  const char *source;               /* the file as diagnostics name it (pack folder/path) */
  const char *json_path;            /* animations.<id> */
  scn_loop loop;
  float length;                     /* animation_length, else the last key time (0 if none) */
  bool length_declared;
  const mol_program *anim_time_update; /* NULL = anim_time + delta_time */
  const mol_program *start_delay;      /* NULL = 0 */
  const mol_program *loop_delay;       /* NULL = 0 */
  scn_expr blend_weight;               /* default constant 1 */
  bool override_previous;
  scn_bone_anim *bones;
  int n_bones;
  scn_timeline_entry *timeline;        /* sorted by time */
  int n_timeline;
} scn_animation;

/* ---- controllers ------------------------------------------------------------------------ */

typedef struct scn_state_anim {
  const char *name;        /* short name, resolved through the entity's animations map */
  const mol_program *weight; /* NULL = 1 */
} scn_state_anim;

typedef struct scn_transition {
  int target;              /* index into the controller's states */
  const mol_program *condition;
} scn_transition;

typedef struct scn_curve_point {
  float x, y;
} scn_curve_point;

typedef struct scn_state_variable {
  const char *name;        /* canonical "variable.x" */
  int var_id;              /* symtab variable id */
  const mol_program *input;
  scn_curve_point *curve;  /* remap_curve sorted by x; n_curve == 0 = identity */
  int n_curve;
} scn_state_variable;

typedef struct scn_state {
  const char *name;        /* as written; matched case-insensitively */
  scn_state_anim *anims;
  int n_anims;
  scn_transition *transitions;  /* in file order: the first true one wins */
  int n_transitions;
  float blend_time;             /* blend_transition in seconds, 0 = none */
  scn_curve_point *blend_curve; /* blend_transition as a curve of outgoing weight over time, or NULL */
  int n_blend_curve;
  bool blend_via_shortest_path;
  const mol_program **on_entry; /* Molang statements only (`@s event` / `/command` strings are skipped) */
  int n_on_entry;
  const mol_program **on_exit;
  int n_on_exit;
  scn_state_variable *variables;
  int n_variables;
} scn_state;

typedef struct scn_controller {
  const char *identifier;  /* "controller.animation.sheep.move" */
  const char *file;
  const char *source;      /* the file as diagnostics name it (pack folder/path) */
  const char *json_path;   /* animation_controllers.<id> */
  scn_state *states;
  int n_states;
  int initial_state;       /* index; initial_state, else "default", else 0 */
} scn_controller;

#endif
