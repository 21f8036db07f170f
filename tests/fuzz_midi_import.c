/* fuzz_midi_import: libFuzzer entry for Standard MIDI File import: any bytes are refused with
 * a message or imported into song text that hotloop's own parser takes without an error. */
#define _DEFAULT_SOURCE
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include "diag.h"
#include "sound/midi_import.h"
#include "text/song_text.h"

static void quiet(void *user, diag_level level, const char *line) { (void)user, (void)level, (void)line; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    static song s;
    if (!path[0]) {
        snprintf(path, sizeof path, "/tmp/hl-fuzz-midi-%d.mid", (int)getpid());
        diag_set_sink(quiet, NULL);
    }
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len);
    if (!out)
        return 0;
    int errors = midi_import(path, out);
    fclose(out);
    if (errors == 0 && song_parse(&s, "song.txt", text, len) != 0)
        abort(); /* import wrote what the parser refuses */
    free(text);
    return 0;
}
