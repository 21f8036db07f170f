/* minify: a GLSL 3.30 minifier for the export. On the tokens of the shared lexer
 * (editor/text/glsl.c): a light declaration pass (globals, struct and block members,
 * layout qualifiers), name-based renaming and a printer that puts spaces only where two
 * tokens would otherwise merge. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "minify.h"
#include "text/glsl.h"

/* ---- strings and a string table ---- */

typedef struct sbuf {
    char *p;
    size_t len, cap;
} sbuf;

static int sb_put(sbuf *b, const char *s, size_t n)
{
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *p = realloc(b->p, cap);
        if (!p)
            return -1;
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->len, s, n);
    b->len += n;
    b->p[b->len] = 0;
    return 0;
}

typedef struct sent {
    char *key;
    char *val;  /* short name, owned, or NULL */
    int count;
    int kind;   /* MINIFY_* mask, or a private class */
    int order;  /* insertion order */
} sent;

typedef struct stab {
    sent *e;
    size_t cap, n;
} stab;

static uint32_t str_hash(const char *s, size_t n)
{
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (uint8_t)s[i]) * 16777619u;
    return h;
}

static sent *st_find(const stab *t, const char *s, size_t n)
{
    if (!t->cap)
        return NULL;
    for (size_t i = str_hash(s, n) & (t->cap - 1);; i = (i + 1) & (t->cap - 1)) {
        sent *e = &t->e[i];
        if (!e->key)
            return NULL;
        if (strncmp(e->key, s, n) == 0 && e->key[n] == 0)
            return e;
    }
}

static sent *st_get(stab *t, const char *s, size_t n)
{
    sent *e = st_find(t, s, n);
    if (e)
        return e;
    if ((t->n + 1) * 2 > t->cap) {
        stab nt = { calloc(t->cap ? t->cap * 2 : 64, sizeof(sent)), t->cap ? t->cap * 2 : 64, 0 };
        if (!nt.e)
            return NULL;
        for (size_t i = 0; i < t->cap; i++) {
            if (!t->e[i].key)
                continue;
            size_t j = str_hash(t->e[i].key, strlen(t->e[i].key)) & (nt.cap - 1);
            while (nt.e[j].key)
                j = (j + 1) & (nt.cap - 1);
            nt.e[j] = t->e[i];
            nt.n++;
        }
        free(t->e);
        *t = nt;
    }
    size_t i = str_hash(s, n) & (t->cap - 1);
    while (t->e[i].key)
        i = (i + 1) & (t->cap - 1);
    e = &t->e[i];
    e->key = malloc(n + 1);
    if (!e->key)
        return NULL;
    memcpy(e->key, s, n);
    e->key[n] = 0;
    e->order = (int)t->n++;
    return e;
}

static void st_free(stab *t)
{
    for (size_t i = 0; i < t->cap; i++) {
        free(t->e[i].key);
        free(t->e[i].val);
    }
    free(t->e);
    memset(t, 0, sizeof *t);
}

static int st_has(const stab *t, const char *s) { return st_find(t, s, strlen(s)) != NULL; }

/* ---- numbers ---- */

/* the shortest spelling of digits d (no leading or trailing zeros, nd of them)
 * times 10^e, as a float literal */
static void float_text(const char *d, int nd, long e, char *out, size_t cap)
{
    char pos[96] = "", sci[96];
    if (nd == 0) {
        snprintf(out, cap, "0.");
        return;
    }
    if (e >= 0 && nd + e < 80) {
        if (e == 0)
            snprintf(pos, sizeof pos, "%.*s.", nd, d);
        else
            snprintf(pos, sizeof pos, "%.*s%.*s.", nd, d, (int)e, "00000000000000000000000000000000000000000"
                     "000000000000000000000000000000000000000");
    } else if (e < 0 && -e < nd) {
        snprintf(pos, sizeof pos, "%.*s.%.*s", (int)(nd + e), d, (int)-e, d + nd + e);
    } else if (e < 0 && -e - nd < 80) {
        snprintf(pos, sizeof pos, ".%.*s%.*s", (int)(-e - nd), "0000000000000000000000000000000000000000"
                 "0000000000000000000000000000000000000000", nd, d);
    }
    snprintf(sci, sizeof sci, "%.*se%ld", nd, d, e);
    const char *best = pos[0] && strlen(pos) <= strlen(sci) ? pos : sci;
    snprintf(out, cap, "%s", best);
}

