/* soundtrack: the song, parsed from the project and rendered to memory. */
#include <pthread.h>
#include <stdatomic.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "clock.h"
#include "diag.h"
#include "platform/fsio.h"
#include "soundtrack.h"
#include "synth.h"
#include "wav.h"
#include "text/song_text.h"

/* the level table of frames samples (malloc'd, *n entries), or NULL when out of memory:
 * each entry's RMS over both channels in dB, -60 to 0 as 0 to 255 */
static uint8_t *levels_of(const float *samples, int frames, int *n)
{
    *n = (frames + SOUNDTRACK_LEVEL_FRAMES - 1) / SOUNDTRACK_LEVEL_FRAMES;
    uint8_t *p = malloc((size_t)*n + 1);
    for (int i = 0; p && i < *n; i++) {
        double sum = 0;
        int f0 = i * SOUNDTRACK_LEVEL_FRAMES, f1 = f0 + SOUNDTRACK_LEVEL_FRAMES < frames ? f0 + SOUNDTRACK_LEVEL_FRAMES : frames;
        for (int f = f0; f < f1; f++)
            for (int c = 0; c < 2; c++)
                sum += (double)samples[2 * (size_t)f + c] * samples[2 * (size_t)f + c];
        double db = sum > 0 ? 10.0 * log10(sum / (2.0 * (f1 - f0))) : -100.0;
        double v = (db + 60.0) * (255.0 / 60.0);
        p[i] = (uint8_t)(v <= 0 ? 0 : v >= 255 ? 255 : (int)(v + 0.5));
    }
    if (!p)
        *n = 0;
    return p;
}

/* renders the whole song, in one-second pieces so that *cancel (if given) can stop it, and
 * its level table; the synth state (about 2.6 MiB) lives on the heap */
static float *render(const song *s, int *frames, uint8_t **levels, int *nlevels, const atomic_int *cancel)
{
    synth *sy = malloc(sizeof *sy);
    int n = synth_length(s);
    float *buf = n > 0 ? malloc(sizeof(float) * 2 * (size_t)n) : NULL;
    if (!sy || !buf) {
        free(sy);
        free(buf);
        return NULL;
    }
    synth_init(sy, s);
    for (int at = 0; at < n; at += SYNTH_RATE) {
        if (cancel && atomic_load(cancel)) {
            free(sy);
            free(buf);
            return NULL;
        }
        synth_render(sy, buf + 2 * (size_t)at, n - at < SYNTH_RATE ? n - at : SYNTH_RATE);
    }
    free(sy);
    *frames = n;
    *levels = levels_of(buf, n, nlevels);
    return buf;
}

/* reads and parses path into a new song (malloc'd), or NULL with the errors in *errors */
static song *parse(const char *path, int *errors)
{
    size_t len;
    char *text = fsio_read(NULL, path, &len);
    if (!text) {
        diag_error(path, 0, "cannot read the song");
        *errors = 1;
        return NULL;
    }
    song *s = malloc(sizeof *s); /* a song is a few hundred KiB of fixed arrays */
    *errors = s ? song_parse(s, path, text, len) : 1;
    free(text);
    if (*errors) {
        free(s);
        return NULL;
    }
    return s;
}

static int parse_and_render(soundtrack *out, const char *path)
{
    int errors;
    song *s = parse(path, &errors);
    if (!s)
        return errors;
    double t0 = clock_ms();
    int frames = 0;
    float *samples = render(s, &frames, &out->levels, &out->nlevels, NULL);
    if (!samples) {
        diag_error(path, 0, "out of memory rendering the song");
        free(s);
        return 1;
    }
    out->song = *s;
    free(s);
    out->samples = samples;
    out->frames = frames;
    out->render_ms = clock_ms() - t0;
    return 0;
}

struct soundtrack_job {
    pthread_t thread;
    song *song;
    float *samples;     /* NULL when out of memory or cancelled */
    int frames;
    uint8_t *levels;
    int nlevels;
    double ms;
    atomic_int done, cancel;
    int threaded;       /* else it ran on the caller's thread */
    char path[512];
};

static void *job_run(void *arg)
{
    soundtrack_job *j = arg;
    double t0 = clock_ms();
    j->samples = render(j->song, &j->frames, &j->levels, &j->nlevels, &j->cancel);
    j->ms = clock_ms() - t0;
    atomic_store(&j->done, 1);
    return NULL;
}

