/* soundtrack: a project's song, rendered once into memory so the editor and the
 * offline renderer can read any range at once (seeking is an index, not a
 * re-synthesis). A reload keeps the last good song and its samples when the new
 * text has errors. */
#ifndef HL_SOUNDTRACK_H
#define HL_SOUNDTRACK_H

#include <stdint.h>
#include "song.h"

typedef struct soundtrack_job soundtrack_job;

#define SOUNDTRACK_LEVEL_FRAMES 512  /* frames summed up by each entry of the level table */

typedef struct soundtrack {
    song song;
    float *samples;     /* interleaved stereo at SYNTH_RATE */
    int frames;
    uint8_t *levels;    /* the RMS of each SOUNDTRACK_LEVEL_FRAMES in dB, -60 to 0 as 0 to 255 */
    int nlevels;
    double render_ms;   /* how long the last render took */
    soundtrack_job *job;  /* a render in the background (soundtrack_reload_async) */
} soundtrack;

/* parses and renders path; 0 on success, else the errors went to diag and *st is empty */
int soundtrack_load(soundtrack *st, const char *path);
/* The editor's reload: parses path at once (errors: reported, nothing changes, the count
 * returned) and renders the new song on a thread of its own while the old one keeps
 * playing; a render still running for an earlier save is dropped. */
int soundtrack_reload_async(soundtrack *st, const char *path);
/* 1 when a background render has finished: soundtrack_swap will not wait */
int soundtrack_ready(const soundtrack *st);
/* puts the finished render in place of the song and samples (call it with nothing
 * reading st, the sound stopped); 1 if it did, 0 if there was none to put */
int soundtrack_swap(soundtrack *st);

/* copies frames [first, first + n) as interleaved stereo, silence outside the song */
void soundtrack_read(const soundtrack *st, int first, float *out, int n);
double soundtrack_seconds(const soundtrack *st);
/* how loud seconds [t0, t1) are: the largest RMS of the level table's entries there, from
 * -60 dB (0) to 0 dB (1), for the timeline's waveform (a column costs a few lookups,
 * whatever it spans); 0 outside the song */
float soundtrack_level(const soundtrack *st, double t0, double t1);
/* frees it all, waiting for (and dropping) a background render */
void soundtrack_free(soundtrack *st);

/* writes frames [first, first + n) as a 16-bit stereo WAV; 0 or -1 (reported) */
int soundtrack_write_wav(const soundtrack *st, const char *path, int first, int n);

#endif
