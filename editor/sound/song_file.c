/* song_file: song_load_file (engine/song.h) for the editor host, which reads files;
 * the engine parses text it is handed. */
#include <stdlib.h>
#include <string.h>
#include "diag.h"
#include "platform/fsio.h"
#include "song.h"
#include "text/song_text.h"

int song_load_file(song *out, const char *path)
{
    size_t len = 0;
    char *text = fsio_read(NULL, path, &len);
    if (!text) {
        memset(out, 0, sizeof *out);
        diag_error(path, 0, "cannot read the file");
        return 1;
    }
    int errors = song_parse(out, path, text, len);
    free(text);
    return errors;
}
