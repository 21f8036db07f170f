/* shader: #include expansion with #line mapping, and GL compiler log parsing.
 * Editor-side text processing (stdio only for snprintf); the release ships its
 * shaders already expanded and minified, so none of this is linked there. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "shader.h"

static const char prelude_name[] = "<prelude>";

/* ---- growable output: text plus one shader_loc per line ---- */

typedef struct out_text {
    char *p;
    size_t n, cap;
    shader_loc *lines;
    int count, cap_lines;
    int oom;
} out_text;

static void out_bytes(out_text *o, const char *s, size_t n)
{
    if (o->oom)
        return;
    if (o->n + n + 1 > o->cap) {
        size_t cap = o->cap ? o->cap : 4096;
        while (cap < o->n + n + 1)
            cap *= 2;
        char *p = realloc(o->p, cap);
        if (!p) {
            o->oom = 1;
            return;
        }
        o->p = p;
        o->cap = cap;
    }
    memcpy(o->p + o->n, s, n);
    o->n += n;
    o->p[o->n] = '\0';
}

static void out_line(out_text *o, const char *s, size_t n, int file, int line)
{
    if (o->oom)
        return;
    if (o->count == o->cap_lines) {
        int cap = o->cap_lines ? o->cap_lines * 2 : 256;
        shader_loc *l = realloc(o->lines, (size_t)cap * sizeof *l);
        if (!l) {
            o->oom = 1;
            return;
        }
        o->lines = l;
        o->cap_lines = cap;
    }
    out_bytes(o, s, n);
    out_bytes(o, "\n", 1);
    if (!o->oom)
        o->lines[o->count++] = (shader_loc){ file, line };
}

static void out_free(out_text *o)
{
    free(o->p);
    free(o->lines);
    memset(o, 0, sizeof *o);
}

/* ---- lines, comments, directives ---- */

typedef struct line_iter {
    const char *p, *end;
    int in_comment;
} line_iter;

/* Next line without its "\n" or "\r\n"; *code is 0 when the line starts inside a
 * block comment (a directive there is not one). */
static int line_next(line_iter *it, const char **s, size_t *n, int *code)
{
    if (it->p >= it->end)
        return 0;
    const char *nl = memchr(it->p, '\n', (size_t)(it->end - it->p));
    const char *e = nl ? nl : it->end;
    *s = it->p;
    if (e > it->p && e[-1] == '\r')
        e--;
    *n = (size_t)(e - it->p);
    *code = !it->in_comment;
    for (const char *c = *s; c < e; c++) {
        if (it->in_comment) {
            if (c[0] == '*' && c + 1 < e && c[1] == '/') {
                it->in_comment = 0;
                c++;
            }
        } else if (c[0] == '/' && c + 1 < e) {
            if (c[1] == '/')
                break;
            if (c[1] == '*') {
                it->in_comment = 1;
                c++;
            }
        }
    }
    it->p = nl ? nl + 1 : it->end;
    return 1;
}

