/* export: freezes the project into build/release/frozen.c, proves the minified shaders
 * draw what the originals draw, builds both players through player/player.mk and
 * prints the size report. */
#include <limits.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>
#include "demo.h"
#include "diag.h"
#include "export.h"
#include "platform/fsio.h"
#include "platform/image.h"
#include "minify.h"
#include "names.h"
#include "platform/offscreen.h"
#include "pack.h"
#include "unpack.h"
#include "text/shader.h"
#include "song.h"
#include "text/params_ini.h"
#include "text/project_ini.h"
#include "text/song_text.h"
#include "text/path.h"

#define MAX_SHADERS 64
#define CHECKS_PER_SCENE 2

typedef struct ex_shader {
    char name[128];      /* as the scene passes it: "intro_bg.frag" */
    char path[PATH_MAX]; /* as program_build reads it */
    int stage;
    shader_src src;      /* expanded, prelude first */
    char *min;           /* minified, prelude stripped */
    size_t min_len;
    uint16_t index[256]; /* its pieces (frozen.h) */
    int cuts;
} ex_shader;

typedef struct ex_buf {
    unsigned char *data;
    size_t len, cap;
} ex_buf;

typedef struct exporter {
    const export_opts *o;
    char root[PATH_MAX];     /* the project as demo_open names it ("" for ".") */
    char out[PATH_MAX];
    project proj;
    param_set ps[64];        /* each scene's parameters */
    ex_buf params[64];       /* and frozen, one blob per scene */
    minify_names *names;     /* the demo-wide renames of uniforms, attributes and varyings */
    char **pnames;           /* the parameters no shader has: "#index" in the release */
    int npnames;
    struct name_list {       /* the names C code may pass to HL_NAME (c_names) */
        char **v;
        int n, oom;
    } cnames;
    uint8_t *song;
    size_t song_size;
    ex_shader sh[MAX_SHADERS];
    int nsh;
    char **piece;            /* the distinct pieces of all shaders (frozen.h) */
    int npiece;
    size_t piece_bytes;      /* their text with NULs, and 2 bytes per use */
    int only;                /* the minified read serves: -2 none, -1 every shader, i just sh[i] */
    int step, steps;
} exporter;

static void step(exporter *x, const char *fmt, const char *arg)
{
    fprintf(stderr, "[%d/%d] ", ++x->step, x->steps);
    fprintf(stderr, fmt, arg);
    fputc('\n', stderr);
}

static int put(ex_buf *b, const void *p, size_t n)
{
    if (b->len + n > b->cap) {
        size_t cap = (b->cap + n) * 2;
        unsigned char *d = realloc(b->data, cap);
        if (!d)
            return -1;
        b->data = d;
        b->cap = cap;
    }
    memcpy(b->data + b->len, p, n);
    b->len += n;
    return 0;
}

static int put_u8(ex_buf *b, int v)
{
    unsigned char c = (unsigned char)v;
    return put(b, &c, 1);
}

/* floats as short decimals where they are one (param_float_pack), else as their bytes: the
 * release evaluates exactly the values the editor parsed */
static int put_f(ex_buf *b, float f)
{
    uint8_t code[5];
    return put(b, code, param_float_pack(f, code));
}

/* The release's name for a uniform, attribute or parameter: the minifier's short name for
 * what the shaders declare, "#k" for a parameter no shader has (never a GLSL name, so it
 * binds to nothing, as in the editor), else the name itself (one a shader keeps, say in a
 * #define, or one only C uses, which no short name may equal: minify_all keeps it). */
static const char *short_name(exporter *x, const char *name)
{
    static char buf[16];
    const char *s = x->names ? minify_names_get(x->names, name) : NULL;
    if (s)
        return s;
    for (int i = 0; i < x->npnames; i++)
        if (!strcmp(x->pnames[i], name)) {
            snprintf(buf, sizeof buf, "#%d", i);
            return buf;
        }
    return name;
}

/* the layout engine/frozen.h describes */
static int freeze_params(exporter *x, ex_buf *b, const param_set *ps, const char *path)
{
    if (ps->count > 255) {
        diag_error(path, 0, "the release holds at most 255 parameters per scene (%d here)", ps->count);
        return -1;
    }
    int err = put_u8(b, ps->count);
    for (int i = 0; i < ps->count; i++) {
        const param *p = &ps->items[i];
        int n = param_components(p->type);
        if (p->nkeys > 255) {
            diag_error(path, p->track_line, "the release holds at most 255 keys per track ('%s' has %d)",
                       p->name, p->nkeys);
            return -1;
        }
        const char *name = short_name(x, p->name);
        err |= put(b, name, strlen(name) + 1);
        err |= put_u8(b, p->type);
        for (int c = 0; c < n; c++)
            err |= put_f(b, p->value[c]);
        err |= put_u8(b, p->nkeys);
        for (int k = 0; k < p->nkeys; k++) {
            err |= put_f(b, p->keys[k].time);
            for (int c = 0; c < n; c++)
                err |= put_f(b, p->keys[k].value[c]);
            err |= put_u8(b, p->keys[k].mode);
        }
    }
    return err ? -1 : 0;
}

static int read_project(exporter *x)
{
    char path[PATH_MAX + 64];
    path_join(path, sizeof path, x->root, "project.ini");
    size_t len;
    char *text = fsio_read(NULL, path, &len);
    if (!text) {
        diag_error(path, 0, "cannot read file");
        return -1;
    }
    int errors = project_parse(&x->proj, path, text, len);
    free(text);
    if (errors)
        return -1;
    if (x->proj.count > (int)(sizeof x->params / sizeof x->params[0])) {
        diag_error(path, 0, "too many scenes for the export (%d)", x->proj.count);
        return -1;
    }
    for (int i = 0; i < x->proj.count; i++) {
        char rel[128];
        snprintf(rel, sizeof rel, "scenes/%s.ini", x->proj.scenes[i].name);
        path_join(path, sizeof path, x->root, rel);
        text = fsio_read(NULL, path, &len);
        if (!text) {
            diag_error(path, 0, "cannot read file");
            return -1;
        }
        errors = params_parse_ini(&x->ps[i], path, text, len);
        free(text);
        if (errors)
            return -1;
    }
    if (x->proj.song[0]) {
        path_join(path, sizeof path, x->root, x->proj.song);
        song *s = malloc(sizeof *s);
        if (!s || song_load_file(s, path)) {
            free(s);
            return -1;
        }
        x->song_size = song_to_binary(s, NULL, 0);
        x->song = malloc(x->song_size);
        if (!x->song || song_to_binary(s, x->song, x->song_size) != x->song_size) {
            free(s);
            return -1;
        }
        free(s);
    }
    return 0;
}

