/* move: a control's move turned into a parameter edit through the host. Absolute controls
 * pick the value up before they move it (soft takeover), relative ones step it by the
 * mapping's or the parameter's step, a button toggles between the range's ends. */
#include <math.h>
#include "controls_internal.h"

#define PICKUP_TOLERANCE 0.02f  /* share of the range that counts as "at the value" */

void _controls_move(controls *c, int index, int how, float u, int steps)
{
    controls_map *m = &c->maps[index];
    int si = -1, pi = -1;
    const param *p = c->host.lookup ? c->host.lookup(c->host.user, m->scene, m->param, &si, &pi) : NULL;
    if (!p || !c->host.value || !c->host.set)
        return;
    int comp = m->component < param_components(p->type) ? m->component : 0;
    float cur[3];
    c->host.value(c->host.user, si, pi, cur);
    float lo = m->has_range ? m->lo : p->min, hi = m->has_range ? m->hi : p->max, x;
    float bottom = lo < hi ? lo : hi, top = lo < hi ? hi : lo;
    if (how == MOVE_ABS || how == MOVE_JUMP) {
        x = lo + u * (hi - lo);
        if (p->type == PARAM_INT || p->type == PARAM_BOOL)
            x = floorf(x + 0.5f);
        if (!m->no_pickup && how == MOVE_ABS) {
            float tol = (top - bottom) * PICKUP_TOLERANCE;
            if (p->type == PARAM_INT || p->type == PARAM_BOOL)
                tol = tol > 0.5f ? tol : 0.5f;
            /* someone else moved the value (a slider, undo, a reload, the playhead on a track) */
            if (m->picked && !c->hold_pickup && fabsf(cur[comp] - m->applied) > tol * 0.5f)
                m->picked = 0;
            if (!m->picked) {
                int crossed = m->has_prev && (m->prev - cur[comp]) * (x - cur[comp]) <= 0;
                m->picked = crossed || fabsf(x - cur[comp]) <= tol;
            }
            m->prev = x;
            m->has_prev = 1;
            if (!m->picked)
                return;
        }
    } else if (how == MOVE_STEPS) {
        float step = m->step > 0 ? m->step : p->step > 0 ? p->step : (p->max - p->min) / 100.0f;
        if (p->type == PARAM_INT && step < 1)
            step = 1;
        x = cur[comp] + (float)steps * step * (lo <= hi ? 1.0f : -1.0f);
        x = x < bottom ? bottom : x > top ? top : x;
    } else if (how == MOVE_TOGGLE) {
        x = fabsf(cur[comp] - hi) < fabsf(cur[comp] - lo) ? lo : hi;
    } else {
        x = u;
    }
    if (x == cur[comp] && how != MOVE_SET)
        return;
    float v[3] = { cur[0], cur[1], cur[2] };
    v[comp] = x;
    c->host.set(c->host.user, si, pi, v, index);
    c->host.value(c->host.user, si, pi, cur);
    m->applied = cur[comp];
    c->edits++;
}
