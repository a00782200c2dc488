/* fuzz_json — the Bedrock JSON reader (src/scene/json.h) on arbitrary bytes: parse, then walk
 * every node through the position, path, diagnostic and typed-getter API. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"

/* Visits every node (the reader refuses nesting past SCN_JSON_MAX_DEPTH, so the recursion
 * is bounded by it). */
static void walk(const scn_json *j, mr_diags *d, const cJSON *node, int depth) {
  int line, col;
  char path[512];
  float v[3], x;
  bool b;
  const char *s;
  scn_json_pos(j, node, false, &line, &col);
  if (node->string) scn_json_pos(j, node, true, &line, &col);
  scn_json_path(j, node, path, sizeof path);
  scn_json_path(j, node, path, 4); /* truncation */
  scn_json_number(j, d, node, &x);
  scn_json_bool(j, d, node, &b);
  if (scn_json_string(j, d, node, &s)) scn_json_parse_float(s, &x);
  scn_json_vec(j, d, node, v, 3);
  (void)scn_json_type_name(node);
  if (depth == 1) scn_json_diag(j, d, MR_WARNING, 9999, node, "fuzz %d", depth);
  if (cJSON_IsObject(node)) {
    static const char *const known[] = {"format_version", "minecraft:*", "bones", NULL};
    scn_json_check_keys(j, d, node, known, "object");
    for (const cJSON *c = node->child; c; c = c->next)
      if (c->string) (void)scn_json_get(node, c->string);
    (void)scn_json_get(node, "FORMAT_VERSION");
  }
  for (const cJSON *c = node->child; c; c = c->next) walk(j, d, c, depth + 1);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mr_diags d;
  mr_diags_init(&d);
  d.strict = size > 0 && (data[0] & 1); /* both sinks: strict promotes the warnings */
  scn_json *j = scn_json_parse("fuzz.json", (const char *)data, size, &d);
  if (j) {
    size_t len;
    const char *text = scn_json_text(j, &len);
    if (len != size || (size && memcmp(text, data, size))) abort(); /* the text is kept as read */
    walk(j, &d, scn_json_root(j), 0);
    scn_json_diag(j, &d, MR_ERROR, 9999, NULL, "whole file");
    scn_json_destroy(j);
  } else if (d.n_errors < 1 || (!d.strict && d.n_errors != 1)) {
    abort(); /* contract: NULL after exactly one error (strict may promote earlier warnings) */
  }
  mr_diags_fini(&d);
  return 0;
}
