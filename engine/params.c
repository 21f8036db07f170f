/* params: the parameter/track model, evaluation and editing. No parsing and no I/O
 * here: the release links this file alone, with the sets baked in as static data. */
#include <stdlib.h>
#include <string.h>
#include "hlmath.h"
#include "params.h"

int param_components(param_type t)
{
    return t == PARAM_VEC3 || t == PARAM_COLOR ? 3 : 1;
}

/* 10^k as a float, exact for k <= 10 */
static float pow10_(int k)
{
    float p = 1.0f;
    while (k-- > 0)
        p *= 10.0f;
    return p;
}

size_t param_float_pack(float v, uint8_t out[5])
{
    uint32_t u = 7;
    for (int k = 0; k < 7; k++) {
        double x = (double)v * (double)pow10_(k);
        if (!(x > -16777216.0 && x < 16777216.0)) /* NaN too */
            break;
        int32_t m = (int32_t)(x < 0.0 ? x - 0.5 : x + 0.5);
        if (m <= -16777216 || m >= 16777216) /* rounded up to 2^24: no longer exact as a float */
            break;
        float back = (float)m / pow10_(k);
        if (!memcmp(&back, &v, sizeof v)) { /* bit for bit: -0 stays raw */
            u = (m < 0 ? ~((uint32_t)m << 1) : (uint32_t)m << 1) << 3 | (uint32_t)k;
            break;
        }
    }
    size_t n = 0;
    for (uint32_t w = u;; w >>= 7) {
        out[n++] = (uint8_t)((w & 127) | (w > 127 ? 128 : 0));
        if (w <= 127)
            break;
    }
    if (u == 7) {
        memcpy(out + n, &v, sizeof v);
        n += sizeof v;
    }
    return n;
}

HL_FLOATCALL float param_float_unpack(const uint8_t **q)
{
    uint32_t u = 0;
    for (int sh = 0;; sh += 7) {
        uint8_t b = *(*q)++;
        u |= (uint32_t)(b & 127) << sh;
        if (!(b & 128))
            break;
    }
    float v;
    if ((u & 7) == 7) {
        memcpy(&v, *q, sizeof v);
        *q += sizeof v;
        return v;
    }
    int32_t m = (int32_t)(u >> 4) ^ -(int32_t)(u >> 3 & 1);
    return (float)m / pow10_((int)(u & 7));
}

const char *param_type_name(param_type t)
{
    static const char *names[PARAM_TYPE_COUNT] = { "none", "float", "int", "bool", "vec3", "color" };
    return t >= 0 && t < PARAM_TYPE_COUNT ? names[t] : "none";
}

const char *interp_name(interp m)
{
    static const char *names[INTERP_COUNT] = { "linear", "step", "linear", "smooth", "ramp" };
    return m >= 0 && m < INTERP_COUNT ? names[m] : "linear";
}

static int is_whole(param_type t)
{
    return t == PARAM_INT || t == PARAM_BOOL;
}

static float round_half_up(float x)
{
    return m_floor(x + 0.5f);
}

/* the segment's shape at u in [0, 1); INTERP_NONE is the default, linear */
static float interp_shape(interp m, float u)
{
    switch (m) {
    case INTERP_STEP: return 0.0f;
    case INTERP_SMOOTH: return u * u * (3.0f - 2.0f * u);
    case INTERP_RAMP: return u * u;
    default: return u;
    }
}

void param_eval(const param *p, float t, float out[3])
{
    int n = param_components(p->type);
    const float *src = p->value;
    out[0] = out[1] = out[2] = 0.0f;
    if (p->nkeys > 0) {
        const track_key *k = p->keys;
        int last = p->nkeys - 1;
        if (!(t > k[0].time)) { /* NaN lands here too */
            src = k[0].value;
        } else if (t >= k[last].time) {
            src = k[last].value;
        } else {
            int lo = 0, hi = last; /* k[lo].time <= t < k[hi].time */
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (k[mid].time <= t)
                    lo = mid;
                else
                    hi = mid;
            }
            float u = interp_shape(k[lo].mode, (t - k[lo].time) / (k[hi].time - k[lo].time));
            for (int i = 0; i < n; i++)
                out[i] = k[lo].value[i] + (k[hi].value[i] - k[lo].value[i]) * u;
            src = NULL;
        }
    }
    if (src)
        for (int i = 0; i < n; i++)
            out[i] = src[i];
    if (is_whole(p->type))
        out[0] = round_half_up(out[0]);
}