/* splits a decimal float literal into significant digits and exponent, exactly */
static int float_digits(const char *s, int n, char *d, int dcap, int *nd, long *e)
{
    int k = 0, i = 0, seen = 0;
    long exp10 = 0;
    for (; i < n && (glsl_is_digit(s[i]) || s[i] == '.'); i++) {
        if (s[i] == '.') {
            seen = 1;
            continue;
        }
        if (k == 0 && s[i] == '0') {
            if (seen)
                exp10--;
            continue;
        }
        if (k >= dcap)
            return -1;
        d[k++] = s[i];
        if (seen)
            exp10--;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        int neg = 0;
        if (s[i] == '+' || s[i] == '-')
            neg = s[i++] == '-';
        long x = 0;
        for (; i < n && glsl_is_digit(s[i]); i++) {
            x = x * 10 + (s[i] - '0');
            if (x > 100000)
                return -1;
        }
        exp10 += neg ? -x : x;
    }
    while (k > 0 && d[k - 1] == '0') {
        k--;
        exp10++;
    }
    *nd = k;
    *e = exp10;
    return 0;
}

/* The shortest literal of the same type and value, written into out; 0 when the
 * text should stay. Floats: the exact decimal value respelt, or fewer digits when
 * they read back as the same double and the same float. */
static int shorten_number(const glsl_tok *t, char *out, size_t cap)
{
    const char *s = t->s;
    int n = t->len;
    char text[128];
    if (n >= (int)sizeof text)
        return 0;
    memcpy(text, s, (size_t)n);
    text[n] = 0;
    if (n >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        int u = s[n - 1] == 'u' || s[n - 1] == 'U';
        unsigned long long v = strtoull(text + 2, NULL, 16);
        if (n - 2 - u > 16 || v > 0xffffffffull)
            return 0;
        char dec[32], hex[32];
        snprintf(dec, sizeof dec, "%llu%s", v, u ? "u" : "");
        snprintf(hex, sizeof hex, "0x%llx%s", v, u ? "u" : "");
        int dec_ok = u || v <= 0x7fffffffull; /* a decimal int over 2^31-1 is out of range */
        snprintf(out, cap, "%s", dec_ok && strlen(dec) <= strlen(hex) ? dec : hex);
        return 1;
    }
    int flt = 0;
    for (int i = 0; i < n; i++)
        if (s[i] == '.' || s[i] == 'e' || s[i] == 'E')
            flt = 1;
    if (!flt) {
        int u = s[n - 1] == 'u' || s[n - 1] == 'U';
        int oct = n - u > 1 && s[0] == '0';
        for (int i = 0; i < n - u; i++)
            if (oct && s[i] > '7')
                return 0; /* a bad octal is the compiler's to report */
        if (n - u > 20)
            return 0;
        text[n - u] = 0;
        unsigned long long v = strtoull(text, NULL, oct ? 8 : 10);
        if (v > 0xffffffffull)
            return 0;
        char dec[32], hex[32];
        snprintf(dec, sizeof dec, "%llu%s", v, u ? "u" : "");
        snprintf(hex, sizeof hex, "0x%llx%s", v, u ? "u" : "");
        int dec_ok = u || v <= 0x7fffffffull;
        const char *best = dec_ok && strlen(dec) <= strlen(hex) ? dec : hex;
        if (!dec_ok && !oct && s[0] != '0')
            return 0; /* keep an out-of-range decimal as written */
        snprintf(out, cap, "%s", best);
        return 1;
    }
    if (n >= 2 && (s[n - 2] == 'l' || s[n - 2] == 'L'))
        return 0; /* double literal: not GLSL 3.30 */
    char d[96];
    int nd;
    long e;
    if (float_digits(s, n, d, (int)sizeof d, &nd, &e))
        return 0;
    float_text(d, nd, e, out, cap);
    /* fewer digits that read back the same */
    int len = (int)strlen(text);
    if (text[len - 1] == 'f' || text[len - 1] == 'F')
        text[--len] = 0;
    double v = strtod(text, NULL);
    float vf = strtof(text, NULL);
    if (v != v || v > 1e300 || (v != 0.0 && v < 1e-300))
        return 1;
    for (int p = 1; p < nd && p <= 17; p++) {
        char buf[64], d2[32], cand[128];
        snprintf(buf, sizeof buf, "%.*e", p - 1, v);
        int nd2;
        long e2;
        if (float_digits(buf, (int)strlen(buf), d2, (int)sizeof d2, &nd2, &e2))
            break;
        float_text(d2, nd2, e2, cand, sizeof cand);
        if (strtod(cand, NULL) == v && strtof(cand, NULL) == vf) {
            if (strlen(cand) < strlen(out))
                snprintf(out, cap, "%s", cand);
            break;
        }
    }
    return 1;
}

