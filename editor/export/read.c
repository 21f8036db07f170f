/* read: the export's first step. Reads the project as the release will hold it:
 * project.ini, each scene's parameters and tracks, and the song in its binary form. */
#include <stdio.h>
#include <stdlib.h>
#include "diag.h"
#include "export_internal.h"
#include "platform/fsio.h"
#include "text/path.h"
#include "text/song_text.h"

int ex_read_project(exporter *x)
{
    char path[PATH_MAX + 64];
    path_join(path, sizeof path, x->root, "project.ini");
    size_t len;
    char *text = fsio_read(NULL, path, &len);
    if (!text) {
        diag_error(path, 0, "cannot read file");
        return -1;
    }
    int errors = project_parse(&x->proj, path, text, len);
    free(text);
    if (errors)
        return -1;
    if (x->proj.count > (int)(sizeof x->params / sizeof x->params[0])) {
        diag_error(path, 0, "too many scenes for the export (%d)", x->proj.count);
        return -1;
    }
    for (int i = 0; i < x->proj.count; i++) {
        char rel[128];
        snprintf(rel, sizeof rel, "scenes/%s.ini", x->proj.scenes[i].name);
        path_join(path, sizeof path, x->root, rel);
        text = fsio_read(NULL, path, &len);
        if (!text) {
            diag_error(path, 0, "cannot read file");
            return -1;
        }
        errors = params_parse_ini(&x->ps[i], path, text, len);
        free(text);
        if (errors)
            return -1;
    }
    if (x->proj.song[0]) {
        path_join(path, sizeof path, x->root, x->proj.song);
        song *s = malloc(sizeof *s);
        if (!s || song_load_file(s, path)) {
            free(s);
            return -1;
        }
        x->song_size = song_to_binary(s, NULL, 0);
        x->song = malloc(x->song_size);
        if (!x->song || song_to_binary(s, x->song, x->song_size) != x->song_size) {
            free(s);
            return -1;
        }
        free(s);
    }
    return 0;
}
