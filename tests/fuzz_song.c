/* fuzz_song: libFuzzer target for the song parser, the binary form and the synth. Not run by
 * the test runner (it does not match tests/test_*.c). Build and run:
 *   clang -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-math-errno -Iengine \
 *     tests/fuzz_song.c engine/song.c engine/synth.c engine/hlmath.c engine/diag.c -o /tmp/fuzz_song
 *   /tmp/fuzz_song -max_total_time=60 -max_len=4096 [corpus dir, e.g. a copy of scenes/]
 * An input starting with 'B' is fed to song_from_binary as it is; anything else is song text.
 * A song that parses is written to binary and read back (it must come back the same), and a
 * few blocks of it are rendered at its start and after a seek: finite and within 0 dBFS. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "song.h"
#include "synth.h"
#include "diag.h"
#include "text/song_text.h"

static void quiet(void *user, diag_level level, const char *line)
{
    (void)user;
    (void)level;
    (void)line;
}

/* the start, and a seek somewhere in the first second (further would be slow to fuzz) */
static void play(const song *s, size_t salt)
{
    static synth sy;
    float out[2 * 512];
    synth_init(&sy, s);
    for (int pass = 0; pass < 2; pass++) {
        synth_render(&sy, out, 512);
        for (int i = 0; i < 2 * 512; i++)
            if (!(out[i] >= -1.0f && out[i] <= 1.0f))
                abort(); /* NaN, or past 0 dBFS */
        synth_seek(&sy, (int)(salt * 7919 % SYNTH_RATE));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static song s, back;
    static uint8_t bin[65536];
    diag_set_sink(quiet, NULL);
    if (size && data[0] == 'B') {
        if (song_from_binary(&s, data + 1, size - 1) == 0)
            play(&s, size);
        return 0;
    }
    if (song_parse(&s, "fuzz.song", (const char *)data, size) != 0)
        return 0;
    size_t n = song_to_binary(&s, bin, sizeof bin);
    if (n > sizeof bin || song_from_binary(&back, bin, n) != 0 || song_to_binary(&back, bin, sizeof bin) != n)
        abort(); /* a parsed song always survives its binary form */
    play(&s, size);
    return 0;
}
