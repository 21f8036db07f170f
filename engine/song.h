/* song: what the synth plays. Instruments (patches of byte parameters), patterns of notes, an
 * arrangement placing patterns on bars, and automation keys; its hand-written text form
 * (song_parse, docs/song.md) and its compact binary form (song_to_binary / song_from_binary).
 * Plain fixed-size arrays: a song copies with =, needs no freeing, and the release fills one
 * from its binary form without an allocator. */
#ifndef HL_SONG_H
#define HL_SONG_H

#include <stddef.h>
#include <stdint.h>

enum {
    SONG_MAX_INSTR = 16,
    SONG_MASTER = SONG_MAX_INSTR,   /* the parameter row of the master bus (delay, reverb, gain) */
    SONG_MAX_PATTERNS = 128,
    SONG_MAX_NOTES = 4096,          /* over all patterns */
    SONG_MAX_PLACES = 512,          /* arrangement entries */
    SONG_MAX_AUTO = 256,            /* automation keys */
    SONG_MAX_EVENTS = 8192,         /* notes once the arrangement is played out */
    SONG_MAX_STEPS = 256,           /* of a pattern, and of a note */
    SONG_MAX_SECONDS = 1800,        /* of a song; and at most 65535 steps */
    SONG_NAME_MAX = 24              /* including the terminating NUL */
};

/* Parameters are bytes 0..255; synth_param_value() maps them to units (Hz, seconds, dB...).
 * The text form writes units and rounds them to the nearest byte. Instrument rows use
 * SP_NONE+1 .. SP_INSTR_COUNT-1, the master row SP_INSTR_COUNT+1 .. SP_COUNT-1. */
typedef enum song_param {
    SP_NONE,
    SP_WAVE,        /* synth_wave of the main oscillator */
    SP_UNISON,      /* 1..4 copies of it, detuned and spread */
    SP_DETUNE,      /* cents between the outermost unison copies and the note, 0..100 */
    SP_SPREAD,      /* stereo width of the unison copies, 0..1 */
    SP_PW,          /* pulse width of square waves, 0..1 */
    SP_WAVE2,       /* second oscillator, SYNTH_WAVE_OFF for none */
    SP_SEMI2,       /* its interval in semitones, -128..127 */
    SP_FINE2,       /* and in cents, -64..63.5 */
    SP_LEVEL2,      /* its level, 0..1 */
    SP_TUNE,        /* semitones added to every note, -128..127 */
    SP_ATTACK,      /* amplitude envelope: seconds, seconds, level, seconds */
    SP_DECAY,
    SP_SUSTAIN,
    SP_RELEASE,
    SP_MATTACK,     /* modulation envelope, same units */
    SP_MDECAY,
    SP_MSUSTAIN,
    SP_MRELEASE,
    SP_FILTER,      /* synth_filter */
    SP_CUTOFF,      /* Hz, 20..20000 */
    SP_RESO,        /* resonance 0..1 */
    SP_ENVCUT,      /* octaves the modulation envelope moves the cutoff, -8..8 */
    SP_ENVPITCH,    /* semitones it moves the pitch, -64..63.5 */
    SP_KEYTRACK,    /* how far the cutoff follows the note, 0..1 */
    SP_LFORATE,     /* Hz, 0.02..20 */
    SP_LFOPITCH,    /* vibrato depth in cents, 0..100 */
    SP_LFOCUT,      /* cutoff wobble in octaves, 0..4 */
    SP_DRIVE,       /* soft saturation before the filter, 0..1 */
    SP_GAIN,        /* dB, -60..+16 (byte 0 is silence) */
    SP_PAN,         /* -1 (left) .. 1 (right) */
    SP_DELAY,       /* send to the delay bus, 0..1 */
    SP_REVERB,      /* send to the reverb bus, 0..1 */
    SP_POLY,        /* voices this instrument may hold at once, 1..16 */
    SP_INSTR_COUNT,
    SP_DELAY_TIME,  /* master: delay in grid steps, 1..64 */
    SP_FEEDBACK,    /* 0..0.95 */
    SP_DELAY_DAMP,  /* darkening of each repeat, 0..1 */
    SP_REVERB_TIME, /* seconds to fall by 60 dB */
    SP_REVERB_DAMP, /* darkening of the tail, 0..1 */
    SP_MASTER_GAIN, /* dB, as SP_GAIN */
    SP_COUNT
} song_param;

typedef enum synth_wave {
    SYNTH_WAVE_OFF,
    SYNTH_WAVE_SAW,
    SYNTH_WAVE_SQUARE,
    SYNTH_WAVE_TRIANGLE,
    SYNTH_WAVE_SINE,
    SYNTH_WAVE_NOISE,
    SYNTH_WAVE_COUNT
} synth_wave;

typedef enum synth_filter {
    SYNTH_FILTER_OFF,
    SYNTH_FILTER_LP,
    SYNTH_FILTER_BP,
    SYNTH_FILTER_HP,
    SYNTH_FILTER_COUNT
} synth_filter;

typedef struct song_note {
    uint16_t step;      /* from the pattern's start, < pattern steps */
    uint16_t len;       /* steps, 1..SONG_MAX_STEPS */
    uint8_t note;       /* MIDI number, 60 = C4 */
    uint8_t vel;        /* 1..127 */
} song_note;

typedef struct song_pattern {
    uint16_t first, count;  /* notes[first .. first+count-1], sorted by step */
    uint16_t steps;         /* length, 1..SONG_MAX_STEPS */
} song_pattern;

typedef struct song_place {
    uint16_t step;          /* start, in grid steps from the song's start */
    uint8_t instr, pattern;
    uint8_t repeat;         /* times played back to back, >= 1 */
    int8_t transpose;       /* semitones */
} song_place;

/* Between two keys of one (instr, param) a value goes linearly, in bytes; before the
 * first key the patch's own value holds, after the last key the last value. */
typedef struct song_auto {
    uint16_t step;
    uint8_t instr;          /* 0..ninstr-1, or SONG_MASTER */
    uint8_t param;
    uint8_t value;
} song_auto;

typedef struct song {
    uint8_t tempo;          /* beats per minute, 30..255 */
    uint8_t beats;          /* per bar, 1..16 */
    uint8_t steps;          /* grid steps per bar, 1..64 */
    uint16_t bars;          /* length of the song */
    int ninstr, npatterns, nnotes, nplaces, nauto;
    uint8_t param[SONG_MAX_INSTR + 1][SP_COUNT];    /* row SONG_MASTER: the master bus */
    song_pattern pattern[SONG_MAX_PATTERNS];
    song_note note[SONG_MAX_NOTES];
    song_place place[SONG_MAX_PLACES];
    song_auto autom[SONG_MAX_AUTO];  /* grouped by (instr, param), by step within a group */
    /* names, for messages and tools; not in the binary form */
    char instr_name[SONG_MAX_INSTR][SONG_NAME_MAX];
    char pattern_name[SONG_MAX_PATTERNS][SONG_NAME_MAX];
} song;

/* The compact form the release embeds (written by editor/text/song.c's song_to_binary; read
 * here, in engine/synth.c): no names, no line numbers. Returns 0, or -1 for truncated or
 * inconsistent data. */
int song_from_binary(song *out, const uint8_t *data, size_t size);

#endif
