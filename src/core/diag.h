/* diag — the one diagnostics facility every module reports through.
 * Owns: diagnostic records and the sink that collects them. Never prints, never exits:
 * only the command-line front end (src/cli/) turns a sink into text. */
#ifndef MR_DIAG_H
#define MR_DIAG_H

#include <stdarg.h>
#include <stddef.h>

typedef enum mr_level { MR_NOTE = 0, MR_WARNING = 1, MR_ERROR = 2 } mr_level;

/* Stable diagnostic codes: the number never changes meaning once released.
 * Ranges per module: 1xxx core/json, 2xxx molang, 3xxx scene, 4xxx anim,
 * 5xxx raytrace, 6xxx image/diff, 7xxx command line. Each module lists its own
 * codes in its header; docs/diagnostics.md is the table for users. */

typedef struct mr_diag {
  mr_level level;
  int code;            /* stable code, see above */
  char *file;          /* file the problem is in, or NULL */
  int line, col;       /* 1-based position in the file's text; 0 = unknown */
  char *json_path;     /* e.g. minecraft:geometry[0].bones[3].pivot, or NULL */
  char *source_line;   /* the text of `line` (no newline) for a caret, or NULL */
  char *message;       /* one sentence, no trailing period needed */
} mr_diag;

/* A sink owned by the caller. Stores at most MR_DIAG_KEEP records; later ones are
 * still counted. `strict` promotes warnings to errors as they are pushed. */
#define MR_DIAG_KEEP 20000
typedef struct mr_diags {
  mr_diag *items;
  int count, cap;
  int n_notes, n_warnings, n_errors; /* counted even when not stored */
  int dropped;                       /* records not stored because of MR_DIAG_KEEP */
  int strict;
} mr_diags;

/* Where a diagnostic points. All fields optional (NULL / 0). */
typedef struct mr_loc {
  const char *file;
  int line, col;
  const char *json_path;
  const char *source_line;
} mr_loc;

void mr_diags_init(mr_diags *d);
void mr_diags_fini(mr_diags *d);
void mr_diags_clear(mr_diags *d);

/* Pushes one record (message formatted printf-style). Returns the level actually
 * stored (MR_ERROR for a warning under strict). Never fails: on out-of-memory the
 * record is counted and dropped. */
mr_level mr_diag_push(mr_diags *d, mr_level level, int code, const mr_loc *loc, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
mr_level mr_diag_vpush(mr_diags *d, mr_level level, int code, const mr_loc *loc, const char *fmt, va_list ap);

/* Shorthands. */
#define mr_error(d, code, loc, ...) mr_diag_push((d), MR_ERROR, (code), (loc), __VA_ARGS__)
#define mr_warning(d, code, loc, ...) mr_diag_push((d), MR_WARNING, (code), (loc), __VA_ARGS__)

/* Moves every record of src to the end of dst (src is cleared). */
void mr_diags_append(mr_diags *dst, mr_diags *src);

/* 1-based line and column of byte `offset` in text[0..len); also returns the
 * start and length of that line (for source_line). Columns count bytes. */
void mr_text_position(const char *text, size_t len, size_t offset, int *line, int *col,
                      size_t *line_start, size_t *line_len);

#endif
