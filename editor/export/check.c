/* check: the export's fifth step. Renders frames of every scene with the original shaders
 * and with the minified ones under the release's names, in the editor's GL; a frame that
 * differs names the shaders that change it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "diag.h"
#include "export_internal.h"
#include "names.h"
#include "platform/fsio.h"
#include "platform/image.h"
#include "live/cscene.h"

/* the check's names are the release's */
static const char *map_name(void *user, const char *name) { return ex_short_name(user, name); }

/* the project's files, with the minified text in place of the shaders x->only selects */
static char *read_minified(void *user, const char *path, size_t *len)
{
    exporter *x = user;
    for (int i = 0; i < x->nsh; i++)
        if ((x->only == -1 || x->only == i) && !strcmp(x->sh[i].path, path)) {
            char *t = malloc(x->sh[i].min_len + 1);
            if (t) {
                memcpy(t, x->sh[i].min, x->sh[i].min_len + 1);
                *len = x->sh[i].min_len;
            }
            return t;
        }
    return fsio_read(NULL, path, len);
}

typedef struct frames {
    int w, h, n;
    float t[64 * EX_CHECKS_PER_SCENE];
    uint8_t *px;               /* n frames of w * h * 4 */
} frames;

/* renders the check frames through read (fsio_read or read_minified) */
static int render_checks(exporter *x, offscreen *off, hl_read_fn read, frames *fr, int first, int count)
{
    demo_desc d = { .root = x->root[0] ? x->root : ".", .read = read, .read_user = x, .width = fr->w, .height = fr->h };
    demo *dm = cscene_demo_open(&d);
    if (!dm)
        return -1;
    for (int i = first; i < first + count; i++) {
        offscreen_bind(off);
        demo_frame(dm, fr->t[i]);
        offscreen_read(off, fr->px + (size_t)i * (size_t)fr->w * (size_t)fr->h * 4);
    }
    demo_close(dm);
    return 0;
}

/* A frame differs when more than 0.1% of its pixels differ by more than 8 levels: the
 * minifier's literals may round a last bit differently, its renaming may not change a pixel. */
static int frames_differ(const frames *a, const frames *b, int i, image_diff *d)
{
    size_t sz = (size_t)a->w * (size_t)a->h * 4;
    *d = image_compare(a->px + (size_t)i * sz, b->px + (size_t)i * sz, a->w, a->h, 8);
    return d->over * 1000 > (long)a->w * a->h;
}

int ex_check_minified(exporter *x, demo *dm, offscreen *off)
{
    frames orig = { 0 }, mini = { 0 };
    orig.w = mini.w = x->o->check_size > 0 ? x->o->check_size : 320;
    orig.h = mini.h = orig.w * 9 / 16;
    for (int i = 0; i < x->proj.count; i++)
        for (int k = 0; k < EX_CHECKS_PER_SCENE; k++)
            orig.t[orig.n++] = x->proj.scenes[i].start + x->proj.scenes[i].length * (k + 1) / (EX_CHECKS_PER_SCENE + 1);
    mini.n = orig.n;
    memcpy(mini.t, orig.t, sizeof orig.t);
    size_t sz = (size_t)orig.w * (size_t)orig.h * 4;
    orig.px = malloc(sz * (size_t)orig.n);
    mini.px = malloc(sz * (size_t)orig.n);
    int rc = -1;
    if (!orig.px || !mini.px || offscreen_resize(off, orig.w, orig.h))
        goto done;
    x->only = -1;
    if (render_checks(x, off, fsio_read, &orig, 0, orig.n) ||
        (hl_name_map(map_name, x), render_checks(x, off, read_minified, &mini, 0, mini.n))) {
        diag_error(NULL, 0, "a minified shader does not compile or link (named above)");
        goto done;
    }
    rc = 0;
    for (int i = 0; i < orig.n; i++) {
        image_diff d;
        if (!frames_differ(&orig, &mini, i, &d))
            continue;
        rc = -1;
        float local;
        int sc = project_scene_at(&x->proj, orig.t[i], &local);
        diag_error(NULL, 0, "at t = %.2f s (scene %s) the minified shaders draw %ld pixels differently (max delta %d)",
                   orig.t[i], x->proj.scenes[sc].name, d.over, d.max_delta);
        /* one shader at a time, to name the guilty */
        const scene_ctx *c = demo_scene(dm, sc);
        for (int s = 0; s < x->nsh; s++) {
            int used = s < 2;
            for (int p = 0; p < c->nprogs && !used; p++)
                for (int st = 0; st < STAGE_COUNT; st++)
                    used |= !strcmp(c->progs[p].path[st], x->sh[s].path);
            if (!used)
                continue;
            x->only = s;
            image_diff ds;
            if (render_checks(x, off, read_minified, &mini, i, 1) == 0 && frames_differ(&orig, &mini, i, &ds))
                diag_error(x->sh[s].path, 0, "minified, it changes %ld pixels at t = %.2f s (max delta %d)", ds.over,
                           orig.t[i], ds.max_delta);
        }
    }
    if (!rc)
        diag_info("      %d frames at %dx%d: the minified shaders draw the originals' pixels", orig.n, orig.w, orig.h);
done:
    hl_name_map(NULL, NULL);
    free(orig.px);
    free(mini.px);
    return rc;
}