/* every (stage, file) a program of the demo is built from, in first-use order */
static int add_shader(exporter *x, int stage, const char *path)
{
    char prefix[PATH_MAX + 16];
    path_join(prefix, sizeof prefix, x->root, "shaders/");
    size_t k = strlen(prefix);
    if (strncmp(path, prefix, k)) {
        diag_error(path, 0, "the export takes shaders from %s only", prefix);
        return -1;
    }
    for (int i = 0; i < x->nsh; i++) {
        if (!strcmp(x->sh[i].path, path) && x->sh[i].stage == stage)
            return 0;
        if (!strcmp(x->sh[i].path, path)) {
            diag_error(path, 0, "the export needs one stage per shader file (used as two here)");
            return -1;
        }
    }
    if (x->nsh == MAX_SHADERS || strlen(path + k) >= sizeof x->sh[0].name) {
        diag_error(path, 0, "too many shaders or too long a name for the export");
        return -1;
    }
    ex_shader *s = &x->sh[x->nsh++];
    snprintf(s->name, sizeof s->name, "%s", path + k);
    snprintf(s->path, sizeof s->path, "%s", path);
    s->stage = stage;
    return shader_expand(&s->src, path, program_prelude[stage], fsio_read, NULL);
}

static int collect_shaders(exporter *x, demo *dm)
{
    char path[PATH_MAX + 64];
    path_join(path, sizeof path, x->root, "shaders/fullscreen.vert"); /* the fade (engine/demo.c) */
    int err = add_shader(x, STAGE_VERTEX, path);
    path_join(path, sizeof path, x->root, "shaders/fade.frag");
    err |= add_shader(x, STAGE_FRAGMENT, path);
    for (int i = 0; i < demo_scene_count(dm); i++) {
        const scene_ctx *c = demo_scene(dm, i);
        for (int p = 0; p < c->nprogs; p++)
            for (int s = 0; s < STAGE_COUNT; s++)
                if (c->progs[p].path[s][0])
                    err |= add_shader(x, s, c->progs[p].path[s]);
    }
    return err ? -1 : 0;
}


/* Dead-code removal on minified text: every shader carries all of common.glsl and
 * noise.glsl, most of it unused. The top level is cut into items (a preprocessor
 * line, a declaration up to its ';', a definition up to its closing '}'); a function
 * (definition or prototype) or a uniform is kept only when main reaches it through
 * kept items. Identifiers in preprocessor lines and in other top-level items count as
 * uses. Overloads share their name, so they stay or go together. The render check
 * that follows proves the result draws the same. */
/* a top-level item of a minified shader; func: one that may go (a function, a uniform) */
typedef struct glsl_item { size_t a, b; char name[64]; int func, keep; } glsl_item;

