/* fsio: the editor's file reader for the engine (hl_read_fn), and path helpers. */
#ifndef HL_FSIO_H
#define HL_FSIO_H

#include <stddef.h>

/* reads a whole file, NUL-terminated; NULL if it cannot be read */
char *fsio_read(void *user, const char *path, size_t *len);
/* the bundled demo's directory: the parent of the directory holding this binary,
 * written relative to the current directory when it is below it */
const char *fsio_default_project(void);
int fsio_mkdir_p(const char *dir);
/* hotloop's own files (the scene API's headers in engine/, the engine's shaders in
 * engine/shaders/, the players' sources, the new-project template): PREFIX/share/hotloop
 * beside an installed binary, the repository beside a built one, or $HOTLOOP_HOME */
const char *fsio_hotloop_dir(void);

#endif
