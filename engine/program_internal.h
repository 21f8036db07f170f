/* program_internal: the tables and the hook that program.c shares with the two ways of
 * building a program, engine/program_frozen.c (the release) and
 * editor/text/program_files.c (the editor). */
#ifndef HL_PROGRAM_INTERNAL_H
#define HL_PROGRAM_INTERNAL_H

#include "program.h"

#define PROGRAM_ATTR_COUNT 5 /* HL_ATTRIBUTES */
extern const GLenum program_stage_type[STAGE_COUNT];
extern const char *const program_std_names[U_COUNT];
extern const char *const program_attrs[PROGRAM_ATTR_COUNT];

/* frees what a build kept of its sources (the editor's: the file lists reloads follow) */
void program_drop_sources(program *p);

#endif