/* ---- the declaration pass ---- */

enum {
    C_NONE, C_UNIFORM, C_ATTRIB, C_VARYING, C_INOUT, C_FRAGOUT, C_MEMBER, C_BLOCK, C_FUNC, C_TYPE, C_COUNT
};

typedef struct shader {
    glsl_lexer L;  /* a token's mark: 1 when it stays as written whatever its name (after '.',
                    * inside layout(...)) */
    int *code;     /* indices of the tokens outside preprocessor lines */
    int ncode;
    stab names;    /* every identifier: kind = bit mask of 1 << C_*, count = renamable uses */
    int nfragout;
} shader;

static void mark(shader *sh, const glsl_tok *t, int cls)
{
    sent *e = st_get(&sh->names, t->s, (size_t)t->len);
    if (e)
        e->kind |= 1 << cls;
}

static const glsl_tok *ctok(const shader *sh, int i) { return i >= 0 && i < sh->ncode ? &sh->L.t[sh->code[i]] : NULL; }

static int cis(const shader *sh, int i, const char *s)
{
    const glsl_tok *t = ctok(sh, i);
    return t && glsl_tok_is(t, s);
}

/* marks the declarator names of the declaration code[a..b) (no ';'), skipping
 * layout(...), array sizes and initialisers */
static void declarators(shader *sh, int a, int b, int cls)
{
    int depth = 0, last = -1, init = 0;
    for (int i = a; i <= b; i++) {
        const glsl_tok *t = i < b ? ctok(sh, i) : NULL;
        if (t && t->kind == GLSL_OP && (glsl_tok_is(t, "(") || glsl_tok_is(t, "[") || glsl_tok_is(t, "{"))) {
            depth++;
            continue;
        }
        if (t && t->kind == GLSL_OP && (glsl_tok_is(t, ")") || glsl_tok_is(t, "]") || glsl_tok_is(t, "}"))) {
            depth--;
            continue;
        }
        if (depth > 0)
            continue;
        if (!t || glsl_tok_is(t, ",") || (glsl_tok_is(t, "=") && !init)) {
            if (last >= 0 && !init)
                mark(sh, ctok(sh, last), cls);
            last = -1;
            init = t && glsl_tok_is(t, "=");
            continue;
        }
        if (t->kind == GLSL_IDENT && !init && !t->mark && !glsl_is_word(t->s, (size_t)t->len))
            last = i;
    }
}

/* members of the struct or block whose '{' is code[open]; returns the index of its '}' */
static int members(shader *sh, int open)
{
    int i = open + 1, start = i, depth = 0;
    for (; i < sh->ncode; i++) {
        const glsl_tok *t = ctok(sh, i);
        if (t->kind != GLSL_OP)
            continue;
        if (glsl_tok_is(t, "{") || glsl_tok_is(t, "(") || glsl_tok_is(t, "["))
            depth++;
        else if (glsl_tok_is(t, ")") || glsl_tok_is(t, "]"))
            depth--;
        else if (glsl_tok_is(t, "}")) {
            if (depth == 0)
                break;
            depth--;
        } else if (glsl_tok_is(t, ";") && depth == 0) {
            declarators(sh, start, i, C_MEMBER);
            start = i + 1;
        }
    }
    return i;
}

