/* fsio: the editor's file reader for the engine (hl_read_fn), and path helpers. */
#ifndef HL_FSIO_H
#define HL_FSIO_H

#include <stddef.h>

/* reads a whole file, NUL-terminated; NULL if it cannot be read */
char *fsio_read(void *user, const char *path, size_t *len);
/* the bundled demo's directory: an install's share/hotloop/demo, else the repository the
 * binary was built in (written relative to the current directory when it is below it) */
const char *fsio_default_project(void);
int fsio_mkdir_p(const char *dir);
/* hotloop's own files (the scene API's headers in engine/, the engine's shaders in
 * engine/shaders/, the players' sources, the new-project template): PREFIX/share/hotloop
 * beside an installed binary, the repository beside a built one, or $HOTLOOP_HOME */
const char *fsio_hotloop_dir(void);
/* writes a whole file (not atomically: for new files); 0, or -1 with errno set */
int fsio_write(const char *path, const void *data, size_t len);
/* 0: dir does not exist, 1: an empty directory, 2: a directory with files, -2: not a
 * directory, -1: cannot be read (errno) */
int fsio_dir_state(const char *dir);
/* copies the tree under from into to (made if missing); -1 with the path that failed in
 * failed (errno set) */
int fsio_copy_tree(const char *from, const char *to, char *failed, size_t n);

#endif
