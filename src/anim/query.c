/* query.c — the query table of one instance (§8): input values (defaults overridden by the
 * scene file / command line), engine-computed queries (time, controller state, geometry rest
 * data) and the handler for unknown names (reads 0, counted as a warning by the caller). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "anim_internal.h"

/* Every query the vanilla pack uses (docs/vanilla-stats.md) is a known input; unlisted
 * defaults are 0 (§8). Names without the "query." prefix. */
static const char *const known_inputs[] = {
    "is_baby", "modified_move_speed", "target_x_rotation", "variant", "target_y_rotation", "is_saddled",
    "frame_alpha", "is_in_water", "is_spectator", "model_scale", "is_on_ground", "head_y_rotation", "is_riding",
    "item_is_charged", "is_sitting", "is_item_equipped", "has_rider", "property", "is_sleeping",
    "armor_color_slot", "is_sneaking", "is_celebrating", "is_grazing", "is_riding_any_entity_of_type",
    "swell_amount", "is_angry", "is_standing", "has_target", "mark_variant", "is_swimming", "standing_scale",
    "is_moving", "has_dash_cooldown", "hurt_time", "vertical_speed", "lie_amount", "is_admiring",
    "main_hand_item_use_duration", "is_invisible", "has_cape", "main_hand_item_max_duration", "roll_counter",
    "sit_amount", "is_item_name_any", "is_in_lava", "is_gliding", "is_charging", "blocking", "is_chested",
    "invulnerable_ticks", "is_casting", "armor_texture_slot", "equipped_item_any_tag", "is_eating",
    "item_remaining_use_duration", "is_interested", "is_crawling", "is_digging", "death_ticks",
    "is_shield_powered", "previous_squish_value", "surface_particle_texture_coordinate",
    "surface_particle_texture_size", "surface_particle_color", "body_y_rotation", "sleep_rotation",
    "is_shaking_wetness", "is_dancing", "is_playing_dead", "is_jump_goal_jumping", "is_tamed", "is_using_item",
    "kinetic_weapon_delay", "kinetic_weapon_dismount_duration", "kinetic_weapon_knockback_duration",
    "kinetic_weapon_damage_duration", "position_delta", "structural_integrity", "sneeze_counter", "is_pregnant",
    "is_laying_egg", "facing_target_to_range_attack", "is_stunned", "is_eating_mob", "is_roaring",
    "get_animation_frame", "swelling_dir", "swim_amount", "head_x_rotation", "is_stalking", "is_searching",
    "timer_flag_1", "timer_flag_2", "is_sheared", "is_powered", "is_shaking", "skin_id", "current_squish_value",
    "fuse_time", "is_emerging", "camera_rotation", "movement_direction", "eye_target_x_rotation",
    "eye_target_y_rotation", "hurt_direction", "is_scared", "body_x_rotation", "is_resting", "is_charged",
    "is_carrying_block", "is_levitating", "is_croaking", "is_alive", "is_leashed", "is_delayed_attacking",
    "timer_flag_3", "ticks_since_last_kinetic_weapon_hit", "is_sniffing", "is_sonic_boom", "has_player_rider",
    "ground_speed", "wing_flap_position", "life_span", "texture_frame_index", "is_celebrating_special",
    "time_since_last_vibration_detection", "cape_flap_amount", "head_roll_angle", "tail_angle",
    "unhappy_counter", "is_emoting", "can_damage_nearby_mobs", "is_in_ui", "show_bottom",
    "is_attached_to_entity", "is_elder", "is_ghost", "health", "is_persona_or_premium_skin", "overlay_alpha",
    "shake_time", "equipment_count", "has_any_leashed_entity_of_type", "is_jumping", "wing_flap_speed",
    "has_head_gear", "trade_tier", "heartbeat_phase", "shake_angle", "is_on_fire", "is_hurt", "has_armor_slot",
    "armor_material_slot", "is_moving", "is_tamed", "is_wall_climbing", "is_breathing", "is_onfire",
};

