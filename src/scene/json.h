/* json — Bedrock JSON on top of cJSON: comments, trailing commas and a BOM accepted, every
 * value keeps its line:column and JSON path, keys looked up case-insensitively in one place.
 * Never prints: syntax errors and type/key problems are diagnostics (codes 1xxx, 3001–3009). */
#ifndef MR_SCN_JSON_H
#define MR_SCN_JSON_H

#include <stdbool.h>
#include <stddef.h>

#include <cJSON.h>

#include "diag.h"

/* Limits are errors with numbers in them. cJSON's own limit is 1000; ours is lower, so a
 * 10000-deep file is refused by the reader before cJSON recurses. */
#define SCN_JSON_MAX_DEPTH 256
#define SCN_JSON_MAX_SIZE (64u * 1024u * 1024u) /* bytes per file */

/* Diagnostic codes of the JSON reader (1xxx). */
enum {
  SCN_JSON_E_SYNTAX = 1001,     /* malformed JSON; the message says what was expected */
  SCN_JSON_E_COMMENT = 1002,    /* block comment without its closing star-slash */
  SCN_JSON_E_DEPTH = 1003,      /* nesting deeper than SCN_JSON_MAX_DEPTH */
  SCN_JSON_E_READ = 1004,       /* file cannot be read, or larger than SCN_JSON_MAX_SIZE */
  SCN_JSON_W_DUPLICATE = 1005,  /* the same key twice in one object (the last one is used) */
  SCN_JSON_E_MEMORY = 1006      /* out of memory while parsing */
};

/* Diagnostics the typed getters below push (shared by every scene loader, 3xxx). */
enum {
  SCN_W_UNKNOWN_KEY = 3001,     /* a key no loader knows (typo?); an error under strict */
  SCN_E_TYPE = 3002,            /* a value of the wrong JSON type */
  SCN_E_MISSING = 3003          /* a required key is absent */
};

typedef struct scn_json scn_json;

/* Parses text[0..len) (copied; may start with a BOM). `file` is the name diagnostics show.
 * Returns NULL after pushing exactly one error when the text is not valid Bedrock JSON. */
scn_json *scn_json_parse(const char *file, const char *text, size_t len, mr_diags *diags);
/* Reads and parses a file; `display` (or path when NULL) is the name diagnostics show. */
scn_json *scn_json_load(const char *path, const char *display, mr_diags *diags);
void scn_json_destroy(scn_json *j);

const cJSON *scn_json_root(const scn_json *j);
const char *scn_json_file(const scn_json *j);
/* The original text (as read, BOM included) and its length. */
const char *scn_json_text(const scn_json *j, size_t *len);

/* 1-based line and column (bytes, not counting a BOM) where `node`'s value starts; for a
 * member the key's position is available with key=true. False for a foreign node. */
bool scn_json_pos(const scn_json *j, const cJSON *node, bool key, int *line, int *col);
/* Writes the JSON path of a node, e.g. `minecraft:geometry[0].bones[3].pivot` (the root is
 * the empty path). Returns the length written (truncated to size-1). */
size_t scn_json_path(const scn_json *j, const cJSON *node, char *buf, size_t size);

/* Pushes a diagnostic located at `node` (file, line:col, JSON path, source line).
 * node NULL = the file as a whole. Returns the level stored (strict may promote). */
mr_level scn_json_diag(const scn_json *j, mr_diags *d, mr_level level, int code, const cJSON *node,
                       const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* THE key lookup: case-insensitive (ASCII), and when an object holds the key more than once
 * the LAST occurrence wins (§1.2). NULL when absent or when obj is not an object. Do not
 * use cJSON_GetObjectItem* anywhere else in src/scene/. */
const cJSON *scn_json_get(const cJSON *obj, const char *key);
/* Case-insensitive ASCII string equality, the comparison scn_json_get uses. */
bool scn_json_key_eq(const char *a, const char *b);

/* Warns SCN_W_UNKNOWN_KEY for every key of obj not in `known` (NULL-terminated list; the
 * list holds both used keys and known-but-ignored ones). Keys compare case-insensitively;
 * entries ending in '*' match by prefix. Returns the number of unknown keys. */
int scn_json_check_keys(const scn_json *j, mr_diags *d, const cJSON *obj, const char *const *known,
                        const char *what);

/* Typed getters: when the value is absent they return false and leave *out alone; when it
 * has the wrong type they push SCN_E_TYPE at the value and return false. Numbers written as
 * strings ("0.5", Molang-style "1.0f") are accepted as numbers (§1.2). */
bool scn_json_number(const scn_json *j, mr_diags *d, const cJSON *v, float *out);
bool scn_json_bool(const scn_json *j, mr_diags *d, const cJSON *v, bool *out);
/* A string (not copied; lives as long as the document). */
bool scn_json_string(const scn_json *j, mr_diags *d, const cJSON *v, const char **out);
/* An array of exactly n numbers. */
bool scn_json_vec(const scn_json *j, mr_diags *d, const cJSON *v, float *out, int n);
/* The JSON type name of a value for messages ("number", "string", "object", ...). */
const char *scn_json_type_name(const cJSON *v);
/* Parses a decimal number as Bedrock writes them ("0.5", "1.0f", " 2 "); false if not one. */
bool scn_json_parse_float(const char *s, float *out);

#endif
