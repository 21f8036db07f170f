/* program_files: what the editor's program builds know beyond engine/program.h, shared
 * with the export so that the release's shaders are the editor's. */
#ifndef HL_PROGRAM_FILES_H
#define HL_PROGRAM_FILES_H

/* the lines a Shadertoy fragment gets after the stage prelude (PROGRAM_SHADERTOY) */
extern const char program_shadertoy_prelude[];
/* 1 when a fragment's text defines mainImage and no main: Shadertoy's form */
int program_is_shadertoy(const char *text);

#endif
