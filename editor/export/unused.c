/* unused: dead-code removal on the minified shaders, the end of the minify step: the
 * functions and uniforms main does not reach go. Works on the tokens of the shared GLSL
 * lexer (editor/text/glsl.c), so it reads names as the minifier does. */
#include <stdlib.h>
#include <string.h>
#include "export_internal.h"
#include "text/glsl.h"

/* Every shader carries all of common.glsl and noise.glsl, most of it unused. The top level
 * is cut into items (a preprocessor line, a declaration up to its ';', a definition up to
 * its closing '}'); a function (definition or prototype) or a uniform is kept only when
 * main reaches it through kept items. Identifiers in preprocessor lines and in other
 * top-level items count as uses. Overloads share their name, so they stay or go together.
 * The render check that follows proves the result draws the same. */

#define MAX_ITEMS 512

/* a top-level item of a minified shader: text [a, b), tokens [first, end); func: one that
 * may go (a function, a uniform), by its name */
typedef struct glsl_item {
    size_t a, b;
    int first, end;
    char name[64];
    int func, keep, pp;
} glsl_item;

typedef struct glsl_mark { glsl_item *it; int n; int changed; } glsl_mark;

static void mark_name(glsl_mark *m, const char *id, size_t len)
{
    for (int i = 0; i < m->n; i++)
        if (m->it[i].func && !m->it[i].keep && strlen(m->it[i].name) == len && !strncmp(m->it[i].name, id, len)) {
            m->it[i].keep = 1;
            m->changed = 1;
        }
}

/* an operator token holding '=' ("=", "==", "+=", ...) */
static int has_assign(const glsl_tok *k) { return k->kind == GLSL_OP && memchr(k->s, '=', (size_t)k->len); }

/* 1 when some token of [a, b) is an operator that is op or, for op "=", holds '=' */
static int any_op(const glsl_tok *t, int a, int b, const char *op)
{
    for (int i = a; i < b; i++)
        if (!strcmp(op, "=") ? has_assign(&t[i]) : t[i].kind == GLSL_OP && glsl_tok_is(&t[i], op))
            return 1;
    return 0;
}

/* the item's name when it may go: a function's (NAME right before its first '(' at the
 * top, no '=' before it) or a uniform's with one name (`uniform T NAME;` or `NAME[N];`) */
static void item_name(glsl_item *g, const glsl_tok *t, int first_paren, int open)
{
    int k = first_paren - 1, last = g->end - 1;
    if (first_paren >= 0 && (open < 0 || first_paren < open) && !any_op(t, g->first, first_paren, "=") &&
        k >= g->first && t[k].kind == GLSL_IDENT && !glsl_tok_is(&t[k], "layout") &&
        (size_t)t[k].len < sizeof g->name) {
        memcpy(g->name, t[k].s, (size_t)t[k].len);
        g->func = 1;
        g->keep = !strcmp(g->name, "main");
        return;
    }
    if (last - g->first < 2 || !glsl_tok_is(&t[g->first], "uniform") || !glsl_tok_is(&t[last], ";") ||
        any_op(t, g->first, g->end, "{") || any_op(t, g->first, g->end, ",") || any_op(t, g->first, g->end, "="))
        return;
    k = last - 1;
    if (glsl_tok_is(&t[k], "]"))
        while (k > g->first && !glsl_tok_is(&t[k], "["))
            k--;
    k -= glsl_tok_is(&t[k], "[");
    if (k > g->first && t[k].kind == GLSL_IDENT && (size_t)t[k].len < sizeof g->name) {
        memcpy(g->name, t[k].s, (size_t)t[k].len);
        g->func = 1;
    }
}

size_t ex_strip_unused(char *t, size_t len)
{
    glsl_lexer L = { 0 };
    glsl_item *it = malloc(MAX_ITEMS * sizeof *it);
    int n = 0, i = 0;
    if (!it || glsl_lex(&L, t, len))
        i = -1; /* not text the minifier wrote: keep everything */
    const glsl_tok *k = L.t;
    while (i >= 0 && i < L.n && n < MAX_ITEMS) {
        glsl_item *g = &it[n++];
        memset(g, 0, sizeof *g);
        g->first = i;
        g->a = (size_t)(k[i].s - t);
        if (k[i].kind == GLSL_PP) { /* a preprocessor line, up to its end */
            while (i < L.n && k[i].kind != GLSL_PPEND)
                i++;
            g->b = i < L.n ? (size_t)(k[i].s - t) : len;
            if (i < L.n)
                i++;
            g->end = i;
            g->keep = g->pp = 1;
            continue;
        }
        int depth = 0, paren = 0, open = -1, first_paren = -1;
        for (; i < L.n; i++) {
            if (k[i].kind != GLSL_OP)
                continue;
            if (glsl_tok_is(&k[i], "(") && !paren++ && !depth && first_paren < 0)
                first_paren = i;
            else if (glsl_tok_is(&k[i], ")"))
                paren--;
            else if (glsl_tok_is(&k[i], "{") && !depth++ && open < 0)
                open = i;
            else if (glsl_tok_is(&k[i], "}") && --depth == 0) {
                i++;
                if (i < L.n && glsl_tok_is(&k[i], ";"))
                    i++;
                break;
            } else if (glsl_tok_is(&k[i], ";") && !depth && !paren) {
                i++;
                break;
            }
        }
        g->end = i;
        g->b = (size_t)(k[i - 1].s + k[i - 1].len - t);
        item_name(g, k, first_paren, open);
        if (!g->func)
            g->keep = 1;
    }
    int *seen = i == L.n ? calloc((size_t)n + 1, sizeof *seen) : NULL;
    if (!seen) { /* a lexing error, too many items to reason about, or no memory */
        free(L.t);
        free(it);
        return len;
    }
    glsl_mark m = { it, n, 1 };
    while (m.changed) {
        m.changed = 0;
        for (int j = 0; j < n; j++)
            if (it[j].keep && !seen[j]) {
                seen[j] = 1;
                for (int e = it[j].first; e < it[j].end; e++)
                    if (k[e].kind == GLSL_IDENT)
                        mark_name(&m, k[e].s, (size_t)k[e].len);
            }
    }
    free(seen);
    free(L.t);
    size_t w = 0;
    for (int j = 0; j < n; j++) {
        if (!it[j].keep)
            continue;
        memmove(t + w, t + it[j].a, it[j].b - it[j].a);
        w += it[j].b - it[j].a;
        if (it[j].pp || (w && t[w - 1] != '\n' && j + 1 < n && it[j + 1].pp))
            t[w++] = '\n';
    }
    t[w] = '\0';
    free(it);
    return w;
}
