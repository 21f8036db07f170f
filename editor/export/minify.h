/* minify: the export's GLSL minifier. Drops comments and spaces, shortens number
 * literals, renames locals and functions, and renames uniforms, attributes and
 * varyings through one demo-wide map that the generated C code reads too. */
#ifndef HL_MINIFY_H
#define HL_MINIFY_H

#include <stddef.h>

/* The stage decides what a global `in` / `out` is: a vertex `in` is an attribute,
 * the other `in`s and non-fragment `out`s are varyings. NONE: any in/out is kept
 * unless the map names it. */
typedef enum minify_stage {
    MINIFY_STAGE_NONE, MINIFY_STAGE_VERTEX, MINIFY_STAGE_GEOMETRY, MINIFY_STAGE_FRAGMENT, MINIFY_STAGE_COUNT
} minify_stage;

/* what a map entry is (a bit mask: one name may be a uniform here, a varying there) */
enum { MINIFY_UNIFORM = 1, MINIFY_ATTRIBUTE = 2, MINIFY_VARYING = 4, MINIFY_ALL = 7 };

/* The demo-wide rename map: long name -> short name. Renaming through it is by
 * name, in every shader, wherever the name is not a field after '.', so the same
 * uniform (or varying) gets the same short name in every stage and program.
 * Use: add (or scan) every shader, assign once, then minify and ask get. */
typedef struct minify_names minify_names;

minify_names *minify_names_new(void);
void minify_names_free(minify_names *n);
/* a name to rename, kind MINIFY_UNIFORM/ATTRIBUTE/VARYING, `uses` added to its count
 * (short names go by count, most used first) */
void minify_names_add(minify_names *n, const char *name, int kind, int uses);
/* a name that is never renamed and never used as a short name */
void minify_names_keep(minify_names *n, const char *name);
/* adds the uniforms, attributes and varyings that src declares (kinds in the
 * mask, 0 = all) with their use counts, and keeps every name src cannot have
 * renamed (in preprocessor lines, struct or block members, block names). Returns
 * 0, or -1 on a lexing error (reported through diag). */
int minify_names_scan(minify_names *n, const char *src, size_t len, minify_stage stage, int kinds,
                      const char *path);
/* gives every entry not kept its short name; after this the map is frozen */
void minify_names_assign(minify_names *n);
/* the short name, or NULL if name is not renamed (unknown, kept, or not yet assigned) */
const char *minify_names_get(const minify_names *n, const char *name);
/* 1 when the map has the name at all: to rename, or kept (a shader declares or uses it) */
int minify_names_known(const minify_names *n, const char *name);
/* entries in assignment order, for the generated C table: returns the kind mask,
 * 0 past the end; *short_name is NULL for a kept entry */
int minify_names_entry(const minify_names *n, int i, const char **name, const char **short_name);

/* Zero means off: an all-zero opts only removes comments and spaces and shortens numbers. */
typedef struct minify_opts {
    int rename_locals;          /* local and global variables, parameters, block instance names */
    int rename_functions;       /* user functions (one name per overload set, never main) and struct types */
    int rename_uniforms;        /* uniforms and vertex attributes found in names */
    int rename_varyings;        /* varyings found in names */
    int strip_line_directives;  /* drop #line */
    minify_stage stage;
    const minify_names *names;  /* may be NULL: no interface renaming */
    const char *path;           /* for messages; NULL: "<glsl>" */
} minify_opts;

/* Returns the minified text (malloc'd, NUL-terminated, length in *out_len), or NULL
 * on a lexing error or a map name this shader cannot rename, reported through diag.
 *
 * Preprocessor lines keep their own line; every identifier that appears in one is
 * never renamed anywhere in the shader, so macros keep working without being
 * expanded. Struct and block members, block names, layout qualifiers, gl_* and
 * every GLSL keyword and built-in stay as they are. Renaming is by name within the
 * shader (shadowing and overloads survive as they are), and new names avoid every
 * name that stays. A fragment shader's output is renamed only when it has one. */
char *minify_glsl(const char *src, size_t len, const minify_opts *o, size_t *out_len);

/* Minifies the n stages of one program. With o->names set it is minify_glsl per
 * stage (the varyings the map holds are renamed alike everywhere). Without a map
 * and with rename_varyings, a map of this program's varyings is made and used,
 * so vs out / gs in,out / fs in still match. out[i] / out_len[i] receive the
 * results; returns 0, or -1 with nothing allocated. */
int minify_program(const char *const *src, const size_t *len, const minify_stage *stage, int n,
                   const minify_opts *o, char **out, size_t *out_len);

#endif