static int ident_start(int c) { return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
static int ident_char(int c) { return ident_start(c) || (c >= '0' && c <= '9'); }

/* calls fn for each identifier in text[a, b) */
static void each_ident(const char *t, size_t a, size_t b, void (*fn)(void *, const char *, size_t), void *u)
{
    for (size_t i = a; i < b;) {
        if (ident_start((unsigned char)t[i]) && (i == a || !ident_char((unsigned char)t[i - 1]))) {
            size_t j = i;
            while (j < b && ident_char((unsigned char)t[j]))
                j++;
            fn(u, t + i, j - i);
            i = j;
        } else {
            i++;
        }
    }
}

typedef struct glsl_mark { glsl_item *it; int n; int changed; } glsl_mark;

static void mark_name(void *user, const char *id, size_t len)
{
    glsl_mark *m = user;
    for (int i = 0; i < m->n; i++)
        if (m->it[i].func && !m->it[i].keep && strlen(m->it[i].name) == len && !strncmp(m->it[i].name, id, len)) {
            m->it[i].keep = 1;
            m->changed = 1;
        }
}

static size_t strip_unused(char *t, size_t len)
{
    glsl_item it[512];
    int n = 0;
    size_t i = 0;
    while (i < len && n < 512) {
        while (i < len && (t[i] == '\n' || t[i] == ' '))
            i++;
        if (i >= len)
            break;
        glsl_item *g = &it[n++];
        memset(g, 0, sizeof *g);
        g->a = i;
        if (t[i] == '#') { /* a preprocessor line */
            while (i < len && t[i] != '\n')
                i++;
            g->b = i;
            g->keep = 1;
            continue;
        }
        int depth = 0, paren = 0;
        size_t open = 0, first_paren = 0;
        for (; i < len; i++) {
            char c = t[i];
            if (c == '(' && !paren++ && !depth && !first_paren)
                first_paren = i;
            else if (c == ')')
                paren--;
            else if (c == '{' && !depth++ && !open)
                open = i;
            else if (c == '}' && --depth == 0) {
                i++;
                if (i < len && t[i] == ';')
                    i++;
                break;
            } else if (c == ';' && !depth && !paren) {
                i++;
                break;
            }
        }
        g->b = i;
        /* a function: NAME ( right before the first '(' at the top, no '=' before it */
        if (first_paren && (!open || first_paren < open) && !memchr(t + g->a, '=', first_paren - g->a)) {
            size_t e = first_paren;
            while (e > g->a && t[e - 1] == ' ')
                e--;
            size_t s0 = e;
            while (s0 > g->a && ident_char((unsigned char)t[s0 - 1]))
                s0--;
            if (e > s0 && e - s0 < sizeof g->name && !(e - s0 == 6 && !strncmp(t + s0, "layout", 6))) {
                memcpy(g->name, t + s0, e - s0);
                g->func = 1;
                g->keep = !strcmp(g->name, "main");
            }
        }
        /* a uniform with one name (`uniform T NAME;` or `NAME[N];`) goes where nothing uses it */
        if (!g->func && g->b - g->a > 8 && !strncmp(t + g->a, "uniform ", 8) && t[g->b - 1] == ';' &&
            !memchr(t + g->a, '{', g->b - g->a) && !memchr(t + g->a, ',', g->b - g->a) &&
            !memchr(t + g->a, '=', g->b - g->a)) {
            size_t e = g->b - 1;
            if (t[e - 1] == ']')
                while (e > g->a && t[e - 1] != '[')
                    e--;
            e -= e > g->a && t[e - 1] == '[';
            size_t s0 = e;
            while (s0 > g->a && ident_char((unsigned char)t[s0 - 1]))
                s0--;
            if (e > s0 && e - s0 < sizeof g->name) {
                memcpy(g->name, t + s0, e - s0);
                g->func = 1;
            }
        }
        if (!g->func)
            g->keep = 1;
    }
    if (i < len) /* too many items to reason about: keep everything */
        return len;
    glsl_mark m = { it, n, 1 };
    int *seen = calloc((size_t)n, sizeof *seen);
    if (!seen)
        return len;
    while (m.changed) {
        m.changed = 0;
        for (int k = 0; k < n; k++)
            if (it[k].keep && !seen[k]) {
                seen[k] = 1;
                each_ident(t, it[k].a, it[k].b, mark_name, &m);
            }
    }
    free(seen);
    size_t w = 0;
    for (int k = 0; k < n; k++) {
        if (!it[k].keep)
            continue;
        memmove(t + w, t + it[k].a, it[k].b - it[k].a);
        w += it[k].b - it[k].a;
        if (t[it[k].a] == '#' || (w && t[w - 1] != '\n' && k + 1 < n && t[it[k + 1].a] == '#'))
            t[w++] = '\n';
    }
    t[w] = '\0';
    return w;
}

static const minify_stage minify_stage_of[STAGE_COUNT] = { MINIFY_STAGE_VERTEX, MINIFY_STAGE_GEOMETRY,
                                                           MINIFY_STAGE_FRAGMENT };

typedef struct name_list name_list;

static void list_add(name_list *l, const char *name, size_t len)
{
    for (int i = 0; i < l->n; i++)
        if (strlen(l->v[i]) == len && !strncmp(l->v[i], name, len))
            return;
    char **v = realloc(l->v, sizeof *v * (size_t)(l->n + 1));
    if (!v || !(v[l->n] = strndup(name, len))) {
        l->v = v ? v : l->v;
        l->oom = 1;
        return;
    }
    l->v = v;
    l->n++;
}

/* the names C code passes to HL_NAME in the player's sources under dir */
static void scan_hl_names(exporter *x, const char *dir, name_list *l)
{
    char base[PATH_MAX + 16], path[PATH_MAX + 300];
    snprintf(base, sizeof base, "%s/%s", x->o->src_root, dir);
    DIR *d = opendir(base);
    for (struct dirent *de; d && (de = readdir(d));) {
        size_t n = strlen(de->d_name), len;
        if (n < 3 || de->d_name[n - 2] != '.' || (de->d_name[n - 1] != 'c' && de->d_name[n - 1] != 'h'))
            continue;
        snprintf(path, sizeof path, "%s/%s", base, de->d_name);
        char *t = fsio_read(NULL, path, &len);
        for (char *c = t; c && (c = strstr(c, "HL_NAME(")); c++) {
            c += 8;
            size_t k = 0;
            while (ident_char((unsigned char)c[k]))
                k++;
            if (k && c[k] == ')' && ident_start((unsigned char)c[0]))
                list_add(l, c, k);
        }
        free(t);
    }
    if (d)
        closedir(d);
}

/* every name the player's C code may pass to HL_NAME: the standard uniforms and attributes,
 * the parameters, and what the sources of engine/, scenes/ and player/ name */
static void c_names(exporter *x, name_list *l)
{
    static const char *const std[] = {
#define HL_STR(s) #s,
#define HL_U_STR(e, s) #s,
        HL_STD_UNIFORMS(HL_U_STR) HL_ATTRIBUTES(HL_STR)
#undef HL_U_STR
#undef HL_STR
    };
    for (size_t i = 0; i < sizeof std / sizeof std[0]; i++)
        list_add(l, std[i], strlen(std[i]));
    for (int i = 0; i < x->proj.count; i++)
        for (int k = 0; k < x->ps[i].count; k++)
            list_add(l, x->ps[i].items[k].name, strlen(x->ps[i].items[k].name));
    scan_hl_names(x, "engine", l);
    scan_hl_names(x, "scenes", l);
    scan_hl_names(x, "player", l);
}

static int is_param(const exporter *x, const char *name)
{
    for (int i = 0; i < x->proj.count; i++)
        if (params_find(&x->ps[i], name) >= 0)
            return 1;
    return 0;
}

/* Everything is renamed: locals, functions, and through one demo-wide map (x->names)
 * uniforms, attributes and varyings; the C side follows through frozen_names.h (engine/names.h). */
static int minify_all(exporter *x, size_t *before, size_t *after)
{
    minify_names *map = x->names = minify_names_new();
    int err = !map;
    for (int i = 0; i < x->nsh && !err; i++)
        err = minify_names_scan(map, x->sh[i].src.text, x->sh[i].src.len, minify_stage_of[x->sh[i].stage],
                                MINIFY_ALL, x->sh[i].path) != 0;
    /* what C names and no shader has: a parameter of no uniform gets "#k" (pnames); any
     * other such name stays itself, and no shader's name may become it */
    if (!err) {
        c_names(x, &x->cnames);
        err = x->cnames.oom;
        for (int i = 0; i < x->cnames.n && !err; i++) {
            const char *n = x->cnames.v[i];
            if (minify_names_known(map, n))
                continue;
            if (is_param(x, n)) {
                char **p = realloc(x->pnames, sizeof *p * (size_t)(x->npnames + 1));
                err = !p || !(p[x->npnames] = strdup(n));
                if (p)
                    x->pnames = p, x->npnames += !err;
            } else {
                minify_names_keep(map, n);
            }
        }
    }
    if (!err)
        minify_names_assign(map);
    *before = *after = 0;
    for (int i = 0; i < x->nsh && !err; i++) {
        ex_shader *s = &x->sh[i];
        minify_opts mo = { .rename_locals = 1, .rename_functions = 1, .rename_uniforms = 1, .rename_varyings = 1,
                           .strip_line_directives = 1, .stage = minify_stage_of[s->stage], .names = map,
                           .path = s->path };
        size_t n = 0;
        char *m = minify_glsl(s->src.text, s->src.len, &mo, &n);
        const char *pre = program_prelude[s->stage];
        size_t k = strlen(pre);
        if (!m || n < k || strncmp(m, pre, k)) {
            if (m)
                diag_error(s->path, 0, "the minified shader does not start with the stage prelude");
            free(m);
            err = 1;
            break;
        }
        memmove(m, m + k, n - k + 1);
        s->min = m;
        s->min_len = strip_unused(m, n - k);
        *before += s->src.len;
        *after += s->min_len + 1;
    }
    return err ? -1 : 0;
}

/* frozen_names.h: HLN_<name> for every name the player's C code may pass to HL_NAME (c_names)
 * and every name of the map. The file is rewritten only when it changes, so the players
 * recompile only then. */
static int write_names(exporter *x, const char *path)
{
    name_list l = { 0 };
    for (int i = 0; i < x->cnames.n; i++)
        list_add(&l, x->cnames.v[i], strlen(x->cnames.v[i]));
    const char *name, *sh;
    for (int i = 0; minify_names_entry(x->names, i, &name, &sh); i++)
        list_add(&l, name, strlen(name));
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (f) {
        fprintf(f, "/* frozen_names: generated by `hotloop export`: the release's names for HL_NAME (engine/names.h) */\n");
        for (int i = 0; i < l.n; i++)
            fprintf(f, "#define HLN_%s \"%s\"\n", l.v[i], short_name(x, l.v[i]));
    }
    for (int i = 0; i < l.n; i++)
        free(l.v[i]);
    free(l.v);
    if (!f || fclose(f) || l.oom) {
        free(text);
        return -1;
    }
    size_t old_len = 0;
    char *old = fsio_read(NULL, path, &old_len);
    int rc = 0;
    if (!old || old_len != len || memcmp(old, text, len)) {
        FILE *o = fopen(path, "w");
        rc = !o || fwrite(text, 1, len, o) != len;
        rc |= o && fclose(o);
        if (rc)
            diag_error(path, 0, "cannot write");
    }
    free(old);
    free(text);
    return rc ? -1 : 0;
}

/* parameters with the release's names, and frozen_names.h for the C side */
static int freeze_names(exporter *x)
{
    for (int i = 0; i < x->proj.count; i++) {
        char rel[128], path[PATH_MAX + 64];
        snprintf(rel, sizeof rel, "scenes/%s.ini", x->proj.scenes[i].name);
        path_join(path, sizeof path, x->root, rel);
        if (freeze_params(x, &x->params[i], &x->ps[i], path))
            return -1;
    }
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/frozen_names.h", x->out);
    return write_names(x, path);
}

/* the check's names are the release's */
static const char *map_name(void *user, const char *name) { return short_name(user, name); }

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

static void write_bytes(FILE *f, const char *name, const uint8_t *p, size_t n)
{
    fprintf(f, "static const uint8_t %s[%zu] = {", name, n ? n : 1);
    for (size_t i = 0; i < n; i++)
        fprintf(f, "%s%u,", i % 24 ? "" : "\n    ", p[i]);
    fprintf(f, "%s};\n", n ? "\n" : "0");
}

static void write_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '\n')
            fputs("\\n\"\n        \"", f);
        else if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 32 || c > 126)
            fprintf(f, "\\%03o", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

/* the piece's index, adding it when new */
static int piece_of(exporter *x, const char *text, size_t n)
{
    for (int i = 0; i < x->npiece; i++)
        if (strlen(x->piece[i]) == n && !memcmp(x->piece[i], text, n))
            return i;
    char **p = realloc(x->piece, sizeof *p * (size_t)(x->npiece + 1));
    if (!p)
        return -1;
    x->piece = p;
    if (!(p[x->npiece] = malloc(n + 1)))
        return -1;
    memcpy(p[x->npiece], text, n);
    p[x->npiece][n] = 0;
    x->piece_bytes += n + 1;
    return x->npiece++;
}

/* Cuts a shader after each top-level ';', '}' or line end (the text is their
 * concatenation, whatever the cut), at most 255 pieces. Returns the count, -1 on error. */
static int cut_pieces(exporter *x, const char *t, int *idx)
{
    int n = 0, depth = 0;
    const char *start = t;
    for (const char *c = t; *c; c++) {
        depth += (*c == '{' || *c == '(') - (*c == '}' || *c == ')');
        int cut = depth == 0 && (*c == ';' || *c == '}' || *c == '\n') && n < 254;
        if (cut || !c[1]) {
            if ((idx[n] = piece_of(x, start, (size_t)(c + 1 - start))) < 0)
                return -1;
            n++;
            start = c + 1;
        }
    }
    return n;
}

static int write_frozen(exporter *x, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        diag_error(path, 0, "cannot write");
        return -1;
    }
    fprintf(f, "/* frozen: generated by `hotloop export` from %s; do not edit, export again.\n"
               " * The layout is engine/frozen.h's. */\n#include \"frozen.h\"\n\n",
            x->root[0] ? x->root : ".");
    for (int i = 0; i < x->proj.count; i++) {
        char name[64];
        snprintf(name, sizeof name, "params_%d", i);
        fprintf(f, "/* %s */\n", x->proj.scenes[i].name);
        write_bytes(f, name, x->params[i].data, x->params[i].len);
    }
    fprintf(f, "\nstatic const frozen_scene scenes[] = {\n");
    for (int i = 0; i < x->proj.count; i++)
        fprintf(f, "    { \"%s\", %af, params_%d },\n", x->proj.scenes[i].name, (double)x->proj.scenes[i].length, i);
    fprintf(f, "};\n\n");
    int cuts[MAX_SHADERS], idx[MAX_SHADERS][256];
    for (int i = 0; i < x->nsh; i++) {
        if ((cuts[i] = cut_pieces(x, x->sh[i].min, idx[i])) < 0) {
            fclose(f);
            return -1;
        }
        x->piece_bytes += 2 * (size_t)cuts[i];
        for (int k = 0; k < cuts[i]; k++) /* as the player's image holds them, for the size report */
            x->sh[i].index[k] = (uint16_t)idx[i][k];
        x->sh[i].cuts = cuts[i];
        fprintf(f, "static const uint16_t pieces_%d[] = {", i);
        for (int k = 0; k < cuts[i]; k++)
            fprintf(f, "%s%d,", k % 20 ? "" : "\n    ", idx[i][k]);
        fprintf(f, "\n};\n");
    }
    fprintf(f, "\nstatic const char *const pieces[] = {\n");
    for (int i = 0; i < x->npiece; i++) {
        fprintf(f, "    ");
        write_string(f, x->piece[i]);
        fprintf(f, ",\n");
    }
    fprintf(f, "};\n\nstatic const frozen_shader shaders[] = {\n");
    for (int i = 0; i < x->nsh; i++)
        fprintf(f, "    { \"%s\", %d, %d, pieces_%d },\n", x->sh[i].name, x->sh[i].stage, cuts[i], i);
    fprintf(f, "};\n\n");
    write_bytes(f, "song", x->song, x->song_size);
    fprintf(f, "\nconst frozen_demo frozen = {\n    \"");
    for (const char *c = x->proj.name; *c; c++)
        if (*c >= 32 && *c < 127 && *c != '"' && *c != '\\')
            fputc(*c, f);
    fprintf(f, "\",\n    scenes, %d, %af,\n    shaders, %d, pieces,\n    %s, %zu,\n};\n", x->proj.count,
            (double)x->proj.fade, x->nsh, x->song ? "song" : "0", x->song_size);
    if (fclose(f)) {
        diag_error(path, 0, "cannot write");
        return -1;
    }
    return 0;
}