static int is_ws(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
static int is_ident(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

static const char *skip_ws(const char *p, const char *e)
{
    while (p < e && is_ws(*p))
        p++;
    return p;
}

/* If [s, e) is "# name ..." returns the text after name, else NULL. */
static const char *directive(const char *s, const char *e, const char *name)
{
    size_t len = strlen(name);
    s = skip_ws(s, e);
    if (s >= e || *s != '#')
        return NULL;
    s = skip_ws(s + 1, e);
    if ((size_t)(e - s) < len || memcmp(s, name, len) != 0)
        return NULL;
    s += len;
    if (s < e && is_ident(*s))
        return NULL;
    return s;
}

/* `"file"` or `<file>`, then only blanks or a comment */
static int parse_include(const char *p, const char *e, const char **name, size_t *len, int *angle)
{
    p = skip_ws(p, e);
    if (p >= e || (*p != '"' && *p != '<'))
        return 0;
    char close = *p == '"' ? '"' : '>';
    *angle = *p == '<';
    const char *b = ++p;
    while (p < e && *p != close)
        p++;
    if (p >= e || p == b)
        return 0;
    *name = b;
    *len = (size_t)(p - b);
    p = skip_ws(p + 1, e);
    return p == e || (e - p >= 2 && p[0] == '/' && (p[1] == '/' || p[1] == '*'));
}

/* The words after "#version", blanks collapsed and a trailing comment cut:
 * "330 core". Used to compare and re-emit version lines. */
static void version_key(const char *p, const char *e, char *key, size_t cap)
{
    size_t n = 0;
    while ((p = skip_ws(p, e)) < e && !(p[0] == '/' && p + 1 < e && (p[1] == '/' || p[1] == '*'))) {
        if (n && n + 1 < cap)
            key[n++] = ' ';
        while (p < e && !is_ws(*p) && *p != '/' && n + 1 < cap)
            key[n++] = *p++;
        while (p < e && !is_ws(*p) && *p != '/')
            p++;
    }
    key[n] = '\0';
}

/* Whether "#line N" numbers the next line N (GLSL >= 3.30 and every ES version)
 * or the directive's own line (desktop GLSL < 3.30, and no #version, which is
 * 1.10); glslang and Mesa both behave so. */
static int line_bias(const char *key)
{
    if (!key[0])
        return 1;
    int num = atoi(key);
    const char *profile = strchr(key, ' ');
    int es = num == 100 || (profile && strcmp(profile + 1, "es") == 0);
    return !es && num < 330;
}

/* ---- paths ---- */

/* Collapses "//", "." and "dir/.." so that one file has one name. */
static char *path_normalize(const char *path, size_t len)
{
    char *out = malloc(len + 2);
    if (!out)
        return NULL;
    const char *p = path, *e = path + len;
    size_t n = 0, base = 0;
    if (p < e && *p == '/')
        out[n++] = '/', base = 1;
    while (p < e) {
        while (p < e && *p == '/')
            p++;
        const char *c = p;
        while (p < e && *p != '/')
            p++;
        size_t clen = (size_t)(p - c);
        if (clen == 0 || (clen == 1 && c[0] == '.'))
            continue;
        if (clen == 2 && c[0] == '.' && c[1] == '.') {
            size_t k = n;
            while (k > base && out[k - 1] != '/')
                k--;
            int last_up = n - k == 2 && out[k] == '.' && out[k + 1] == '.';
            if (n > base && !last_up) {
                n = k > base ? k - 1 : base;
                continue;
            }
            if (base)
                continue; /* "/.." is "/" */
        }
        if (n > base)
            out[n++] = '/';
        memcpy(out + n, c, clen);
        n += clen;
    }
    if (n == 0)
        out[n++] = '.';
    out[n] = '\0';
    return out;
}

/* dir (up to and with its last '/') of `from`, joined with name, normalised */
static char *path_resolve(const char *from, const char *name, size_t len)
{
    const char *slash = strrchr(from, '/');
    size_t dlen = name[0] == '/' || !slash ? 0 : (size_t)(slash - from) + 1;
    char *joined = malloc(dlen + len + 1);
    if (!joined)
        return NULL;
    memcpy(joined, from, dlen);
    memcpy(joined + dlen, name, len);
    joined[dlen + len] = '\0';
    char *r = path_normalize(joined, dlen + len);
    free(joined);
    return r;
}

/* ---- expansion ---- */

typedef struct expand_ctx {
    hl_read_fn read;
    void *user;
    out_text body;
    char **files;
    int file_count, file_cap;
    int stack[SHADER_INCLUDE_DEPTH_MAX + 1]; /* files being expanded, root first */
    int depth;
    int bias;
    char version[64];            /* key of the #version in effect, "" if none */
    int version_file, version_line;
    int failed, stop;
    char **missing;              /* includes looked for and not read (a reload waits on them) */
    int missing_count, missing_cap;
} expand_ctx;

/* appends path to a list of strings; its index, or -1 when out of memory */
static int list_add(char ***list, int *count, int *cap, char *path)
{
    if (*count == *cap) {
        int c = *cap ? *cap * 2 : 8;
        char **f = realloc(*list, (size_t)c * sizeof *f);
        if (!f)
            return -1;
        *list = f;
        *cap = c;
    }
    (*list)[*count] = path;
    return (*count)++;
}

static int ctx_add_file(expand_ctx *x, char *path)
{
    return list_add(&x->files, &x->file_count, &x->file_cap, path);
}

/* remembers target as looked for but not read; takes it */
static void ctx_add_missing(expand_ctx *x, char *target)
{
    for (int i = 0; i < x->missing_count; i++)
        if (strcmp(x->missing[i], target) == 0) {
            free(target);
            return;
        }
    if (list_add(&x->missing, &x->missing_count, &x->missing_cap, target) < 0)
        free(target);
}

static int ctx_find_file(const expand_ctx *x, const char *path)
{
    for (int i = 0; i < x->file_count; i++)
        if (strcmp(x->files[i], path) == 0)
            return i;
    return -1;
}

static void ctx_fatal(expand_ctx *x, const char *file, int line, const char *what)
{
    if (!x->stop)
        diag_error(file, line, "%s", what);
    x->failed = x->stop = 1;
}

/* A "#line" that makes the next line be line `line` of source string `string`. */
static void emit_directive(out_text *o, int bias, int string, int line)
{
    char buf[48];
    int n = snprintf(buf, sizeof buf, "#line %d %d", (string + 1) * SHADER_LINE_BASE + line - bias, string);
    out_line(o, buf, (size_t)n, SHADER_FILE_GENERATED, 0);
}

static void expand_file(expand_ctx *x, int f, const char *text, size_t len);

/* an #include that did not expand: the build fails, its line stays (blank) in the text, and a
 * file never read is one the build waits on (g < 0: not among the files yet) */
static void include_failed(expand_ctx *x, int f, int no, int g, char *target)
{
    x->failed = 1;
    out_line(&x->body, "", 0, f, no);
    if (g < 0)
        ctx_add_missing(x, target);
    else
        free(target);
}

static void expand_include(expand_ctx *x, int f, int no, const char *arg, const char *end)
{
    const char *from = x->files[f];
    const char *name;
    size_t nlen;
    int angle;
    if (!parse_include(arg, end, &name, &nlen, &angle)) {
        diag_error(from, no, "malformed #include: expected \"file\" or <file>");
        x->failed = 1;
        out_line(&x->body, "", 0, f, no);
        return;
    }
    char *target = path_resolve(angle ? x->files[0] : from, name, nlen);
    if (!target) {
        ctx_fatal(x, from, no, "out of memory");
        return;
    }
    int g = ctx_find_file(x, target);
    for (int i = 0; g >= 0 && i < x->depth; i++) {
        if (x->stack[i] != g)
            continue;
        char chain[768];
        size_t n = 0;
        for (int j = i; j < x->depth && n < sizeof chain; j++)
            n += (size_t)snprintf(chain + n, sizeof chain - n, "%s -> ", x->files[x->stack[j]]);
        if (n < sizeof chain)
            snprintf(chain + n, sizeof chain - n, "%s", target);
        diag_error(from, no, "#include cycle: %s", chain);
        x->failed = 1;
        out_line(&x->body, "", 0, f, no);
        free(target);
        return;
    }
    if (x->depth > SHADER_INCLUDE_DEPTH_MAX) {
        diag_error(from, no, "#include \"%s\" nested too deeply (limit %d)", target, SHADER_INCLUDE_DEPTH_MAX);
        include_failed(x, f, no, g, target);
        return;
    }
    size_t tlen = 0;
    char *t = x->read(x->user, target, &tlen);
    if (!t) {
        diag_error(from, no, "cannot open #include \"%.*s\" (no file %s)", (int)nlen, name, target);
        include_failed(x, f, no, g, target);
        return;
    }
    if (tlen == 0)
        tlen = strlen(t);
    if (g >= 0) {
        free(target);
    } else if ((g = ctx_add_file(x, target)) < 0) {
        free(target);
        free(t);
        ctx_fatal(x, from, no, "out of memory");
        return;
    }
    expand_file(x, g, t, tlen);
    free(t);
    emit_directive(&x->body, x->bias, f, no + 1);
}

/* A NUL ends the text for glShaderSource: the rest would be lost without a word. */
static void check_nul(expand_ctx *x, const char *path, const char *text, size_t len)
{
    const char *z = memchr(text, '\0', len);
    if (!z)
        return;
    int line = 1;
    const char *bol = text;
    for (const char *c = text; c < z; c++)
        if (*c == '\n')
            line++, bol = c + 1;
    diag_report(DIAG_ERROR, path, line, (int)(z - bol) + 1, "NUL byte (is this a binary file?)");
    x->failed = 1;
}

static void expand_file(expand_ctx *x, int f, const char *text, size_t len)
{
    const char *path = x->files[f];
    line_iter it = { text, text + len, 0 };
    const char *s;
    size_t n;
    int code, no = 0;
    check_nul(x, path, text, len);
    x->stack[x->depth++] = f;
    emit_directive(&x->body, x->bias, f, 1);
    while (!x->stop && line_next(&it, &s, &n, &code)) {
        const char *arg;
        if (++no >= SHADER_LINE_BASE) {
            ctx_fatal(x, path, no, "file too long for #line mapping");
            break;
        }
        if (code && (arg = directive(s, s + n, "include"))) {
            expand_include(x, f, no, arg, s + n);
        } else if (code && (arg = directive(s, s + n, "version"))) {
            char key[sizeof x->version];
            version_key(arg, s + n, key, sizeof key);
            if (!(f == x->version_file && no == x->version_line) && strcmp(key, x->version) != 0)
                diag_report(DIAG_WARNING, path, no, 0, "#version %s ignored: %s", key,
                            x->version[0] ? x->version : "only the root shader or the prelude may set it");
            out_line(&x->body, "", 0, f, no); /* moved to line 1 */
        } else {
            out_line(&x->body, s, n, f, no);
        }
        if (x->body.oom)
            ctx_fatal(x, path, no, "out of memory");
        else if (x->body.n > SHADER_TEXT_MAX)
            ctx_fatal(x, path, no, "expanded shader too large (is a file included over and over?)");
    }
    x->depth--;
}

/* first "#version" line of text that is code, 0 if none */
static int find_version(const char *text, size_t len, char *key, size_t cap)
{
    line_iter it = { text, text + len, 0 };
    const char *s, *arg;
    size_t n;
    int code, no = 0;
    while (line_next(&it, &s, &n, &code)) {
        no++;
        if (code && (arg = directive(s, s + n, "version"))) {
            version_key(arg, s + n, key, cap);
            return no;
        }
    }
    return 0;
}

static void list_free(char **list, int count)
{
    for (int i = 0; i < count; i++)
        free(list[i]);
    free(list);
}

static void ctx_free(expand_ctx *x)
{
    list_free(x->files, x->file_count);
    list_free(x->missing, x->missing_count);
    out_free(&x->body);
}

/* looked->waiting := the files x read and those it missed (copies) */
static void ctx_looked(const expand_ctx *x, shader_src *looked)
{
    list_free(looked->waiting, looked->waiting_count);
    looked->waiting = NULL;
    looked->waiting_count = 0;
    int n = x->file_count + x->missing_count, cap = 0;
    for (int i = 0; i < n; i++) {
        const char *f = i < x->file_count ? x->files[i] : x->missing[i - x->file_count];
        char *copy = malloc(strlen(f) + 1);
        if (!copy || list_add(&looked->waiting, &looked->waiting_count, &cap, strcpy(copy, f)) < 0)
            free(copy);
    }
}

static int expand(shader_src *out, shader_src *looked, const char *path, const char *prelude, hl_read_fn read,
                  void *user);

int shader_expand(shader_src *out, const char *path, const char *prelude, hl_read_fn read, void *user)
{
    return expand(out, NULL, path, prelude, read, user);
}

int shader_expand_looked(shader_src *out, shader_src *looked, const char *path, const char *prelude,
                         hl_read_fn read, void *user)
{
    return expand(out, looked, path, prelude, read, user);
}

static int expand(shader_src *out, shader_src *looked, const char *path, const char *prelude, hl_read_fn read,
                  void *user)
{
    memset(out, 0, sizeof *out);
    expand_ctx x = { .read = read, .user = user, .version_file = SHADER_FILE_GENERATED };
    out_text head = { 0 };
    const char *pre = prelude ? prelude : "";
    size_t pre_len = strlen(pre);
    char *root = path_normalize(path, strlen(path));
    if (!root || ctx_add_file(&x, root) < 0) {
        free(root);
        diag_error(path, 0, "out of memory");
        return -1;
    }
    size_t len = 0;
    char *text = read(user, root, &len);
    if (!text) {
        diag_error(path, 0, "cannot read shader");
        if (looked)
            ctx_looked(&x, looked);
        ctx_free(&x);
        return -1;
    }
    if (len == 0)
        len = strlen(text);

    if ((x.version_line = find_version(pre, pre_len, x.version, sizeof x.version)))
        x.version_file = SHADER_FILE_PRELUDE;
    else if ((x.version_line = find_version(text, len, x.version, sizeof x.version)))
        x.version_file = 0;
    x.bias = line_bias(x.version);
    expand_file(&x, 0, text, len);
    free(text);

    /* line 1 is #version, then the prelude under its own source string */
    if (x.version_line) {
        char buf[80];
        int n = snprintf(buf, sizeof buf, "#version %s", x.version);
        out_line(&head, buf, (size_t)n, x.version_file, x.version_line);
    }
    if (pre_len) {
        line_iter it = { pre, pre + pre_len, 0 };
        const char *s;
        size_t n;
        int code, no = 0;
        emit_directive(&head, x.bias, x.file_count, 1);
        while (line_next(&it, &s, &n, &code)) {
            no++;
            int is_version = x.version_file == SHADER_FILE_PRELUDE && no == x.version_line;
            out_line(&head, s, is_version ? 0 : n, SHADER_FILE_PRELUDE, no);
        }
    }
    out_bytes(&head, x.body.p ? x.body.p : "", x.body.n);
    if (!head.oom && head.count + x.body.count > head.cap_lines) {
        shader_loc *l = realloc(head.lines, (size_t)(head.count + x.body.count) * sizeof *l);
        if (l)
            head.lines = l;
        else
            head.oom = 1;
    }
    if (head.oom && !x.failed)
        ctx_fatal(&x, root, 0, "out of memory");
    if (looked)
        ctx_looked(&x, looked);
    if (x.failed) {
        out_free(&head);
        ctx_free(&x);
        return -1;
    }
    if (x.body.count)
        memcpy(head.lines + head.count, x.body.lines, (size_t)x.body.count * sizeof *head.lines);
    out->text = head.p;
    out->len = head.n;
    out->lines = head.lines;
    out->line_count = head.count + x.body.count;
    out->files = x.files;
    out->file_count = x.file_count;
    out->line_bias = x.bias;
    list_free(x.missing, x.missing_count);
    out_free(&x.body);
    return 0;
}

void shader_src_free(shader_src *s)
{
    if (!s)
        return;
    list_free(s->files, s->file_count);
    list_free(s->waiting, s->waiting_count);
    free(s->text);
    free(s->lines);
    memset(s, 0, sizeof *s);
}

int shader_src_uses(const shader_src *s, const char *path)
{
    if (!s || !path)
        return 0;
    char *p = path_normalize(path, strlen(path));
    int found = 0;
    for (int i = 0; p && i < s->file_count && !found; i++)
        found = strcmp(s->files[i], p) == 0;
    for (int i = 0; p && i < s->waiting_count && !found; i++)
        found = strcmp(s->waiting[i], p) == 0;
    free(p);
    return found;
}

static const char *loc_path(const shader_src *s, shader_loc l)
{
    if (l.file >= 0 && l.file < s->file_count)
        return s->files[l.file];
    return l.file == SHADER_FILE_PRELUDE ? prelude_name : NULL;
}

const char *shader_src_map(const shader_src *s, int string, int line, int *src_line)
{
    int dummy;
    if (!src_line)
        src_line = &dummy;
    *src_line = 0;
    if (!s || s->file_count == 0)
        return NULL;
    if (line >= SHADER_LINE_BASE) {
        /* the line names the file; Mesa's source string may be a wrong 0 */
        shader_loc l = { line / SHADER_LINE_BASE - 1, line % SHADER_LINE_BASE };
        if (l.file == s->file_count)
            l.file = SHADER_FILE_PRELUDE;
        const char *p = loc_path(s, l);
        if (p)
            *src_line = l.line;
        return p;
    }
    if (line >= 1 && line <= s->line_count) {
        /* before the first #line (the #version line), or a compiler ignoring #line */
        shader_loc l = s->lines[line - 1];
        if (l.file != SHADER_FILE_GENERATED) {
            *src_line = l.line;
            return loc_path(s, l);
        }
        return s->files[0];
    }
    if (line <= 0)
        return string > 0 && string < s->file_count ? s->files[string] : s->files[0];
    return NULL;
}

/* ---- compiler logs ---- */

static int read_int(const char **pp, const char *e, int *v)
{
    const char *p = *pp;
    int n = 0;
    if (p >= e || *p < '0' || *p > '9')
        return 0;
    while (p < e && *p >= '0' && *p <= '9') {
        if (n < 100000000)
            n = n * 10 + (*p - '0');
        p++;
    }
    *v = n;
    *pp = p;
    return 1;
}

/* "error", "warning", "ERROR", "preprocessor error", "error C0000", "fatal error"...
 * up to a ':', which *pp is left after. */
static int parse_severity(const char **pp, const char *e, diag_level *level, int *cpp)
{
    const char *p = skip_ws(*pp, e), *c = p;
    *cpp = 0;
    while (c < e && *c != ':' && (is_ident(*c) || is_ws(*c)))
        c++;
    if (c >= e || *c != ':' || c - p > 40)
        return 0;
    *level = DIAG_NONE;
    while (p < c) {
        const char *w = p;
        while (p < c && is_ident(*p))
            p++;
        size_t n = (size_t)(p - w);
        char word[16];
        for (size_t i = 0; i < n && i + 1 < sizeof word; i++)
            word[i] = (char)(w[i] >= 'A' && w[i] <= 'Z' ? w[i] - 'A' + 'a' : w[i]);
        word[n < sizeof word ? n : sizeof word - 1] = '\0';
        if (n < sizeof word) {
            if (strcmp(word, "error") == 0)
                *level = DIAG_ERROR;
            else if (strcmp(word, "warning") == 0 && *level != DIAG_ERROR)
                *level = DIAG_WARNING;
            else if ((strcmp(word, "note") == 0 || strcmp(word, "info") == 0) && *level == DIAG_NONE)
                *level = DIAG_NOTE;
            else if (strcmp(word, "preprocessor") == 0)
                *cpp = 1;
        }
        p = skip_ws(p, c);
    }
    if (*level == DIAG_NONE)
        return 0;
    *pp = c + 1;
    return 1;
}

static void set_message(shader_log_entry *en, const char *p, const char *e)
{
    p = skip_ws(p, e);
    while (e > p && is_ws(e[-1]))
        e--;
    size_t n = (size_t)(e - p);
    if (n >= sizeof en->message)
        n = sizeof en->message - 1;
    memcpy(en->message, p, n);
    en->message[n] = '\0';
}

static void parse_log_line(const char *s, const char *e, shader_log_entry *en)
{
    const char *p = skip_ws(s, e), *q = p;
    int a, b, c = 0, cpp;
    diag_level level;
    *en = (shader_log_entry){ .string = -1, .level = DIAG_NOTE };
    if (read_int(&q, e, &a)) {
        q = skip_ws(q, e);
        if (q < e && *q == ':') {
            /* Mesa: 0:12(5): error: msg */
            q = skip_ws(q + 1, e);
            if (!read_int(&q, e, &b))
                goto unknown;
            q = skip_ws(q, e);
            if (q < e && *q == '(') {
                q = skip_ws(q + 1, e);
                if (!read_int(&q, e, &c))
                    goto unknown;
                q = skip_ws(q, e);
                if (q >= e || *q != ')')
                    goto unknown;
                q = skip_ws(q + 1, e);
            }
        } else if (q < e && *q == '(') {
            /* NVIDIA: 0(12) : error C0000: msg */
            q = skip_ws(q + 1, e);
            if (!read_int(&q, e, &b))
                goto unknown;
            q = skip_ws(q, e);
            if (q >= e || *q != ')')
                goto unknown;
            q = skip_ws(q + 1, e);
        } else {
            goto unknown;
        }
        if (q >= e || *q != ':')
            goto unknown;
        q++;
        if (!parse_severity(&q, e, &level, &cpp))
            goto unknown;
        en->string = a;
        en->line = b;
        en->col = c;
        en->level = level;
        en->preprocessor = cpp;
        set_message(en, q, e);
        return;
    }
    if (parse_severity(&q, e, &level, &cpp)) {
        /* AMD, glslang: ERROR: 0:12: msg; or unlocated "error: msg" */
        const char *r = skip_ws(q, e);
        if (read_int(&r, e, &a) && (r = skip_ws(r, e)) < e && *r == ':' &&
            (r = skip_ws(r + 1, e), read_int(&r, e, &b)) && (r = skip_ws(r, e)) < e && *r == ':') {
            en->string = a;
            en->line = b;
            en->level = level;
            set_message(en, r + 1, e);
            return;
        }
        en->level = level;
        set_message(en, q, e);
        /* "ERROR: 2 compilation errors.  No code generated." repeats what came before */
        r = en->message;
        if (*r >= '0' && *r <= '9' && strstr(r, " compilation "))
            en->level = DIAG_NOTE;
        return;
    }
unknown:
    set_message(en, p, e);
}

/* Calls fn on each non-blank line of log; returns how many. */
static int log_lines(const char *log, void (*fn)(void *ctx, int i, const char *s, const char *e), void *ctx)
{
    line_iter it = { log, log ? log + strlen(log) : log, 0 };
    const char *s;
    size_t n;
    int code, count = 0;
    while (log && line_next(&it, &s, &n, &code)) {
        it.in_comment = 0; /* logs are not GLSL */
        if (skip_ws(s, s + n) == s + n)
            continue;
        fn(ctx, count++, s, s + n);
    }
    return count;
}

typedef struct parse_ctx {
    shader_log_entry *out;
    int max;
} parse_ctx;

static void parse_one(void *ctx, int i, const char *s, const char *e)
{
    parse_ctx *pc = ctx;
    if (i < pc->max)
        parse_log_line(s, e, &pc->out[i]);
}

int shader_log_parse(const char *log, shader_log_entry *out, int max)
{
    parse_ctx pc = { out, out ? max : 0 };
    return log_lines(log, parse_one, &pc);
}

typedef struct report_ctx {
    const shader_src *src;
    const char *stage;
} report_ctx;

static void report_one(void *ctx, int i, const char *s, const char *e)
{
    report_ctx *rc = ctx;
    const shader_src *src = rc->src;
    const char *root = src && src->file_count ? src->files[0] : NULL;
    const char *open = rc->stage ? " [" : "", *stage = rc->stage ? rc->stage : "", *close = rc->stage ? "]" : "";
    shader_log_entry en;
    (void)i;
    parse_log_line(s, e, &en);
    if (en.string < 0) {
        diag_report(en.level, root, 0, 0, "%s%s%s%s", en.message, open, stage, close);
        return;
    }
    int line = 0;
    /* Mesa's preprocessor (22.3) always takes "#line N" as numbering the next
     * line N, while its compiler follows the version: correct it so both agree */
    if (en.preprocessor && src && src->line_bias && en.line >= SHADER_LINE_BASE)
        en.line++;
    const char *path = shader_src_map(src, en.string, en.line, &line);
    if (!path)
        diag_report(en.level, root, 0, 0, "%s (at %d:%d)%s%s%s", en.message, en.string, en.line, open, stage, close);
    else
        diag_report(en.level, path, line, line > 0 ? en.col : 0, "%s%s%s%s", en.message, open, stage, close);
}

void shader_report_log(const shader_src *src, const char *log, const char *stage_name)
{
    report_ctx rc = { src, stage_name };
    log_lines(log, report_one, &rc);
}
