/* read: how a host hands the engine its files (the editor reads them from disk; the release
 * has none, its data is frozen into the program). */
#ifndef HL_READ_H
#define HL_READ_H

#include <stddef.h>

/* Returns a malloc'd, NUL-terminated buffer (length in *len) or NULL if the file is missing.
 * The engine frees it. */
typedef char *(*hl_read_fn)(void *user, const char *path, size_t *len);

#endif