static const struct {
  const char *name;
  float value;
} nonzero_defaults[] = {
    {"is_on_ground", 1.0f}, {"is_alive", 1.0f}, {"model_scale", 1.0f}, {"health", 20.0f},
    {"fuse_time", -1.0f}, {"time_since_last_vibration_detection", -1.0f},
    {"ticks_since_last_kinetic_weapon_hit", -1.0f}, {"structural_integrity", 1.0f}, {"is_breathing", 1.0f},
};

/* Variables the game itself sets (§8 "engine-provided variables", vanilla-stats.md: read but
 * never assigned by any pack script): they start as 0 instead of unset, so reading them is not
 * a warning. `historical_frame_*` (ender dragon) by prefix. Names without "variable.". */
static const char *const engine_vars[] = {
"stand_anim", "attack_time", "swim_amount", "gliding_speed_value", "first_person_item_rotation_factor", "is_brandishing_spear", 
"leftarmswim_amount", "left_arm_swim_amount", "rightarmswim_amount", "right_arm_swim_amount", "shake_tail", "has_target", 
"shulker.facingdirection", "attack_state", "use_item_startup_progress", "use_item_interval_progress", "is_first_person", "open_mouth", 
"is_enchanted", "squid.tentacle_angle", "map_face_icon", "is_holding_left", "attack_animation_tick", "shulker.peekamount", 
"liedownamount", "short_arm_offset_right", "short_arm_offset_left", "is_vertical_splitscreen", "jump_rotation", "is_paperdoll", 
"is_holding_spyglass", "is_using_vr", "damage_nearby_mobs", "animationamountprev", "animationamount", "agent.swinganimationduration", 
"liedownamounttail", "offer_flower_tick", "raise_arms", "crossbow_charge", "is_horizontal_splitscreen", "agent.anim_state", 
"decortextureindex", "animation_frames_face", "animation_frames_32x32", "animation_frames_128x128", "isflashing", "is_tooting_goat_horn", 
"is_using_brush", "has_trim", "trim_path", "agent.ishovering", "lieonplayer", "should_bow_head", 
"rail_offset.x", "rail_offset.y", "rail_offset.z", "rail_rotation.z", "bob_animation", "player_arm_height", 
"use_baby_geo", "glow_alpha", "goat_has_right_horn", "goat_has_left_horn", "use_blinking_animation", "tropicalfish.base", 
"agent.easein", "agent.movespeedscalar", "agent.swinganimationtick", "is_sneaking", "tp_melee_spear_attack_arm_rotation_x", "tp_melee_spear_attack_item_rotation_x", 
"fp_melee_spear_use_item_position_x", "fp_melee_spear_use_item_position_y", "fp_melee_spear_use_item_position_z", "fp_melee_spear_use_item_rotation_y", "fp_melee_spear_use_item_rotation_z", "fp_melee_spear_attack_item_position_x", 
"fp_melee_spear_attack_item_position_y", "fp_melee_spear_attack_item_position_z", "fp_melee_spear_attack_item_rotation_y", "fp_melee_spear_attack_item_rotation_z", "fp_melee_spear_use_attachable_rotation_z", "fp_melee_spear_attack_attachable_rotation_z", 
"tp_melee_spear_attack_attachable_position_z", "squid.swim_rotation", "isholdingitem", "ischarging", "is_patterned", "tropicalfish.pattern", 
"is_dyed", "cracks_index", "player_x_rotation", 
};

