/* audio: the editor's sound output. The soundtrack plays from a frame on; the
 * frame now heard drives the editor's clock while playing. One backend, ALSA; with
 * no sound device the editor runs silently on the wall clock. */
#ifndef HL_AUDIO_H
#define HL_AUDIO_H

#include "soundtrack.h"

typedef struct audio audio;

/* opens an ALSA PCM (NULL: "default"); NULL after one line saying why */
audio *audio_open(const char *device);
/* plays st from `frame` on, replacing what played (a seek costs one buffer) */
void audio_play(audio *a, const soundtrack *st, int frame);
/* stops; when it returns, st is no longer read (so it may be reloaded) */
void audio_stop(audio *a);
/* the frame now coming out, or -1 when stopped */
int audio_position(audio *a);
/* output latency in frames (the device's buffer) */
int audio_latency(const audio *a);
void audio_close(audio *a);

#endif
