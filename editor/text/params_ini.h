/* params_ini: scene parameter files (docs/formats.md) read into the engine's parameter
 * model (engine/params.h), and the INI plumbing the project file parser shares. The editor's
 * only: the release has its parameters frozen. */
#ifndef HL_PARAMS_INI_H
#define HL_PARAMS_INI_H

#include <stddef.h>
#include "diag.h"
#include "params.h"

/* What a scene parameter file may hold (docs/formats.md): past either, the first line over
 * is an error and the parameters or keys from there on are left out, the rest of the file
 * read as ever. The release holds far fewer (255 of each, editor/export/freeze.c). */
#define PARAMS_INI_MAX_PARAMS 4096   /* per scene */
#define PARAMS_INI_MAX_KEYS 100000   /* per track, its sections together */

/* Parses a scene parameter file held in memory (docs/formats.md). *out is overwritten
 * (not freed) with every good line, even when others are wrong; each problem goes to
 * diag naming path and line. Returns the number of errors (warnings do not count). */
int params_parse_ini(param_set *out, const char *path, const char *text, size_t len);

/* --- INI plumbing shared with the project file parser --- */

typedef struct params_ini_scan params_ini_scan;
struct params_ini_scan {
    const char *path;  /* for messages */
    void *user;
    /* "[name]" at line: return nonzero to receive its entries; report unknown ones yourself */
    int (*section)(params_ini_scan *s, const char *name, int line);
    /* "name = value" (inline comment and surrounding blanks removed) in an accepted section */
    void (*entry)(params_ini_scan *s, const char *name, const char *value, int line);
    /* filled by the scan */
    int errors;        /* errors reported through params_ini_error */
    int empty;         /* the text held nothing but blanks */
    int stop;          /* set to end the scan early */
};

/* Runs inih over text, checking each line first: NUL bytes and other binary data, lines
 * too long for inih, malformed headers and lines, entries before any section, an empty
 * file. Returns s->errors. */
int params_ini_scan_text(params_ini_scan *s, const char *text, size_t len);
/* report through diag and count; after many errors the scan stops */
void params_ini_error(params_ini_scan *s, int line, const char *fmt, ...) HL_PRINTF(3, 4);
void params_ini_warn(params_ini_scan *s, int line, const char *fmt, ...) HL_PRINTF(3, 4);
/* A plain decimal number ("-1", "0.35", "2e-3"), finite, nothing else (no hex, inf, nan).
 * Returns 1 and sets *out, or 0. */
int params_parse_number(const char *s, float *out);
/* a valid C / GLSL identifier that fits PARAM_NAME_MAX (no keyword check) */
int params_is_identifier(const char *s);
/* a printable, shortened copy of user text for messages */
const char *params_shown(char *buf, size_t size, const char *s);

#endif