static int qualifier_class(const shader *sh, int a, int b, minify_stage stage, int *io)
{
    int depth = 0;
    *io = 0;
    for (int i = a; i < b; i++) {
        const glsl_tok *t = ctok(sh, i);
        if (glsl_tok_is(t, "(")) depth++;
        else if (glsl_tok_is(t, ")")) depth--;
        if (depth || t->kind != GLSL_IDENT)
            continue;
        if (glsl_tok_is(t, "uniform"))
            return C_UNIFORM;
        if (glsl_tok_is(t, "attribute"))
            return C_ATTRIB;
        if (glsl_tok_is(t, "varying"))
            return C_VARYING;
        if (glsl_tok_is(t, "buffer"))
            return C_INOUT;
        int in = glsl_tok_is(t, "in"), out = glsl_tok_is(t, "out");
        if (!in && !out)
            continue;
        *io = 1;
        if (stage == MINIFY_STAGE_VERTEX)
            return in ? C_ATTRIB : C_VARYING;
        if (stage == MINIFY_STAGE_GEOMETRY)
            return C_VARYING;
        if (stage == MINIFY_STAGE_FRAGMENT)
            return in ? C_VARYING : C_FRAGOUT;
        return C_INOUT;
    }
    return C_NONE;
}

static void analyse(shader *sh, minify_stage stage)
{
    glsl_tok *T = sh->L.t;
    /* positional keeps: fields after '.', names inside layout(...) */
    for (int i = 0; i < sh->ncode; i++) {
        glsl_tok *t = &T[sh->code[i]];
        if (t->kind == GLSL_IDENT && i > 0 && cis(sh, i - 1, "."))
            t->mark = 1;
        if (glsl_tok_is(t, "layout") && cis(sh, i + 1, "(")) {
            int depth = 0;
            for (int j = i + 1; j < sh->ncode; j++) {
                glsl_tok *u = &T[sh->code[j]];
                if (glsl_tok_is(u, "(")) depth++;
                else if (glsl_tok_is(u, ")") && --depth == 0)
                    break;
                if (u->kind == GLSL_IDENT)
                    u->mark = 1;
            }
        }
    }
    /* structs anywhere, functions, global declarations and blocks */
    int depth = 0, start = 0;
    for (int i = 0; i < sh->ncode; i++) {
        const glsl_tok *t = ctok(sh, i);
        if (t->kind == GLSL_IDENT && !t->mark && cis(sh, i + 1, "(") && !glsl_is_word(t->s, (size_t)t->len))
            mark(sh, t, C_FUNC);
        if (glsl_tok_is(t, "struct")) {
            int j = i + 1;
            if (ctok(sh, j) && ctok(sh, j)->kind == GLSL_IDENT) {
                mark(sh, ctok(sh, j), C_TYPE);
                j++;
            }
            if (cis(sh, j, "{")) {
                int close = members(sh, j);
                if (depth == 0)
                    start = close + 1; /* the declarators after '}' are plain globals */
                i = close;
            }
            continue;
        }
        if (t->kind != GLSL_OP)
            continue;
        if (glsl_tok_is(t, "{")) {
            int io;
            if (depth == 0 && qualifier_class(sh, start, i, stage, &io) != C_NONE) {
                /* an interface block: its name and members must match across stages */
                if (i > start && ctok(sh, i - 1)->kind == GLSL_IDENT)
                    mark(sh, ctok(sh, i - 1), C_BLOCK);
                i = members(sh, i);
                start = i + 1;
                continue;
            }
            depth++;
        } else if (glsl_tok_is(t, "}")) {
            if (depth > 0 && --depth == 0)
                start = i + 1;
        } else if (glsl_tok_is(t, ";") && depth == 0) {
            int io, cls = qualifier_class(sh, start, i, stage, &io);
            if (cls != C_NONE) {
                if (cls == C_FRAGOUT) {
                    sh->nfragout++;
                    for (int j = start; j < i; j++)
                        sh->nfragout += glsl_tok_is(ctok(sh, j), ",");
                }
                declarators(sh, start, i, cls);
            }
            start = i + 1;
        }
    }
    /* uses: every occurrence a rename would touch */
    for (int i = 0; i < sh->L.n; i++) {
        const glsl_tok *t = &T[i];
        if (t->kind != GLSL_IDENT || t->mark || glsl_is_word(t->s, (size_t)t->len))
            continue;
        sent *e = st_get(&sh->names, t->s, (size_t)t->len);
        if (!e)
            continue;
        if (t->pp)
            e->kind |= 1 << C_COUNT; /* seen by the preprocessor: never renamed */
        else
            e->count++;
    }
}

