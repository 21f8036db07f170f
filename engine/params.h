/* params: the parameter/track model. A parameter is a named float, int, bool, vec3
 * or color with a slider range, either a constant or a track of keys interpolated the
 * GNU Rocket way (step, linear, smooth, ramp). Parsing from INI text is editor/text/params_ini.c. */
#ifndef HL_PARAMS_H
#define HL_PARAMS_H

#include <stddef.h>
#include <stdint.h>
#include "diag.h"
#include "hlmath.h"

#define PARAM_NAME_MAX 32 /* including the terminating NUL */

typedef enum param_type {
    PARAM_NONE,
    PARAM_FLOAT,
    PARAM_INT,
    PARAM_BOOL,
    PARAM_VEC3,
    PARAM_COLOR,
    PARAM_TYPE_COUNT
} param_type;

/* how the segment that starts at a key goes to the next key */
typedef enum interp {
    INTERP_NONE,
    INTERP_STEP,   /* hold the key's value until the next key */
    INTERP_LINEAR,
    INTERP_SMOOTH, /* smoothstep: 3u^2 - 2u^3 */
    INTERP_RAMP,   /* u^2 */
    INTERP_COUNT
} interp;

typedef struct track_key {
    float time;       /* seconds, scene-local */
    float value[3];   /* scalars use value[0] */
    interp mode;
    int line;         /* source line, 0 if made in code */
} track_key;

typedef struct param {
    char name[PARAM_NAME_MAX];
    param_type type;
    float value[3];   /* the constant (the declared value when there is a track) */
    float min, max, step;
    unsigned char has_range, has_step; /* written in the file, rather than defaults */
    track_key *keys;  /* sorted by strictly increasing time; NULL when constant */
    int nkeys;
    int line;         /* line of the declaration in [params] */
    int track_line;   /* line of the first [track.NAME] header, 0 if none */
} param;

typedef struct param_set {
    param *items;
    int count, cap;
} param_set;

int param_components(param_type t); /* 3 for vec3 and color, 1 otherwise */

/* Floats as the frozen data stores them (engine/frozen.h): one a short decimal gives (m / 10^k,
 * |m| < 2^24, k < 7, which one float division gives back exactly) as a varint of
 * zigzag(m) << 3 | k, in 1 to 4 bytes; any other as 7 and its 4 bytes. The value read back
 * has the very bits packed. pack writes at most 5 bytes and returns how many. */
size_t param_float_pack(float v, uint8_t out[5]);
HL_FLOATCALL float param_float_unpack(const uint8_t **q);
const char *param_type_name(param_type t);
const char *interp_name(interp m);

/* Value at scene time t: the constant, or the track (the first key's value before it, the
 * last's after it). Ints and bools come out rounded; out[1], out[2] are 0 for scalars. */
void param_eval(const param *p, float t, float out[3]);
HL_FLOATCALL float param_evalf(const param *p, float t);

/* Sets the constant, clamped to the range (and rounded for int and bool). */
void param_set_value(param *p, const float v[3]);

/* Inserts a key keeping the keys sorted; a key at an existing time replaces it.
 * Returns the key's index, or -1 when out of memory. */
int param_add_key(param *p, float time, const float v[3], interp mode, int line);

int params_find(const param_set *s, const char *name); /* index or -1 */
/* Appends a parameter with the type's default range and step, value 0 (min if 0 is out of
 * range). NULL if the name does not fit PARAM_NAME_MAX or memory is out. The pointer is
 * valid until the next params_add. The caller checks that the name is new. */
param *params_add(param_set *s, const char *name, param_type type);
void params_free(param_set *s);
/* deep copy into *dst (overwritten, not freed); 0 on success, -1 when out of memory */
int params_clone(param_set *dst, const param_set *src);

#endif
