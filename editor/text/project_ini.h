/* project_ini: the project file (project.ini, docs/formats.md) read into the engine's
 * project model (engine/project.h). The editor's only: the release has its scenes frozen. */
#ifndef HL_PROJECT_INI_H
#define HL_PROJECT_INI_H

#include <stddef.h>
#include "project.h"

/* Parses a project file held in memory. *out is overwritten (not freed) with every good
 * line; each problem goes to diag naming path and line. Returns the number of errors. */
int project_parse(project *out, const char *path, const char *text, size_t len);

#endif
