/* path: joining the project's paths, the one way every room does it. */
#ifndef HL_PATH_H
#define HL_PATH_H

#include <stddef.h>

/* out = dir + "/" + name, or name alone when dir is "" (the current directory). A result
 * longer than n - 1 bytes is cut (paths are bounded by the fields they land in). Returns 1
 * when it fit, 0 when it was cut. */
int path_join(char *out, size_t n, const char *dir, const char *name);

#endif