/* Sets the engine-provided variables of the store to 0. */
void anim_engine_vars_init(anim_instance *I);
void anim_engine_vars_init(anim_instance *I) {
  int n = mol_symtab_variable_count(I->syms);
  if (n > I->vars.count) n = I->vars.count;
  for (int id = 0; id < n; id++) {
    const char *full = mol_symtab_variable_name(I->syms, id);
    if (!full || strncmp(full, "variable.", 9) != 0) continue;
    const char *nm = full + 9;
    bool eng = strncmp(nm, "historical_frame_", 17) == 0;
    for (size_t k = 0; !eng && k < sizeof engine_vars / sizeof engine_vars[0]; k++) eng = strcmp(nm, engine_vars[k]) == 0;
    /* gliding_speed_value divides walk swings (zombie, skeleton …): 1 when not gliding [infer] */
    if (eng) I->vars.slots[id] = mol_num(strcmp(nm, "gliding_speed_value") == 0 ? 1.0f : 0.0f);
  }
}

static anim_instance *inst_of(void *user) { return (anim_instance *)user; }

static mol_value q_value(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  if (I->qstr[c->query_id]) {
    mol_value v = {MOL_STR, 0.0f, I->qstr[c->query_id]};
    return v;
  }
  return mol_num(I->qval[c->query_id]);
}
static mol_value q_unknown(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  I->unknown_qid = c->query_id;
  return mol_num(0.0f);
}
static mol_value q_anim_time(void *user, const mol_call *c) {
  (void)c;
  return mol_num(inst_of(user)->ev.anim_time);
}
static mol_value q_delta_time(void *user, const mol_call *c) {
  (void)c;
  return mol_num(inst_of(user)->ev.delta);
}
static mol_value q_life_time(void *user, const mol_call *c) {
  (void)c;
  return mol_num(inst_of(user)->ev.life_time);
}
static mol_value q_time_stamp(void *user, const mol_call *c) {
  (void)c;
  return mol_num(floorf(20.0f * inst_of(user)->ev.life_time));
}
static mol_value q_lerp_time(void *user, const mol_call *c) {
  (void)c;
  return mol_num(inst_of(user)->ev.lerp_alpha);
}
/* modified_distance_moved / walk_distance when not given: speed · T (§8). */
static mol_value q_distance_auto(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  (void)c;
  int sid = mol_symtab_find_query(I->syms, "query.modified_move_speed");
  float speed = (sid >= 0 && sid < I->n_q) ? I->qval[sid] : 0.0f;
  return mol_num(speed * I->ev.life_time);
}

/* Controller queries: the enclosing controller's current state (§5 step 4). */
static bool ctrl_finished(anim_instance *I, bool all) {
  int cn = I->ev.ctrl_node;
  if (cn < 0) return false;
  const anim_node *n = &I->nodes[cn];
  const anim_ctrl_state *cs = &I->sim.ctrls[n->slot];
  if (!cs->started) return false;
  int first = n->state_first[cs->state], count = n->state_count[cs->state];
  int n_clips = 0, n_done = 0;
  for (int i = 0; i < count; i++) {
    const anim_node *ch = &I->nodes[I->children[first + i]];
    if (ch->kind != ANIM_NODE_CLIP) continue;
    n_clips++;
    if (I->sim.clips[ch->slot].finished) n_done++;
  }
  return all ? n_done == n_clips : n_done > 0;
}
static mol_value q_all_finished(void *user, const mol_call *c) {
  (void)c;
  return mol_num(ctrl_finished(inst_of(user), true) ? 1.0f : 0.0f);
}
static mol_value q_any_finished(void *user, const mol_call *c) {
  (void)c;
  return mol_num(ctrl_finished(inst_of(user), false) ? 1.0f : 0.0f);
}
static mol_value q_state_time(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  (void)c;
  int cn = I->ev.ctrl_node;
  if (cn < 0) return mol_num(0.0f);
  const anim_ctrl_state *cs = &I->sim.ctrls[I->nodes[cn].slot];
  if (!cs->started) return mol_num(0.0f);
  return mol_num((float)(I->ev.frame - cs->entry_frame) * I->dt);
}

/* ---- geometry rest data ------------------------------------------------------------------ */