static int shader_load(shader *sh, const char *src, size_t len, minify_stage stage, const char *path)
{
    memset(sh, 0, sizeof *sh);
    if (glsl_lex(&sh->L, src, len)) {
        if (sh->L.err[0])
            diag_report(DIAG_ERROR, path ? path : "<glsl>", sh->L.err_line, sh->L.err_col, "%s", sh->L.err);
        return -1;
    }
    sh->code = malloc(((size_t)sh->L.n + 1) * sizeof *sh->code);
    if (!sh->code)
        return -1;
    for (int i = 0; i < sh->L.n; i++)
        if (!sh->L.t[i].pp)
            sh->code[sh->ncode++] = i;
    analyse(sh, stage);
    return 0;
}

static void shader_free(shader *sh)
{
    free(sh->L.t);
    free(sh->code);
    st_free(&sh->names);
}

/* a name that must stay in this shader whatever the options */
static int always_kept(const sent *e)
{
    return (e->kind & ((1 << C_COUNT) | (1 << C_MEMBER) | (1 << C_BLOCK) | (1 << C_INOUT))) ||
           strcmp(e->key, "main") == 0;
}

/* ---- the map ---- */

struct minify_names {
    stab e;       /* entries: kind = MINIFY_* mask */
    stab kept;    /* never renamed, never a short name */
    sent **order; /* after assign: entries by count */
    int nord;
    int assigned;
};

minify_names *minify_names_new(void) { return calloc(1, sizeof(minify_names)); }

void minify_names_free(minify_names *n)
{
    if (!n)
        return;
    st_free(&n->e);
    st_free(&n->kept);
    free(n->order);
    free(n);
}

void minify_names_add(minify_names *n, const char *name, int kind, int uses)
{
    if (n->assigned || glsl_is_word(name, strlen(name)))
        return;
    sent *e = st_get(&n->e, name, strlen(name));
    if (e) {
        e->kind |= kind;
        e->count += uses;
    }
}

void minify_names_keep(minify_names *n, const char *name)
{
    if (!n->assigned)
        st_get(&n->kept, name, strlen(name));
}

int minify_names_scan(minify_names *n, const char *src, size_t len, minify_stage stage, int kinds,
                      const char *path)
{
    shader sh;
    if (shader_load(&sh, src, len, stage, path)) {
        shader_free(&sh);
        return -1;
    }
    if (!kinds)
        kinds = MINIFY_ALL;
    for (size_t i = 0; i < sh.names.cap; i++) {
        const sent *e = &sh.names.e[i];
        if (!e->key)
            continue;
        if (always_kept(e))
            minify_names_keep(n, e->key);
        int k = 0;
        if (e->kind & (1 << C_UNIFORM))
            k |= MINIFY_UNIFORM;
        if (e->kind & (1 << C_ATTRIB))
            k |= MINIFY_ATTRIBUTE;
        if (e->kind & (1 << C_VARYING))
            k |= MINIFY_VARYING;
        if (k & kinds)
            minify_names_add(n, e->key, k & kinds, e->count);
    }
    shader_free(&sh);
    return 0;
}