HL_FLOATCALL float param_evalf(const param *p, float t)
{
    float v[3];
    param_eval(p, t, v);
    return v[0];
}

void param_set_value(param *p, const float v[3])
{
    int n = param_components(p->type);
    for (int i = 0; i < n; i++) {
        float x = v[i];
        if (is_whole(p->type))
            x = round_half_up(x);
        if (p->min < p->max)
            x = m_clamp(x, p->min, p->max);
        p->value[i] = x;
    }
}

int param_add_key(param *p, float time, const float v[3], interp mode, int line)
{
    int n = param_components(p->type);
    int at = 0;
    while (at < p->nkeys && p->keys[at].time < time)
        at++;
    if (at == p->nkeys || p->keys[at].time != time) {
        track_key *k = realloc(p->keys, sizeof *k * (size_t)(p->nkeys + 1));
        if (!k)
            return -1;
        p->keys = k;
        memmove(k + at + 1, k + at, sizeof *k * (size_t)(p->nkeys - at));
        p->nkeys++;
    }
    track_key *k = &p->keys[at];
    memset(k, 0, sizeof *k);
    k->time = time;
    for (int i = 0; i < n; i++)
        k->value[i] = v[i];
    k->mode = mode;
    k->line = line;
    return at;
}

int params_find(const param_set *s, const char *name)
{
    for (int i = 0; i < s->count; i++)
        if (strcmp(s->items[i].name, name) == 0)
            return i;
    return -1;
}

param *params_add(param_set *s, const char *name, param_type type)
{
    size_t len = strlen(name);
    if (len == 0 || len >= PARAM_NAME_MAX || type <= PARAM_NONE || type >= PARAM_TYPE_COUNT)
        return NULL;
    if (s->count == s->cap) {
        int cap = s->cap ? s->cap * 2 : 16;
        param *items = realloc(s->items, sizeof *items * (size_t)cap);
        if (!items)
            return NULL;
        s->items = items;
        s->cap = cap;
    }
    param *p = &s->items[s->count++];
    memset(p, 0, sizeof *p);
    memcpy(p->name, name, len + 1);
    p->type = type;
    switch (type) {
    case PARAM_INT: p->min = 0.0f; p->max = 100.0f; p->step = 1.0f; break;
    case PARAM_BOOL: p->min = 0.0f; p->max = 1.0f; p->step = 1.0f; break;
    case PARAM_VEC3: p->min = -1.0f; p->max = 1.0f; p->step = 0.02f; break;
    default: p->min = 0.0f; p->max = 1.0f; p->step = 0.01f; break;
    }
    return p;
}

void params_free(param_set *s)
{
    for (int i = 0; i < s->count; i++)
        free(s->items[i].keys);
    free(s->items);
    s->items = NULL;
    s->count = s->cap = 0;
}

int params_clone(param_set *dst, const param_set *src)
{
    memset(dst, 0, sizeof *dst);
    if (src->count == 0)
        return 0;
    dst->items = malloc(sizeof *dst->items * (size_t)src->count);
    if (!dst->items)
        return -1;
    dst->cap = src->count;
    for (int i = 0; i < src->count; i++) {
        param *p = &dst->items[i];
        *p = src->items[i];
        p->keys = NULL;
        if (p->nkeys > 0) {
            p->keys = malloc(sizeof *p->keys * (size_t)p->nkeys);
            if (!p->keys) {
                dst->count = i;
                params_free(dst);
                return -1;
            }
            memcpy(p->keys, src->items[i].keys, sizeof *p->keys * (size_t)p->nkeys);
        }
        dst->count = i + 1;
    }
    return 0;
}