static const geo_bone *arg_bone(anim_instance *I, const mol_call *c) {
  if (!I->ev.geo || c->nargs < 1 || c->args[0].kind != MOL_STR || !c->args[0].str) return NULL;
  int b = geo_model_find_bone(I->ev.geo, c->args[0].str);
  return b >= 0 ? &I->ev.geo->bones[b] : NULL;
}
static int member_axis(const char *m) {
  if (!m) return 0;
  const char *dot = strrchr(m, '.');
  char a = dot ? dot[1] : m[0];
  return a == 'y' ? 1 : a == 'z' ? 2 : 0;
}
static int arg_axis(const mol_call *c, int i) {
  if (c->nargs <= i) return 0;
  if (c->args[i].kind == MOL_STR && c->args[i].str) return member_axis(c->args[i].str);
  int a = (int)c->args[i].num;
  return a < 0 ? 0 : a > 2 ? 2 : a;
}
static mol_value q_bone_origin(void *user, const mol_call *c) {
  const geo_bone *b = arg_bone(inst_of(user), c);
  return mol_num(b ? b->pivot[member_axis(c->member)] : 0.0f);
}
static mol_value q_bone_rotation(void *user, const mol_call *c) {
  const geo_bone *b = arg_bone(inst_of(user), c);
  if (!b) return mol_num(0.0f);
  float r[3];
  anim_bone_rest_rotation(b, r);
  return mol_num(r[member_axis(c->member)]);
}
static mol_value q_default_pivot(void *user, const mol_call *c) {
  const geo_bone *b = arg_bone(inst_of(user), c);
  int axis = c->nargs >= 2 ? arg_axis(c, 1) : member_axis(c->member);
  return mol_num(b ? b->pivot[axis] : 0.0f);
}
static mol_value q_bone_aabb(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  const geo_bone *b = arg_bone(I, c);
  if (!b || b->n_cubes == 0) return mol_num(0.0f);
  bool want_max = c->member && strncmp(c->member, "max", 3) == 0;
  int axis = member_axis(c->member);
  float v = want_max ? -INFINITY : INFINITY;
  for (int i = 0; i < b->n_cubes; i++) {
    const geo_cube *q = &I->ev.geo->cubes[b->first_cube + i];
    float lo = q->origin[axis] - q->inflate, hi = q->origin[axis] + q->size[axis] + q->inflate;
    v = want_max ? fmaxf(v, hi) : fminf(v, lo);
  }
  return mol_num(v);
}
static mol_value q_root_locator(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  const geo_model *g = I->ev.geo;
  if (!g || c->nargs < 1 || c->args[0].kind != MOL_STR || !c->args[0].str) return mol_num(0.0f);
  int axis = c->nargs >= 2 ? arg_axis(c, 1) : member_axis(c->member);
  for (int i = 0; i < g->n_locators; i++)
    if (g->locators[i].name && strcasecmp(g->locators[i].name, c->args[0].str) == 0)
      return mol_num(g->locators[i].offset[axis]);
  return mol_num(0.0f);
}
static mol_value q_empty_string(void *user, const mol_call *c) {
  anim_instance *I = inst_of(user);
  if (I->qstr[c->query_id]) {
    mol_value v = {MOL_STR, 0.0f, I->qstr[c->query_id]};
    return v;
  }
  mol_value v = {MOL_STR, 0.0f, mol_symtab_intern(I->syms, "", 0)};
  return v;
}

static const struct {
  const char *name;
  mol_query_fn fn;
} computed[] = {
    {"anim_time", q_anim_time},
    {"delta_time", q_delta_time},
    {"life_time", q_life_time},
    {"time_stamp", q_time_stamp},
    {"key_frame_lerp_time", q_lerp_time},
    {"all_animations_finished", q_all_finished},
    {"all_animation_finished", q_all_finished}, /* spelling used by the 1.12 doc */
    {"any_animation_finished", q_any_finished},
    {"state_time", q_state_time},
    {"bone_origin", q_bone_origin},
    {"bone_rotation", q_bone_rotation},
    {"get_default_bone_pivot", q_default_pivot},
    {"bone_aabb", q_bone_aabb},
    {"get_root_locator_offset", q_root_locator},
    {"get_equipped_item_name", q_empty_string},
    {"get_name", q_empty_string},
};