/* the k-th short name: a..z A..Z, then two characters, ... */
static void short_name(long k, char *out)
{
    static const char first[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
    static const char rest[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_";
    long len = 1, span = 52;
    while (k >= span) {
        k -= span;
        span *= 63;
        len++;
    }
    char buf[16];
    int i = 0;
    for (long j = 1; j < len; j++) {
        buf[i++] = rest[k % 63];
        k /= 63;
    }
    buf[i++] = first[k];
    for (int j = 0; j < i; j++)
        out[j] = buf[i - 1 - j];
    out[i] = 0;
}

typedef int (*name_taken_fn)(void *user, const char *name);

static void next_free_name(long *k, char *out, name_taken_fn taken, void *user)
{
    for (;; (*k)++) {
        short_name(*k, out);
        if (!glsl_is_word(out, strlen(out)) && !taken(user, out)) {
            (*k)++;
            return;
        }
    }
}

static int by_count(const void *a, const void *b)
{
    const sent *x = *(const sent *const *)a, *y = *(const sent *const *)b;
    if (x->count != y->count)
        return x->count > y->count ? -1 : 1;
    return x->order - y->order;
}

static int map_taken(void *user, const char *name)
{
    const minify_names *n = user;
    return st_has(&n->kept, name) || st_has(&n->e, name);
}

void minify_names_assign(minify_names *n)
{
    if (n->assigned)
        return;
    n->assigned = 1;
    n->order = malloc((n->e.n + 1) * sizeof *n->order);
    if (!n->order)
        return;
    for (size_t i = 0; i < n->e.cap; i++)
        if (n->e.e[i].key)
            n->order[n->nord++] = &n->e.e[i];
    qsort(n->order, (size_t)n->nord, sizeof *n->order, by_count);
    long k = 0;
    for (int i = 0; i < n->nord; i++) {
        if (st_has(&n->kept, n->order[i]->key))
            continue;
        char nm[16];
        /* a short name never equals any long name of the map, so renaming by
         * name can never turn one entry into another */
        next_free_name(&k, nm, map_taken, n);
        n->order[i]->val = malloc(strlen(nm) + 1);
        if (n->order[i]->val)
            strcpy(n->order[i]->val, nm);
    }
}

const char *minify_names_get(const minify_names *n, const char *name)
{
    const sent *e = n ? st_find(&n->e, name, strlen(name)) : NULL;
    return e ? e->val : NULL;
}

int minify_names_known(const minify_names *n, const char *name)
{
    size_t len = strlen(name);
    return n && (st_find(&n->e, name, len) || st_find(&n->kept, name, len));
}

int minify_names_entry(const minify_names *n, int i, const char **name, const char **short_name_out)
{
    if (!n || i < 0 || i >= n->nord)
        return 0;
    *name = n->order[i]->key;
    *short_name_out = n->order[i]->val;
    return n->order[i]->kind;
}

/* ---- minify ---- */

typedef struct taken_ctx {
    const stab *names;    /* the shader's identifiers, val = new name if renamed */
    const stab *used;     /* new names given out */
} taken_ctx;

/* a local's new name must not be any name that stays in the shader or any name
 * already given out */
static int local_taken(void *user, const char *name)
{
    const taken_ctx *c = user;
    const sent *e = st_find(c->names, name, strlen(name));
    return (e && !e->val) || st_has(c->used, name);
}

/* 1 if b directly after a would lex differently */
static int need_space(const char *a, int akind, const char *b, int bkind)
{
    if (!a || !*a)
        return 0;
    char la = a[strlen(a) - 1], fb = b[0];
    if (akind == GLSL_STR || bkind == GLSL_STR || akind == GLSL_OTHER || bkind == GLSL_OTHER)
        return 1;
    if ((akind == GLSL_IDENT || akind == GLSL_NUM) && (glsl_ident_char(fb) || (akind == GLSL_NUM && fb == '.')))
        return 1;
    if (akind == GLSL_OP && la == '.' && (glsl_is_digit(fb)))
        return 1;
    if (akind == GLSL_OP && bkind == GLSL_OP) {
        if (la == '/' && (fb == '/' || fb == '*'))
            return 1;
        char buf[8];
        size_t al = strlen(a);
        size_t tail = al > 3 ? 3 : al;
        snprintf(buf, sizeof buf, "%s%s", a + al - tail, b);
        /* does an operator longer than a's tail start inside the joined text? */
        for (size_t i = 0; i < tail; i++) {
            int l = glsl_op_len(buf + i, strlen(buf + i));
            if ((size_t)l > tail - i)
                return 1;
        }
    }
    return 0;
}

char *minify_glsl(const char *src, size_t len, const minify_opts *o, size_t *out_len)
{
    static const minify_opts zero;
    if (!o)
        o = &zero;
    const char *path = o->path ? o->path : "<glsl>";
    shader sh;
    stab used = { 0 };
    sbuf out = { 0 };
    int ok = 0;
    if (shader_load(&sh, src, len, o->stage, path))
        goto done;

    /* decide every identifier's fate */
    int map_kinds = (o->rename_uniforms ? MINIFY_UNIFORM | MINIFY_ATTRIBUTE : 0) |
                    (o->rename_varyings ? MINIFY_VARYING : 0);
    int nlocal = 0;
    sent **local = malloc((sh.names.n + 1) * sizeof *local);
    if (!local)
        goto done;
    for (size_t i = 0; i < sh.names.cap; i++) {
        sent *e = &sh.names.e[i];
        if (!e->key)
            continue;
        const sent *m = o->names && o->names->assigned ? st_find(&o->names->e, e->key, strlen(e->key)) : NULL;
        if (m && m->val && (m->kind & map_kinds)) {
            if (always_kept(e)) {
                diag_report(DIAG_ERROR, path, 0, 0, "'%s' is in the rename map but cannot be renamed here "
                            "(preprocessor line, member or block name)", e->key);
                free(local);
                goto done;
            }
            e->val = malloc(strlen(m->val) + 1);
            if (!e->val) {
                free(local);
                goto done;
            }
            strcpy(e->val, m->val);
            if (!st_get(&used, m->val, strlen(m->val))) {
                free(local);
                goto done;
            }
            continue;
        }
        if (always_kept(e) || (o->names && st_has(&o->names->kept, e->key)))
            continue;
        int k = e->kind;
        if (k & ((1 << C_UNIFORM) | (1 << C_ATTRIB) | (1 << C_VARYING)))
            continue; /* interface names change only through the map */
        if ((k & (1 << C_FRAGOUT)) && sh.nfragout != 1)
            continue; /* several outputs: the names may decide their locations */
        int fn = (k & ((1 << C_FUNC) | (1 << C_TYPE))) != 0;
        if (fn ? !o->rename_functions : !o->rename_locals)
            continue;
        local[nlocal++] = e;
    }
    /* a map short name that some kept identifier here already spells */
    for (size_t i = 0; i < used.cap; i++) {
        if (!used.e[i].key)
            continue;
        const sent *e = st_find(&sh.names, used.e[i].key, strlen(used.e[i].key));
        int renamed = 0;
        for (int j = 0; e && j < nlocal; j++)
            renamed |= local[j] == e;
        if (e && !e->val && !renamed) {
            diag_report(DIAG_ERROR, path, 0, 0, "short name '%s' of the rename map is already a name here",
                        e->key);
            free(local);
            goto done;
        }
    }
    /* mark locals as renamed before choosing, so their old names are free to reuse */
    for (int i = 0; i < nlocal; i++)
        local[i]->val = calloc(1, 1);
    qsort(local, (size_t)nlocal, sizeof *local, by_count);
    long k = 0;
    taken_ctx tc = { &sh.names, &used };
    for (int i = 0; i < nlocal; i++) {
        char nm[16];
        next_free_name(&k, nm, local_taken, &tc);
        free(local[i]->val);
        local[i]->val = malloc(strlen(nm) + 1);
        if (!local[i]->val || !st_get(&used, nm, strlen(nm))) {
            free(local);
            goto done;
        }
        strcpy(local[i]->val, nm);
    }
    free(local);

    /* print */
    const char *prev = NULL;
    int prev_kind = 0, skip_line = 0, pp_index = 0, define = 0;
    char numbuf[160], last[160];
    if (sb_put(&out, "", 0))
        goto done;
    for (int i = 0; i < sh.L.n; i++) {
        const glsl_tok *t = &sh.L.t[i];
        if (t->kind == GLSL_PP) {
            pp_index = 0;
            define = 0;
            skip_line = 0;
            const glsl_tok *d = i + 1 < sh.L.n ? &sh.L.t[i + 1] : NULL;
            if (d && d->kind == GLSL_PPEND)
                skip_line = 1; /* a lone '#' does nothing */
            if (d && o->strip_line_directives && glsl_tok_is(d, "line"))
                skip_line = 1;
            if (d && glsl_tok_is(d, "define"))
                define = 1;
            if (skip_line)
                continue;
            if (out.len && out.p[out.len - 1] != '\n' && sb_put(&out, "\n", 1))
                goto done;
            if (sb_put(&out, "#", 1))
                goto done;
            prev = NULL;
            continue;
        }
        if (t->kind == GLSL_PPEND) {
            if (!skip_line && sb_put(&out, "\n", 1))
                goto done;
            skip_line = 0;
            prev = NULL;
            continue;
        }
        if (skip_line)
            continue;
        char text[160];
        const char *s = text;
        if (t->len >= (int)sizeof text) {
            /* long identifiers go out as they are */
            if (need_space(prev, prev_kind, t->s, t->kind) && sb_put(&out, " ", 1))
                goto done;
            if (sb_put(&out, t->s, (size_t)t->len))
                goto done;
            snprintf(last, sizeof last, "x");
            prev = last;
            prev_kind = t->kind;
            pp_index++;
            continue;
        }
        memcpy(text, t->s, (size_t)t->len);
        text[t->len] = 0;
        if (t->kind == GLSL_IDENT && !t->mark && !t->pp) {
            const sent *e = st_find(&sh.names, t->s, (size_t)t->len);
            if (e && e->val)
                s = e->val;
        } else if (t->kind == GLSL_NUM && (!t->pp || define) && shorten_number(t, numbuf, sizeof numbuf)) {
            s = numbuf;
        }
        int sp = need_space(prev, prev_kind, s, t->kind);
        /* "#define F(x)" is a function-like macro, "#define F (x)" is not */
        if (define && pp_index == 2 && glsl_tok_is(t, "(") && t->space)
            sp = 1;
        if (sp && sb_put(&out, " ", 1))
            goto done;
        if (sb_put(&out, s, strlen(s)))
            goto done;
        snprintf(last, sizeof last, "%s", s);
        prev = last;
        prev_kind = t->kind;
        pp_index++;
    }
    ok = 1;
done:
    shader_free(&sh);
    st_free(&used);
    if (!ok) {
        free(out.p);
        return NULL;
    }
    if (out_len)
        *out_len = out.len;
    return out.p;
}

int minify_program(const char *const *src, const size_t *len, const minify_stage *stage, int n,
                   const minify_opts *o, char **out, size_t *out_len)
{
    static const minify_opts zero;
    if (!o)
        o = &zero;
    minify_opts so = *o;
    minify_names *own = NULL;
    if (!o->names && o->rename_varyings) {
        own = minify_names_new();
        if (!own)
            return -1;
        for (int i = 0; i < n; i++) {
            if (minify_names_scan(own, src[i], len[i], stage[i], MINIFY_VARYING, o->path)) {
                minify_names_free(own);
                return -1;
            }
        }
        minify_names_assign(own);
        so.names = own;
    }
    int i;
    for (i = 0; i < n; i++) {
        so.stage = stage[i];
        out[i] = minify_glsl(src[i], len[i], &so, &out_len[i]);
        if (!out[i])
            break;
    }
    minify_names_free(own);
    if (i == n)
        return 0;
    while (i-- > 0) {
        free(out[i]);
        out[i] = NULL;
    }
    return -1;
}
