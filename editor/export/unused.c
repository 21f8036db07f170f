/* unused: dead-code removal on the minified shaders, the end of the minify step: the
 * functions and uniforms main does not reach go. */
#include <stdlib.h>
#include <string.h>
#include "export_internal.h"

/* Every shader carries all of common.glsl and noise.glsl, most of it unused. The top level is cut into items (a preprocessor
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

size_t ex_strip_unused(char *t, size_t len)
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
