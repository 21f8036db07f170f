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
    long budget;           /* bytes demo.exe may have; 0: EXPORT_BUDGET */
    int best;              /* pack demo.exe with a search for its own contexts (minutes) */
} export_opts;

/* where the bytes of demo.exe go: as linked (demo.raw.exe) and as packed into demo.exe */
enum { EXPORT_CODE, EXPORT_SHADERS, EXPORT_SONG, EXPORT_TRACKS, EXPORT_OTHER, EXPORT_PARTS };
typedef struct export_sizes {
    long total;                   /* demo.exe, the file */
    long linked;                  /* demo.raw.exe, the player as linked */
    long stub;                    /* demo.exe's own headers, unpacker and imports */
    unsigned char mask[16];       /* the packer's context masks (UNPACK_MODELS of them) */
    long raw[EXPORT_PARTS];       /* bytes of each part in demo.raw.exe */
    long packed[EXPORT_PARTS];    /* and what they cost packed (other: headers, imports, tables) */
    struct export_object {        /* the player's code and constants by object file (its link map) */
        char name[48];            /* "engine/synth", "scenes/intro", "libgcc" */
        long linked, packed;
    } obj[48];
    int nobj;
} export_sizes;

/* Runs every step with a progress line on stderr and the size report on stdout.
 * Returns 0, 1 for an error in the project, a failed check or build, or a release
 * over the budget (the files stay written for inspection). */
int export_run(const export_opts *o);

#endif
