/* audio_alsa: playback through ALSA on a thread of its own. The thread copies a
 * period at a time under the lock and writes it outside it; it never runs ahead of
 * the wall clock by more than the buffer, so a device that does not pace itself
 * (ALSA's file plugin, used by the tests) still plays in real time. */
#include <alsa/asoundlib.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "audio.h"
#include "clock.h"
#include "diag.h"
#include "synth.h"
#include "wav.h"

#define PERIOD 1024
#define LATENCY_US 60000

struct audio {
    snd_pcm_t *pcm;
    pthread_t thread;
    pthread_mutex_t lock;
    pthread_cond_t wake;
    const soundtrack *st;
    int playing, quit, restart;
    long pos;                 /* next frame to write */
    long start;               /* frame at which this play began */
    double start_ms;          /* wall clock of that start */
    long written;             /* frames written since the start */
    int latency;
};

static void *run(void *arg)
{
    audio *a = arg;
    int16_t pcm[PERIOD * 2];
    float buf[PERIOD * 2];
    pthread_mutex_lock(&a->lock);
    while (!a->quit) {
        if (!a->playing) {
            pthread_cond_wait(&a->wake, &a->lock);
            continue;
        }
        if (a->restart) {
            snd_pcm_drop(a->pcm);
            snd_pcm_prepare(a->pcm);
            a->restart = 0;
        }
        /* pace: stay at most one buffer ahead of the wall clock */
        double ahead_ms = (double)(a->written - a->latency) * 1000.0 / SYNTH_RATE - (clock_ms() - a->start_ms);
        if (ahead_ms > 2.0) {
            pthread_mutex_unlock(&a->lock);
            struct timespec ts = { 0, (long)(ahead_ms * 1e6 < 2e7 ? ahead_ms * 1e6 : 2e7) };
            nanosleep(&ts, NULL);
            pthread_mutex_lock(&a->lock);
            continue;
        }
        soundtrack_read(a->st, (int)a->pos, buf, PERIOD);
        a->pos += PERIOD;
        a->written += PERIOD;
        pthread_mutex_unlock(&a->lock);
        for (int i = 0; i < PERIOD * 2; i++)
            pcm[i] = wav_sample(buf[i]);
        snd_pcm_sframes_t n = snd_pcm_writei(a->pcm, pcm, PERIOD);
        if (n < 0)
            snd_pcm_recover(a->pcm, (int)n, 1);
        pthread_mutex_lock(&a->lock);
    }
    pthread_mutex_unlock(&a->lock);
    return NULL;
}

/* ALSA prints its own diagnostics on stderr when there is no card; one line of ours says it */
static void quiet(const char *file, int line, const char *fn, int err, const char *fmt, ...)
{
    (void)file, (void)line, (void)fn, (void)err, (void)fmt;
}

audio *audio_open(const char *device)
{
    snd_lib_error_set_handler(quiet);
    snd_pcm_t *pcm = NULL;
    const char *name = device ? device : "default";
    int err = snd_pcm_open(&pcm, name, SND_PCM_STREAM_PLAYBACK, 0);
    if (err >= 0)
        err = snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 2, SYNTH_RATE, 1,
                                 LATENCY_US);
    if (err < 0) {
        diag_info("hotloop: no sound (ALSA device '%s': %s): playing silently on the wall clock", name,
                  snd_strerror(err));
        if (pcm)
            snd_pcm_close(pcm);
        return NULL;
    }
    audio *a = calloc(1, sizeof *a);
    if (!a) {
        snd_pcm_close(pcm);
        return NULL;
    }
    a->pcm = pcm;
    snd_pcm_uframes_t buffer = 0, period = 0;
    snd_pcm_get_params(pcm, &buffer, &period);
    a->latency = (int)buffer;
    pthread_mutex_init(&a->lock, NULL);
    pthread_cond_init(&a->wake, NULL);
    if (pthread_create(&a->thread, NULL, run, a)) {
        snd_pcm_close(pcm);
        free(a);
        return NULL;
    }
    return a;
}

void audio_play(audio *a, const soundtrack *st, int frame)
{
    pthread_mutex_lock(&a->lock);
    a->st = st;
    a->pos = a->start = frame;
    a->written = 0;
    a->start_ms = clock_ms();
    a->playing = 1;
    a->restart = 1;
    pthread_cond_signal(&a->wake);
    pthread_mutex_unlock(&a->lock);
}

void audio_stop(audio *a)
{
    pthread_mutex_lock(&a->lock);
    if (a->playing)
        a->restart = 1;
    a->playing = 0;
    a->st = NULL;
    pthread_mutex_unlock(&a->lock);
}

int audio_position(audio *a)
{
    pthread_mutex_lock(&a->lock);
    int pos = -1;
    if (a->playing) {
        /* what has been heard: the wall clock since the start less the buffer's latency,
         * bounded by what was written */
        long heard = (long)((clock_ms() - a->start_ms) * SYNTH_RATE / 1000.0) - a->latency;
        long max = a->written;
        pos = (int)(a->start + (heard < 0 ? 0 : heard < max ? heard : max));
    }
    pthread_mutex_unlock(&a->lock);
    return pos;
}

int audio_latency(const audio *a) { return a->latency; }

void audio_close(audio *a)
{
    if (!a)
        return;
    pthread_mutex_lock(&a->lock);
    a->quit = 1;
    pthread_cond_signal(&a->wake);
    pthread_mutex_unlock(&a->lock);
    pthread_join(a->thread, NULL);
    snd_pcm_drop(a->pcm);
    snd_pcm_close(a->pcm);
    pthread_mutex_destroy(&a->lock);
    pthread_cond_destroy(&a->wake);
    free(a);
}