/* Builds qtab/qval/qstr for every query id of the symtab, applying `overrides`. */
bool anim_queries_build(anim_instance *I, const scn_override *ov, int n_ov);
bool anim_queries_build(anim_instance *I, const scn_override *ov, int n_ov) {
  /* ids for the overrides first, so the table covers them */
  for (int i = 0; i < n_ov; i++)
    if (ov[i].name && strncmp(ov[i].name, "query.", 6) == 0) mol_symtab_query(I->syms, ov[i].name);
  int n = mol_symtab_query_count(I->syms);
  I->n_q = n;
  I->qtab = calloc((size_t)(n ? n : 1), sizeof *I->qtab);
  I->qval = calloc((size_t)(n ? n : 1), sizeof *I->qval);
  I->qstr = calloc((size_t)(n ? n : 1), sizeof *I->qstr);
  if (!I->qtab || !I->qval || !I->qstr) return false;
  for (int id = 0; id < n; id++) {
    const char *full = mol_symtab_query_name(I->syms, id);
    const char *nm = full && strncmp(full, "query.", 6) == 0 ? full + 6 : full ? full : "";
    mol_query_fn fn = NULL;
    for (size_t k = 0; k < sizeof computed / sizeof computed[0] && !fn; k++)
      if (strcmp(nm, computed[k].name) == 0) fn = computed[k].fn;
    if (!fn && (strcmp(nm, "modified_distance_moved") == 0 || strcmp(nm, "walk_distance") == 0)) fn = q_distance_auto;
    if (!fn) {
      for (size_t k = 0; k < sizeof known_inputs / sizeof known_inputs[0] && !fn; k++)
        if (strcmp(nm, known_inputs[k]) == 0) fn = q_value;
      if (!fn && (strncmp(nm, "is_", 3) == 0 || strncmp(nm, "has_", 4) == 0)) fn = q_value;
    }
    for (size_t k = 0; k < sizeof nonzero_defaults / sizeof nonzero_defaults[0]; k++)
      if (strcmp(nm, nonzero_defaults[k].name) == 0) I->qval[id] = nonzero_defaults[k].value;
    I->qtab[id] = fn ? fn : q_unknown;
  }
  /* overrides replace defaults and computed values (except the animation clock) */
  for (int i = 0; i < n_ov; i++) {
    if (!ov[i].name || strncmp(ov[i].name, "query.", 6) != 0) continue;
    int id = mol_symtab_find_query(I->syms, ov[i].name);
    if (id < 0 || id >= n) continue;
    const char *nm = ov[i].name + 6;
    if (strcmp(nm, "anim_time") == 0 || strcmp(nm, "delta_time") == 0 || strcmp(nm, "key_frame_lerp_time") == 0 ||
        strcmp(nm, "all_animations_finished") == 0 || strcmp(nm, "any_animation_finished") == 0 ||
        strcmp(nm, "state_time") == 0 || strcmp(nm, "life_time") == 0)
      continue; /* computed by the simulation; use --time / fixed anim_time instead */
    I->qval[id] = ov[i].value;
    I->qstr[id] = ov[i].str ? mol_symtab_intern(I->syms, ov[i].str, strlen(ov[i].str)) : NULL;
    if (I->qtab[id] != q_empty_string) I->qtab[id] = q_value;
  }
  return true;
}

/* The canonical query name of an id, for messages. */
const char *anim_query_name(const anim_instance *I, int id);
const char *anim_query_name(const anim_instance *I, int id) {
  const char *s = id >= 0 ? mol_symtab_query_name(I->syms, id) : NULL;
  return s ? s : "?";
}
