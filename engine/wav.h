/* wav: the song as 16-bit stereo PCM at SYNTH_RATE, the one way every part of hotloop turns
 * its samples into sound or a file: `hotloop render --wav`, the editor's ALSA output, the
 * players. Header only, no C library: the release inlines what it uses. */
#ifndef HL_WAV_H
#define HL_WAV_H

#include <stdint.h>
#include "synth.h"

/* a float sample as 16 bits: clamped to [-1, 1], scaled by 32767 and truncated */
static inline int16_t wav_sample(float v)
{
    v = v < -1.0f ? -1.0f : v > 1.0f ? 1.0f : v;
    return (int16_t)(v * 32767.0f);
}

/* the 44-byte header of a file of `frames` stereo frames */
static inline void wav_header(uint8_t h[44], uint32_t frames)
{
    static const uint8_t fmt[36] = { 'R', 'I', 'F', 'F', 0, 0, 0, 0, 'W', 'A', 'V', 'E', 'f', 'm', 't', ' ',
                                     16, 0, 0, 0, 1, 0, 2, 0, /* PCM, stereo */
                                     SYNTH_RATE & 0xff, SYNTH_RATE >> 8 & 0xff, SYNTH_RATE >> 16, 0,
                                     SYNTH_RATE * 4 & 0xff, SYNTH_RATE * 4 >> 8 & 0xff, SYNTH_RATE * 4 >> 16, 0,
                                     4, 0, 16, 0 };
    uint32_t bytes = frames * 4, riff = 36 + bytes;
    for (int i = 0; i < 36; i++)
        h[i] = fmt[i];
    h[36] = 'd', h[37] = 'a', h[38] = 't', h[39] = 'a';
    for (int i = 0; i < 4; i++) {
        h[4 + i] = (uint8_t)(riff >> 8 * i);
        h[40 + i] = (uint8_t)(bytes >> 8 * i);
    }
}

#endif
