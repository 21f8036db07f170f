/* soundtrack: a project's song, rendered once into memory so the editor and the
 * offline renderer can read any range at once (seeking is an index, not a
 * re-synthesis). A reload keeps the last good song and its samples when the new
 * text has errors. */
#ifndef HL_SOUNDTRACK_H
#define HL_SOUNDTRACK_H

#include "song.h"

typedef struct soundtrack {
    song song;
    float *samples;     /* interleaved stereo at SYNTH_RATE */
    int frames;
    double render_ms;   /* how long the last render took */
} soundtrack;

/* parses and renders path; 0 on success, else the errors went to diag and *st is empty */
int soundtrack_load(soundtrack *st, const char *path);
/* re-reads path: on success the new song and samples replace the old, on errors the
 * old stay; returns the number of errors */
int soundtrack_reload(soundtrack *st, const char *path);
/* copies frames [first, first + n) as interleaved stereo, silence outside the song */
void soundtrack_read(const soundtrack *st, int first, float *out, int n);
double soundtrack_seconds(const soundtrack *st);
void soundtrack_free(soundtrack *st);

/* writes frames [first, first + n) as a 16-bit stereo WAV; 0 or -1 (reported) */
int soundtrack_write_wav(const soundtrack *st, const char *path, int first, int n);

#endif
