/* export: `hotloop export`: freezes a project into C data (frozen.c: parameters and
 * tracks as bytes, shaders include-expanded and minified, the song in binary form),
 * checks the minified shaders against the originals, builds the Win32 release and the
 * Linux player from that one file, and reports where the bytes go. */
#ifndef HL_EXPORT_H
#define HL_EXPORT_H

#define EXPORT_BUDGET (128 * 1024)   /* over this the export fails */
#define EXPORT_TARGET (64 * 1024)
#define EXPORT_AMBITION (32 * 1024)

typedef struct export_opts {
    const char *project;   /* the demo's directory */
    const char *src_root;  /* hotloop's source tree (Makefile, engine/, player/) */
    const char *out;       /* NULL: SRC_ROOT/build/release */
    int check_size;        /* check frames' width (height = width * 9 / 16); 0: 320 */
} export_opts;

/* where the bytes of demo.exe go */
typedef struct export_sizes {
    long total;            /* the file */
    long code;             /* .text */
    long shaders, song, tracks;  /* frozen data, inside .rdata */
    long other;            /* headers, imports, engine tables, section padding */
} export_sizes;

/* Runs every step with a progress line on stderr and the size report on stdout.
 * Returns 0, 1 for an error in the project, a failed check or build, or a release
 * over EXPORT_BUDGET (the files stay written for inspection). */
int export_run(const export_opts *o);

/* Reads the section sizes of a PE file into s->total and s->code; 0 or -1. */
int export_pe_sizes(const char *path, export_sizes *s);

#endif