typedef struct frames {
    int w, h, n;
    float t[64 * CHECKS_PER_SCENE];
    uint8_t *px;               /* n frames of w * h * 4 */
} frames;

/* renders the check frames through read (fsio_read or read_minified) */
static int render_checks(exporter *x, offscreen *off, hl_read_fn read, frames *fr, int first, int count)
{
    demo_desc d = { .root = x->root[0] ? x->root : ".", .read = read, .read_user = x, .width = fr->w, .height = fr->h };
    demo *dm = demo_open(&d);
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

static int check_minified(exporter *x, demo *dm, offscreen *off)
{
    frames orig = { 0 }, mini = { 0 };
    orig.w = mini.w = x->o->check_size > 0 ? x->o->check_size : 320;
    orig.h = mini.h = orig.w * 9 / 16;
    for (int i = 0; i < x->proj.count; i++)
        for (int k = 0; k < CHECKS_PER_SCENE; k++)
            orig.t[orig.n++] = x->proj.scenes[i].start + x->proj.scenes[i].length * (k + 1) / (CHECKS_PER_SCENE + 1);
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
        fprintf(stderr, "hotloop: error: a minified shader does not compile or link (named above)\n");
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
        fprintf(stderr, "hotloop: error: at t = %.2f s (scene %s) the minified shaders draw %ld pixels differently "
                        "(max delta %d)\n", orig.t[i], x->proj.scenes[sc].name, d.over, d.max_delta);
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
        fprintf(stderr, "      %d frames at %dx%d: the minified shaders draw the originals' pixels\n", orig.n, orig.w,
                orig.h);
done:
    hl_name_map(NULL, NULL);
    free(orig.px);
    free(mini.px);
    return rc;
}

/* the packed cost of the first unclaimed copy of p[0..n) in the image, claiming it */
static double claim(const pack_image *im, uint8_t *taken, const float *cost, const void *p, size_t n)
{
    if (!n || n > im->size)
        return 0;
    for (size_t i = 0; i + n <= im->size; i++)
        if (!taken[i] && !memcmp(im->img + i, p, n) && !memchr(taken + i, 1, n)) {
            double bits = 0;
            for (size_t k = 0; k < n; k++)
                bits += cost[k + i];
            memset(taken + i, 1, n);
            return bits / 8;
        }
    return 0;
}

static int by_packed(const void *a, const void *b)
{
    long pa = ((const struct export_object *)a)->packed, pb = ((const struct export_object *)b)->packed;
    return (pa < pb) - (pa > pb);
}

static int by_length(const void *a, const void *b)
{
    size_t la = strlen(*(char *const *)a), lb = strlen(*(char *const *)b);
    return (la < lb) - (la > lb);
}

/* With link-time optimization most of the player comes out of one object of the compiler's
 * (/tmp/cc....ltrans0.ltrans.o). Its sections are named for their functions (-ffunction-sections;
 * some variables get named sections too), and each object compiled for the link names its own in
 * its section table (-ffat-lto-objects keeps them there): a section of the link goes to the
 * object that has its name. Static names that several objects have come out numbered in the
 * order of the link (each scene's draw: draw.lto_priv.0 is the first scene's, ...). */
typedef struct sec_owner {
    char name[64]; /* "build_geometry" of ".text$build_geometry.part.0" */
    int obj;       /* index into export_sizes.obj */
} sec_owner;

/* the name in a section's name, and its .lto_priv number (0 if none) */
static int sec_key(const char *sec, char *key, size_t cap)
{
    const char *d = strchr(sec, '$'), *priv;
    snprintf(key, cap, "%.*s", d ? (int)strcspn(d + 1, ".") : 0, d ? d + 1 : "");
    return d && (priv = strstr(d, ".lto_priv.")) ? atoi(priv + 10) : 0;
}

static int obj_index(export_sizes *s, const char *name)
{
    int i = 0;
    while (i < s->nobj && strcmp(s->obj[i].name, name))
        i++;
    if (i == s->nobj) {
        if (s->nobj == (int)(sizeof s->obj / sizeof s->obj[0]))
            return -1;
        snprintf(s->obj[s->nobj++].name, sizeof s->obj[0].name, "%s", name);
    }
    return i;
}

/* the names of a COFF object's sections, once each, into own[n..cap) for object index obj */
static int coff_sections(const char *path, int obj, sec_owner *own, int n, int cap)
{
    size_t len = 0;
    uint8_t *f = (uint8_t *)fsio_read(NULL, path, &len);
    uint32_t nsec = f && len >= 20 ? pack_le(f + 2, 2) : 0; /* the COFF header, then the section table */
    uint32_t strtab = nsec ? pack_le(f + 8, 4) + 18 * pack_le(f + 12, 4) : 0; /* after the symbols */
    for (uint32_t i = 0, first = (uint32_t)n; i < nsec; i++) {
        size_t h = 20 + pack_le(f + 16, 2) + 40 * (size_t)i;
        char name[256] = "", key[64];
        if (h + 40 > len)
            break;
        if (f[h] == '/') { /* "/123": a long name at that offset in the string table */
            char digits[8];
            snprintf(digits, sizeof digits, "%.7s", (const char *)f + h + 1);
            size_t at = strtab + (size_t)strtoul(digits, NULL, 10);
            if (at < len)
                snprintf(name, sizeof name, "%.*s", (int)strnlen((const char *)f + at, len - at), f + at);
        } else
            snprintf(name, sizeof name, "%.8s", (const char *)f + h);
        sec_key(name, key, sizeof key);
        uint32_t k = first;
        while (k < (uint32_t)n && strcmp(own[k].name, key))
            k++;
        if (key[0] && k == (uint32_t)n && n < cap) {
            snprintf(own[n].name, sizeof own[n].name, "%s", key);
            own[n++].obj = obj;
        }
    }
    free(f);
    return n;
}

/* the link map's input sections (demo.raw.map), by object: bytes and their packed cost */
static void by_object(exporter *x, const pack_image *im, const float *cost, export_sizes *s)
{
    char path[PATH_MAX + 16], line[PATH_MAX + 128], sec[256] = "";
    enum { OWNERS = 4096 };
    sec_owner *own = malloc(OWNERS * sizeof *own);
    int nown = 0;
    snprintf(path, sizeof path, "%s/demo.raw.map", x->out);
    FILE *f = fopen(path, "r");
    while (f && fgets(line, sizeof line, f)) {
        char a[256], file[PATH_MAX];
        unsigned long long addr, size;
        int k; /* fields read from the line */
        const char *o;
        /* the objects compiled for the link (listed before the sections): their sections' names */
        if (sscanf(line, "LOAD %4095s", file) == 1) {
            if (own && (o = strstr(file, "/obj/win32/"))) {
                char obj[PATH_MAX + 16];
                snprintf(obj, sizeof obj, "%s%s", x->out, o);
                snprintf(a, sizeof a, "%.*s", (int)(strlen(o + 11) - 2), o + 11);
                int i = obj_index(s, a);
                if (i >= 0)
                    nown = coff_sections(obj, i, own, nown, OWNERS);
            }
            continue;
        }
        if (sec[0] && sscanf(line, " 0x%llx 0x%llx %4095s", &addr, &size, file) == 3) /* the rest of a long one */
            snprintf(a, sizeof a, "%s", sec);
        else if ((k = sscanf(line, " %255s 0x%llx 0x%llx %4095s", a, &addr, &size, file)) == 1 && a[0] == '.') {
            snprintf(sec, sizeof sec, "%s", a); /* a long name: the rest is on the next line */
            continue;
        } else if (k != 4) {
            sec[0] = 0;
            continue;
        }
        sec[0] = 0;
        if ((strncmp(a, ".text", 5) && strncmp(a, ".rdata", 6) && strncmp(a, ".data", 5)) || !size ||
            addr < im->base + im->first || addr + size > im->base + im->first + im->size)
            continue;
        /* build/release/obj/win32/engine/synth.o -> engine/synth; libgcc.a(...) -> libgcc; the
         * link-time optimizer's object by section name, else "shared constants" (its pool of
         * float and string constants, and the rare function no object names) */
        char name[48], key[64];
        const char *lib = strrchr(file, '/');
        int i = -1;
        o = strstr(file, "/obj/win32/");
        if (strstr(file, ".ltrans")) {
            int nth = sec_key(a, key, sizeof key);
            for (int j = 0; key[0] && i < 0 && j < nown; j++)
                if (!strcmp(own[j].name, key) && nth-- == 0)
                    i = own[j].obj;
            snprintf(name, sizeof name, "%s", i >= 0 ? s->obj[i].name : "shared constants");
        } else if (o)
            snprintf(name, sizeof name, "%.*s", (int)(strlen(o + 11) - 2), o + 11);
        else if (strstr(file, "frozen."))
            snprintf(name, sizeof name, "frozen data");
        else
            snprintf(name, sizeof name, "%.*s", (int)strcspn(lib ? lib + 1 : file, ".("), lib ? lib + 1 : file);
        if ((i = obj_index(s, name)) < 0)
            continue;
        double bits = 0;
        for (size_t b = (size_t)(addr - im->base - im->first); b < (size_t)(addr + size - im->base - im->first); b++)
            bits += cost[b];
        s->obj[i].linked += (long)size;
        s->obj[i].packed += lround(bits / 8);
    }
    if (f)
        fclose(f);
    free(own);
    int n = 0; /* objects the link kept nothing of (all inlined elsewhere) */
    for (int i = 0; i < s->nobj; i++)
        if (s->obj[i].linked)
            s->obj[n++] = s->obj[i];
    s->nobj = n;
}

/* What each part of demo.raw.exe cost packed, from the costs `hotloop pack` wrote beside
 * packed.win32.c: the frozen data is found in the image by content. */
static int measure(exporter *x, export_sizes *s)
{
    char path[PATH_MAX + 32], err[160];
    size_t len = 0, n = 0;
    snprintf(path, sizeof path, "%s/demo.raw.exe", x->out);
    uint8_t *f = (uint8_t *)fsio_read(NULL, path, &len), *out = NULL, *taken = NULL;
    pack_image im = { 0 };
    float *cost = NULL;
    char **by_len = NULL;
    int rc = -1;
    if (!f || pack_load_pe(f, len, &im, err, sizeof err)) {
        diag_error(path, 0, f ? err : "cannot read the built player");
        goto done;
    }
    s->linked = (long)len;
    unpack_calls(im.img + (im.text - im.first), im.text_size, 1);
    snprintf(path, sizeof path, "%s/packed.win32.costs", x->out);
    size_t clen = 0;
    uint32_t head[2] = { 0, 0 };
    if ((out = (uint8_t *)fsio_read(NULL, path, &clen)) && clen >= sizeof head)
        memcpy(head, out, sizeof head);
    if (!out || head[0] != im.size || clen != sizeof head + UNPACK_MODELS + im.size * sizeof *cost) {
        diag_error(path, 0, "the packer's costs are missing or do not match the player");
        goto done;
    }
    n = head[1];
    if (!(cost = malloc(im.size * sizeof *cost + 1)) || !(taken = calloc(1, im.size + 1)) ||
        !(by_len = malloc(sizeof *by_len * (size_t)(x->npiece + 1))))
        goto done;
    memcpy(s->mask, out + sizeof head, UNPACK_MODELS);
    memcpy(cost, out + sizeof head + UNPACK_MODELS, im.size * sizeof *cost);
    double bits = 0;
    for (size_t i = im.text - im.first; i < im.text - im.first + im.text_size && i < im.size; i++)
        bits += cost[i];
    memset(taken + (im.text - im.first), 1, im.text_size);
    s->packed[EXPORT_CODE] = lround(bits / 8);
    s->raw[EXPORT_CODE] = im.text_size;
    /* longest pieces first, so a short one is not found inside a longer one */
    memcpy(by_len, x->piece, sizeof *by_len * (size_t)x->npiece);
    qsort(by_len, (size_t)x->npiece, sizeof *by_len, by_length);
    double sh = 0, tr = 0;
    for (int i = 0; i < x->npiece; i++)
        sh += claim(&im, taken, cost, by_len[i], strlen(by_len[i]) + 1);
    for (int i = 0; i < x->nsh; i++)
        sh += claim(&im, taken, cost, x->sh[i].index, 2 * (size_t)x->sh[i].cuts);
    for (int i = 0; i < x->proj.count; i++) {
        tr += claim(&im, taken, cost, x->params[i].data, x->params[i].len);
        s->raw[EXPORT_TRACKS] += (long)x->params[i].len;
    }
    s->packed[EXPORT_SHADERS] = lround(sh);
    s->packed[EXPORT_TRACKS] = lround(tr);
    s->packed[EXPORT_SONG] = lround(claim(&im, taken, cost, x->song, x->song_size));
    s->raw[EXPORT_SHADERS] = (long)x->piece_bytes;
    s->raw[EXPORT_SONG] = (long)x->song_size;
    s->raw[EXPORT_OTHER] = s->linked - s->raw[EXPORT_CODE] - s->raw[EXPORT_SHADERS] - s->raw[EXPORT_SONG] -
                           s->raw[EXPORT_TRACKS];
    s->packed[EXPORT_OTHER] = (long)n - s->packed[EXPORT_CODE] - s->packed[EXPORT_SHADERS] -
                              s->packed[EXPORT_SONG] - s->packed[EXPORT_TRACKS];
    s->stub = s->total - (long)n;
    by_object(x, &im, cost, s);
    qsort(s->obj, (size_t)s->nobj, sizeof s->obj[0], by_packed);
    rc = 0;
done:
    free(f), free(out), free(taken), free(cost), free(by_len), free(im.img);
    return rc;
}

static void report_line(FILE *f, const char *what, long raw, long packed, long total, const char *note)
{
    fprintf(f, "  %-18s %7ld %7ld  %5.1f%%  %s\n", what, raw, packed, total ? 100.0 * (double)packed / (double)total : 0.0,
            note);
}

static int size_report(exporter *x, size_t shaders_before)
{
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/demo.exe", x->out);
    export_sizes s = { 0 };
    struct stat st;
    if (stat(path, &st) || (s.total = (long)st.st_size, measure(x, &s))) {
        diag_error(path, 0, "cannot read the built release");
        return -1;
    }
    char note[128];
    long budget = x->o->budget > 0 ? x->o->budget : EXPORT_BUDGET;
    snprintf(path, sizeof path, "%s/size.txt", x->out);
    FILE *files[2] = { stdout, fopen(path, "w") };
    for (int k = 0; k < 2; k++) {
        FILE *f = files[k];
        if (!f)
            continue;
        fprintf(f, "demo.exe: %ld bytes (%.1f KiB) of a %g KiB budget; target %d KiB, ambition %d KiB\n", s.total,
                (double)s.total / 1024.0, (double)budget / 1024.0, EXPORT_TARGET / 1024, EXPORT_AMBITION / 1024);
        fprintf(f, "  %-18s %7s %7s  %6s\n", "part", "linked", "packed", "share");
        report_line(f, "code (.text)", s.raw[EXPORT_CODE], s.packed[EXPORT_CODE], s.total,
                    "engine, scenes, synth, player");
        snprintf(note, sizeof note, "%d stages in %d distinct pieces, from %zu bytes expanded", x->nsh, x->npiece,
                 shaders_before);
        report_line(f, "shaders", s.raw[EXPORT_SHADERS], s.packed[EXPORT_SHADERS], s.total, note);
        report_line(f, "song", s.raw[EXPORT_SONG], s.packed[EXPORT_SONG], s.total, "song_to_binary");
        report_line(f, "params and tracks", s.raw[EXPORT_TRACKS], s.packed[EXPORT_TRACKS], s.total,
                    "short names (frozen_names.h), floats as short decimals");
        report_line(f, "other", s.raw[EXPORT_OTHER], s.packed[EXPORT_OTHER], s.total,
                    "PE headers, imports, engine tables, padding");
        report_line(f, "unpacking stub", 0, s.stub, s.total, "its headers, imports, unpacker, 512-byte section padding");
        fprintf(f, "  %-18s %7ld %7ld  packed by `hotloop pack` (docs/export.md)\n", "total", s.linked, s.total);
        /* the contexts, to keep what a search found: make players PACKFLAGS='--masks ...' */
        fprintf(f, "  %-18s --masks ", "contexts");
        for (int m = 0; m < UNPACK_MODELS; m++)
            fprintf(f, "%s%#x", m ? "," : "", s.mask[m]);
        fprintf(f, "%s\n", memcmp(s.mask, pack_default_masks, UNPACK_MODELS) ? " (searched)" : " (the defaults)");
        if (s.nobj)
            fprintf(f, "code and constants by object (the link map):\n");
        for (int i = 0; i < s.nobj; i++)
            fprintf(f, "  %-18s %7ld %7ld  %5.1f%%\n", s.obj[i].name, s.obj[i].linked, s.obj[i].packed,
                    100.0 * (double)s.obj[i].packed / (double)s.total);
    }
    if (files[1])
        fclose(files[1]);
    if (s.total > budget) {
        fprintf(stderr, "%s/demo.exe: error: %ld bytes is over the %g KiB budget (%ld bytes too many; the file "
                        "stays for inspection)\n", x->out, s.total, (double)budget / 1024.0, s.total - budget);
        return -1;
    }
    if (s.total > EXPORT_TARGET)
        fprintf(stderr, "%s/demo.exe: warning: %ld bytes is over the %d KiB target\n", x->out, s.total,
                EXPORT_TARGET / 1024);
    return 0;
}

static int build_players(exporter *x)
{
    if (strchr(x->out, '\'') || strchr(x->o->src_root, '\'')) {
        fprintf(stderr, "hotloop: error: the export paths may not contain a quote\n");
        return -1;
    }
    /* the players are packed by this very program */
    char self[PATH_MAX] = "", cmd[4 * PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0 || strchr(self, '\'')) {
        fprintf(stderr, "hotloop: error: cannot find its own path to pack the players\n");
        return -1;
    }
    self[n] = 0;
    snprintf(cmd, sizeof cmd, "make -C '%s' --no-print-directory -s players RELEASE='%s' PACKER='%s' PACKFLAGS='%s' >&2",
             x->o->src_root, x->out, self, x->o->best ? "--best" : "");
    if (system(cmd) != 0) {
        fprintf(stderr, "hotloop: error: building the players failed (above)\n");
        return -1;
    }
    return 0;
}

int export_run(const export_opts *o)
{
    exporter *x = calloc(1, sizeof *x);
    if (!x)
        return 1;
    x->o = o;
    x->steps = 6;
    snprintf(x->root, sizeof x->root, "%s", strcmp(o->project, ".") ? o->project : "");
    int rc = 1;
    demo *dm = NULL;
    offscreen *off = NULL;
    char out[PATH_MAX];
    if (o->out)
        snprintf(out, sizeof out, "%s", o->out);
    else
        snprintf(out, sizeof out, "%s/build/release", o->src_root);
    /* make runs in the source tree: the output path must not depend on the current directory */
    char cwd[PATH_MAX];
    if (fsio_mkdir_p(out) || (out[0] != '/' && !getcwd(cwd, sizeof cwd))) {
        fprintf(stderr, "%s: error: cannot create directory\n", out);
        goto done;
    }
    if (out[0] == '/')
        snprintf(x->out, sizeof x->out, "%s", out);
    else
        path_join(x->out, sizeof x->out, cwd, out);

    step(x, "reading %s: project, parameters and tracks, song", o->project);
    if (read_project(x))
        goto done;
    step(x, "opening the demo to find its shaders%s", "");
    off = offscreen_create(320, 180, 0);
    demo_desc d = { .root = o->project, .read = fsio_read, .width = 320, .height = 180 };
    if (!off || !(dm = demo_open(&d)) || collect_shaders(x, dm))
        goto done;
    size_t before, after;
    step(x, "minifying the shaders%s", "");
    if (minify_all(x, &before, &after))
        goto done;
    fprintf(stderr, "      %d stages: %zu bytes expanded, %zu minified\n", x->nsh, before, after);
    if (freeze_names(x))
        goto done;
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/frozen.c", x->out);
    step(x, "writing %s", path);
    if (write_frozen(x, path))
        goto done;
    step(x, "checking the minified shaders against the originals%s", "");
    if (check_minified(x, dm, off))
        goto done;
    step(x, "building demo.exe (i686-w64-mingw32) and demo (Linux) in %s", x->out);
    if (build_players(x))
        goto done;
    rc = size_report(x, before) ? 1 : 0;
done:
    demo_close(dm);
    offscreen_destroy(off);
    project_free(&x->proj);
    for (int i = 0; i < 64; i++) {
        free(x->params[i].data);
        params_free(&x->ps[i]);
    }
    for (int i = 0; i < x->npnames; i++)
        free(x->pnames[i]);
    free(x->pnames);
    for (int i = 0; i < x->cnames.n; i++)
        free(x->cnames.v[i]);
    free(x->cnames.v);
    minify_names_free(x->names);
    for (int i = 0; i < x->nsh; i++) {
        shader_src_free(&x->sh[i].src);
        free(x->sh[i].min);
    }
    for (int i = 0; i < x->npiece; i++)
        free(x->piece[i]);
    free(x->piece);
    free(x->song);
    free(x);
    return rc;
}