static void job_drop(soundtrack *st)
{
    if (!st->job)
        return;
    atomic_store(&st->job->cancel, 1);
    if (st->job->threaded)
        pthread_join(st->job->thread, NULL);
    free(st->job->samples);
    free(st->job->levels);
    free(st->job->song);
    free(st->job);
    st->job = NULL;
}

int soundtrack_reload_async(soundtrack *st, const char *path)
{
    int errors;
    song *s = parse(path, &errors);
    if (!s)
        return errors;
    job_drop(st);
    soundtrack_job *j = calloc(1, sizeof *j);
    if (!j) {
        free(s);
        return 1;
    }
    j->song = s;
    snprintf(j->path, sizeof j->path, "%s", path);
    j->threaded = pthread_create(&j->thread, NULL, job_run, j) == 0;
    if (!j->threaded) /* no thread to be had: render here */
        job_run(j);
    st->job = j;
    return 0;
}

int soundtrack_ready(const soundtrack *st) { return st->job && atomic_load(&st->job->done); }

int soundtrack_swap(soundtrack *st)
{
    soundtrack_job *j = st->job;
    if (!j || !atomic_load(&j->done))
        return 0;
    if (j->threaded)
        pthread_join(j->thread, NULL);
    st->job = NULL;
    if (!j->samples) {
        diag_error(j->path, 0, "out of memory rendering the song");
        free(j->song);
        free(j);
        return 0;
    }
    free(st->samples);
    free(st->levels);
    st->song = *j->song;
    st->samples = j->samples;
    st->frames = j->frames;
    st->levels = j->levels;
    st->nlevels = j->nlevels;
    st->render_ms = j->ms;
    free(j->song);
    free(j);
    return 1;
}

int soundtrack_load(soundtrack *st, const char *path)
{
    memset(st, 0, sizeof *st);
    return parse_and_render(st, path) ? -1 : 0;
}

void soundtrack_read(const soundtrack *st, int first, float *out, int n)
{
    for (int i = 0; i < n; i++) {
        int f = first + i;
        int in = st->samples && f >= 0 && f < st->frames;
        out[2 * i] = in ? st->samples[2 * (size_t)f] : 0.0f;
        out[2 * i + 1] = in ? st->samples[2 * (size_t)f + 1] : 0.0f;
    }
}

double soundtrack_seconds(const soundtrack *st) { return (double)st->frames / SYNTH_RATE; }

float soundtrack_level(const soundtrack *st, double t0, double t1)
{
    double at = t0 * SYNTH_RATE / SOUNDTRACK_LEVEL_FRAMES, to = t1 * SYNTH_RATE / SOUNDTRACK_LEVEL_FRAMES;
    if (!st->levels || !(t1 > t0) || !(to > 0) || !(at < st->nlevels))
        return 0.0f;
    int a = at < 0 ? 0 : (int)at, b = to >= st->nlevels ? st->nlevels : (int)to;
    if (b <= a) /* narrower than an entry: the one it lies in */
        b = a + 1;
    int m = 0;
    for (int i = a; i < b && i < st->nlevels; i++)
        m = st->levels[i] > m ? st->levels[i] : m;
    return (float)m / 255.0f;
}

void soundtrack_free(soundtrack *st)
{
    job_drop(st);
    free(st->samples);
    free(st->levels);
    memset(st, 0, sizeof *st);
}

int soundtrack_write_wav(const soundtrack *st, const char *path, int first, int n)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        diag_error(path, 0, "cannot write");
        return -1;
    }
    uint8_t h[44];
    wav_header(h, (uint32_t)n);
    int ok = fwrite(h, 1, 44, f) == 44;
    float buf[2 * 1024];
    uint8_t pcm[4 * 1024];
    for (int done = 0; done < n && ok; done += 1024) {
        int k = n - done < 1024 ? n - done : 1024;
        soundtrack_read(st, first + done, buf, k);
        for (int i = 0; i < 2 * k; i++) {
            uint16_t v = (uint16_t)wav_sample(buf[i]);
            pcm[2 * i] = (uint8_t)v;
            pcm[2 * i + 1] = (uint8_t)(v >> 8);
        }
        ok = fwrite(pcm, 4, (size_t)k, f) == (size_t)k;
    }
    if (fclose(f) || !ok) {
        diag_error(path, 0, "cannot write");
        return -1;
    }
    return 0;
}
