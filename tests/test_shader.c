/* test_shader: #include expansion and #line mapping (engine/shader.c) against an
 * in-memory file system, checked by replaying the output the way a GLSL compiler
 * numbers lines; and info-log parsing for the Mesa, NVIDIA and AMD/glslang formats. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text/shader.h"

/* ---- in-memory files ---- */

typedef struct memfile {
    const char *path, *text;
} memfile;

static const memfile *g_fs;
static int g_reads;

static char *mem_read(void *user, const char *path, size_t *len)
{
    const memfile *fs = user ? user : g_fs;
    g_reads++;
    for (; fs && fs->path; fs++) {
        if (strcmp(fs->path, path) == 0) {
            size_t n = strlen(fs->text);
            char *t = malloc(n + 1);
            memcpy(t, fs->text, n + 1);
            *len = n;
            return t;
        }
    }
    return NULL;
}

static const char *fs_text(const memfile *fs, const char *path)
{
    for (; fs->path; fs++)
        if (strcmp(fs->path, path) == 0)
            return fs->text;
    return NULL;
}

/* line n (1-based) of text, without newline; 0 if there is none */
static int nth_line(const char *text, int n, char *buf, size_t cap)
{
    const char *p = text;
    for (int i = 1; i < n; i++) {
        p = strchr(p, '\n');
        if (!p)
            return 0;
        p++;
    }
    if (!*p)
        return 0;
    size_t len = strcspn(p, "\n");
    if (len && p[len - 1] == '\r')
        len--;
    if (len >= cap)
        len = cap - 1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    return 1;
}

static int count_lines(const char *text)
{
    int n = 0;
    for (const char *p = text; *p; p++)
        n += *p == '\n';
    return n + (text[0] && text[strlen(text) - 1] != '\n');
}

/* ---- diag capture ---- */

typedef struct captured {
    int count;
    diag_level level[64];
    char line[64][1024];
} captured;

static captured g_cap;

static void cap_sink(void *user, diag_level level, const char *line)
{
    captured *c = user;
    if (c->count < 64) {
        c->level[c->count] = level;
        snprintf(c->line[c->count], sizeof c->line[0], "%s", line);
    }
    c->count++;
}

static int setup(void **state)
{
    (void)state;
    memset(&g_cap, 0, sizeof g_cap);
    diag_set_sink(cap_sink, &g_cap);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    diag_set_sink(NULL, NULL);
    return 0;
}

/* ---- replaying the output as a compiler would ---- */

/* From the GLSL specs and what glslang and Mesa do: after "#line N", the next line
 * is N for ES and desktop >= 330, N + 1 before that (including no #version). */
static int next_line_offset(const char *text)
{
    int v = 0;
    char es[8] = "";
    if (sscanf(text, "#version %d %7s", &v, es) < 1)
        return 1;
    if (v == 100 || strcmp(es, "es") == 0)
        return 0;
    return v < 330;
}

static int is_line_directive(const char *s, int *n, int *str)
{
    return sscanf(s, "#line %d %d", n, str) == 2;
}

/* Every output line that is not a directive, numbered the compiler's way, maps
 * back to a line with the same text in the file it came from; every source line
 * that is not an #include shows up. Returns how many lines were checked. */
static int check_mapping(const shader_src *s, const memfile *fs, const char *prelude)
{
    int off = next_line_offset(s->text);
    int string = 0, line = 1, checked = 0;
    static int seen[32][64];
    memset(seen, 0, sizeof seen);
    assert_int_equal(count_lines(s->text), s->line_count);
    assert_true(s->file_count <= 32);
    for (int i = 1; i <= s->line_count; i++) {
        char out[512], src[512];
        int n, str;
        assert_true(nth_line(s->text, i, out, sizeof out));
        if (is_line_directive(out, &n, &str)) {
            string = str;
            line = n + off;
            assert_int_equal(s->lines[i - 1].file, SHADER_FILE_GENERATED);
            continue;
        }
        int at_string = string, at_line = line++;
        if (i == 1 && strncmp(out, "#version", 8) == 0) {
            /* before any #line: source 0, line 1 */
            assert_int_equal(at_string, 0);
            assert_int_equal(at_line, 1);
        }
        int src_line = -1, src_line0 = -1;
        const char *path = shader_src_map(s, at_string, at_line, &src_line);
        /* Mesa names source 0 for semantic errors, whatever #line said */
        const char *path0 = shader_src_map(s, 0, at_line, &src_line0);
        assert_non_null(path);
        assert_ptr_equal(path, path0);
        assert_int_equal(src_line, src_line0);
        assert_true(src_line > 0);
        const char *text;
        if (strcmp(path, "<prelude>") == 0) {
            assert_int_equal(s->lines[i - 1].file, SHADER_FILE_PRELUDE);
            text = prelude;
        } else {
            int f = s->lines[i - 1].file;
            assert_true(f >= 0 && f < s->file_count);
            assert_string_equal(s->files[f], path);
            text = fs_text(fs, path);
            seen[f][src_line] = 1;
        }
        assert_int_equal(s->lines[i - 1].line, src_line);
        assert_non_null(text);
        assert_true(nth_line(text, src_line, src, sizeof src));
        if (strcmp(out, src) != 0) {
            /* the only lines that change: #version, moved to line 1 or dropped */
            assert_non_null(strstr(src, "#version"));
            if (i == 1)
                assert_int_equal(strncmp(out, "#version", 8), 0);
            else
                assert_string_equal(out, "");
        }
        checked++;
    }
    for (int f = 0; f < s->file_count; f++) {
        const char *text = fs_text(fs, s->files[f]);
        int n = count_lines(text);
        assert_true(n < 64);
        for (int l = 1; l <= n; l++) {
            char src[512];
            nth_line(text, l, src, sizeof src);
            const char *p = src + strspn(src, " \t");
            if (*p == '#')
                p += 1 + strspn(p + 1, " \t");
            if (strncmp(p, "include", 7) != 0)
                assert_true(seen[f][l]);
        }
    }
    return checked;
}

static int count_substr(const char *s, const char *sub)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, sub)); p += strlen(sub))
        n++;
    return n;
}

/* ---- expansion ---- */

static const memfile nested_fs[] = {
    { "shaders/main.frag", "#version 330 core\n"
                           "// main\n"
                           "out vec4 o;\n"
                           "#include \"lib/common.glsl\"\n"
                           "void main() {\n"
                           "    o = col();\n"
                           "}\n" },
    { "shaders/lib/common.glsl", "// common\n"
                                 "#include \"util.glsl\"\n"
                                 "vec4 col() { return vec4(u()); }\n"
                                 "  #  include   \"util2.glsl\"   // spaced\n"
                                 "float tail;\n" },
    { "shaders/lib/util.glsl", "float u() { return 1.0; }" }, /* no final newline */
    { "shaders/lib/util2.glsl", "float u2;\r\nfloat u3;\r\n" },
    { NULL, NULL },
};

static void test_nested_includes(void **state)
{
    (void)state;
    shader_src s;
    const char *prelude = "#define FRAGMENT\n#define PI 3.14159\n";
    assert_int_equal(shader_expand(&s, "shaders/main.frag", prelude, mem_read, (void *)nested_fs), 0);
    assert_int_equal(g_cap.count, 0);
    assert_int_equal(s.file_count, 4);
    assert_string_equal(s.files[0], "shaders/main.frag");
    assert_string_equal(s.files[1], "shaders/lib/common.glsl");
    assert_string_equal(s.files[2], "shaders/lib/util.glsl");
    assert_string_equal(s.files[3], "shaders/lib/util2.glsl");
    assert_int_equal(strncmp(s.text, "#version 330 core\n", 18), 0);
    assert_int_equal(count_substr(s.text, "#version"), 1);
    assert_int_equal(count_substr(s.text, "#include"), 0);
    assert_non_null(strstr(s.text, "#define FRAGMENT\n"));
    assert_null(strchr(s.text, '\r'));
    assert_int_equal(s.len, strlen(s.text));
    /* 7 + 5 + 1 + 2 source lines and the prelude's 2, less 3 includes, plus #version on line 1 */
    assert_int_equal(check_mapping(&s, nested_fs, prelude), 7 + 5 + 1 + 2 + 2 - 3 + 1);
    /* the prelude comes before the user's code */
    assert_true(strstr(s.text, "#define PI") < strstr(s.text, "// main"));
    shader_src_free(&s);
    assert_null(s.text);
}

static void test_map_without_line_directives(void **state)
{
    (void)state;
    /* a compiler that ignored #line would count output lines: the map still works */
    shader_src s;
    assert_int_equal(shader_expand(&s, "shaders/main.frag", NULL, mem_read, (void *)nested_fs), 0);
    int found = 0;
    for (int i = 1; i <= s.line_count; i++) {
        char out[256];
        nth_line(s.text, i, out, sizeof out);
        if (strcmp(out, "float u3;") == 0) {
            int l = 0;
            assert_string_equal(shader_src_map(&s, 0, i, &l), "shaders/lib/util2.glsl");
            assert_int_equal(l, 2);
            found++;
        }
    }
    assert_int_equal(found, 1);
    int l = 7;
    assert_null(shader_src_map(&s, 0, s.line_count + 1, &l));
    assert_int_equal(l, 0);
    /* a source string past the files (and no prelude) names nothing */
    assert_null(shader_src_map(&s, 9, 10 * SHADER_LINE_BASE + 3, &l));
    shader_src_free(&s);
}

static void test_relative_paths(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "demo/shaders/fx/blur.frag", "#include \"../common/noise.glsl\"\n"
                                       "#include <lib/const.glsl>\n"
                                       "#include \"./local.glsl\"\n"
                                       "void main() {}\n" },
        { "demo/shaders/common/noise.glsl", "#include \"hash.glsl\"\nfloat noise;\n" },
        { "demo/shaders/common/hash.glsl", "#include <lib/const.glsl>\nfloat hash;\n" },
        { "demo/shaders/fx/lib/const.glsl", "const float K = 1.0;\n" },
        { "demo/shaders/fx/local.glsl", "float local;\n" },
        { NULL, NULL },
    };
    shader_src s;
    assert_int_equal(shader_expand(&s, "demo/./shaders//fx/blur.frag", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(s.file_count, 5);
    assert_string_equal(s.files[0], "demo/shaders/fx/blur.frag");
    assert_string_equal(s.files[1], "demo/shaders/common/noise.glsl");
    assert_string_equal(s.files[2], "demo/shaders/common/hash.glsl");
    /* <file> is relative to the root shader, even from common/ */
    assert_string_equal(s.files[3], "demo/shaders/fx/lib/const.glsl");
    assert_string_equal(s.files[4], "demo/shaders/fx/local.glsl");
    /* included twice (no include guard): text twice, file listed once */
    assert_int_equal(count_substr(s.text, "const float K"), 2);
    check_mapping(&s, fs, NULL);

    assert_true(shader_src_uses(&s, "demo/shaders/common/hash.glsl"));
    assert_true(shader_src_uses(&s, "demo/shaders/fx/../common/./hash.glsl"));
    assert_true(shader_src_uses(&s, "demo/shaders/fx/blur.frag"));
    assert_false(shader_src_uses(&s, "demo/shaders/common/other.glsl"));
    assert_false(shader_src_uses(&s, "demo/shaders/hash.glsl"));
    assert_false(shader_src_uses(NULL, "x"));
    shader_src_free(&s);
    assert_false(shader_src_uses(&s, "demo/shaders/fx/blur.frag"));
}

static void test_version_hoisting(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "a.frag", "// banner\n"
                    "/* #version 999 in a comment */\n"
                    "  #version 150   // old\n"
                    "#include \"inc.glsl\"\n"
                    "void main() {}\n" },
        { "inc.glsl", "#version 150\nfloat x;\n" },
        { "b.frag", "#version 450 core\nvoid main() {}\n" },
        { "c.frag", "#version 330 core\r\nvoid main() {}\r\n" },
        { "nov.frag", "float y;\n" },
        { NULL, NULL },
    };
    shader_src s;
    /* no prelude #version: the user's moves to line 1, with the pre-3.30 #line rule */
    assert_int_equal(shader_expand(&s, "a.frag", "#define X 1\n", mem_read, (void *)fs), 0);
    assert_int_equal(g_cap.count, 0);
    assert_int_equal(strncmp(s.text, "#version 150\n", 13), 0);
    assert_int_equal(count_substr(s.text, "#version"), 2); /* line 1 and the comment */
    int l = 0;
    assert_string_equal(shader_src_map(&s, 0, 1, &l), "a.frag");
    assert_int_equal(l, 3);
    check_mapping(&s, fs, "#define X 1\n");
    shader_src_free(&s);

    /* the prelude's #version wins; a different one in the file is dropped with a warning */
    const char *prelude = "#version 330 core\n#define VERTEX\n";
    assert_int_equal(shader_expand(&s, "b.frag", prelude, mem_read, (void *)fs), 0);
    assert_int_equal(strncmp(s.text, "#version 330 core\n", 18), 0);
    assert_int_equal(count_substr(s.text, "#version"), 1);
    assert_int_equal(g_cap.count, 1);
    assert_int_equal(g_cap.level[0], DIAG_WARNING);
    assert_int_equal(strncmp(g_cap.line[0], "b.frag:1: warning:", 18), 0);
    assert_string_equal(shader_src_map(&s, 0, 1, &l), "<prelude>");
    assert_int_equal(l, 1);
    check_mapping(&s, fs, prelude);
    shader_src_free(&s);

    /* the same #version in both: silent */
    g_cap.count = 0;
    assert_int_equal(shader_expand(&s, "c.frag", prelude, mem_read, (void *)fs), 0);
    assert_int_equal(g_cap.count, 0);
    assert_int_equal(count_substr(s.text, "#version"), 1);
    check_mapping(&s, fs, prelude);
    shader_src_free(&s);

    /* no #version anywhere: GLSL 1.10 numbering, nothing hoisted */
    assert_int_equal(shader_expand(&s, "nov.frag", "", mem_read, (void *)fs), 0);
    assert_int_equal(strncmp(s.text, "#line ", 6), 0);
    assert_null(strstr(s.text, "#version"));
    check_mapping(&s, fs, "");
    shader_src_free(&s);
}

static void test_line_rule_follows_version(void **state)
{
    (void)state;
    /* "#line N" must be written N - 1 where the directive numbers itself */
    static const char *versions[] = { "", "#version 110\n", "#version 150 core\n", "#version 330 core\n",
                                      "#version 450\n", "#version 100\n", "#version 300 es\n" };
    for (size_t i = 0; i < sizeof versions / sizeof versions[0]; i++) {
        memfile fs[] = { { "v.frag", "#include \"x.glsl\"\nfloat b;\n" }, { "x.glsl", "float a;\n" }, { NULL, NULL } };
        shader_src s;
        assert_int_equal(shader_expand(&s, "v.frag", versions[i], mem_read, fs), 0);
        /* with a #version: line 1, and the prelude line it left blank */
        assert_int_equal(check_mapping(&s, fs, versions[i]), versions[i][0] ? 4 : 2);
        shader_src_free(&s);
    }
}

static void test_missing_include(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "sh/main.frag", "void f();\n\n#include \"nope.glsl\"\n#include \"there.glsl\"\n" },
        { "sh/there.glsl", "\n#include \"sub/gone.glsl\"\n" },
        { NULL, NULL },
    };
    shader_src s;
    int errors = diag_error_count();
    assert_int_not_equal(shader_expand(&s, "sh/main.frag", NULL, mem_read, (void *)fs), 0);
    assert_null(s.text);
    assert_null(s.files);
    assert_int_equal(s.file_count, 0);
    assert_int_equal(s.line_count, 0);
    /* both missing files are reported, each at its includer's line */
    assert_int_equal(g_cap.count, 2);
    assert_int_equal(diag_error_count(), errors + 2);
    assert_int_equal(strncmp(g_cap.line[0], "sh/main.frag:3: error: ", 23), 0);
    assert_non_null(strstr(g_cap.line[0], "nope.glsl"));
    assert_int_equal(strncmp(g_cap.line[1], "sh/there.glsl:2: error: ", 24), 0);
    assert_non_null(strstr(g_cap.line[1], "sh/sub/gone.glsl"));

    g_cap.count = 0;
    assert_int_not_equal(shader_expand(&s, "sh/absent.frag", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(g_cap.count, 1);
    assert_int_equal(strncmp(g_cap.line[0], "sh/absent.frag: error: ", 23), 0);
}

static void test_include_cycle(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "s/a.glsl", "float a;\n#include \"b.glsl\"\n" },
        { "s/b.glsl", "float b;\n\n#include \"../s/a.glsl\"\n" },
        { "s/self.glsl", "#include \"self.glsl\"\n" },
        { NULL, NULL },
    };
    shader_src s;
    g_reads = 0;
    assert_int_not_equal(shader_expand(&s, "s/a.glsl", NULL, mem_read, (void *)fs), 0);
    assert_true(g_reads <= 3);
    assert_null(s.text);
    assert_int_equal(g_cap.count, 1);
    assert_int_equal(strncmp(g_cap.line[0], "s/b.glsl:3: error: ", 19), 0);
    assert_non_null(strstr(g_cap.line[0], "s/a.glsl -> s/b.glsl -> s/a.glsl"));

    g_cap.count = 0;
    assert_int_not_equal(shader_expand(&s, "s/self.glsl", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(g_cap.count, 1);
    assert_int_equal(strncmp(g_cap.line[0], "s/self.glsl:1: error: ", 22), 0);
    assert_non_null(strstr(g_cap.line[0], "s/self.glsl -> s/self.glsl"));
}

/* what a failed expansion looked for or read: a reload retries it when one of them changes */
static void test_looked_for(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "sh/main.frag", "void f();\n\n#include \"nope.glsl\"\n#include \"there.glsl\"\n" },
        { "sh/there.glsl", "\n#include \"sub/gone.glsl\"\n#include \"../sh/nope.glsl\"\n" },
        { "s/a.glsl", "float a;\n#include \"b.glsl\"\n" },
        { "s/b.glsl", "float b;\n\n#include \"../s/a.glsl\"\n" },
        { "ok.frag", "#include \"s/b.glsl\"\n" },
        { "s/ok.glsl", "float ok;\n" },
        { NULL, NULL },
    };
    shader_src s, looked = { 0 };
    assert_int_not_equal(shader_expand_looked(&s, &looked, "sh/main.frag", NULL, mem_read, (void *)fs), 0);
    assert_null(s.text);
    assert_int_equal(looked.waiting_count, 4); /* the missing ones once each */
    assert_true(shader_src_uses(&looked, "sh/main.frag"));
    assert_true(shader_src_uses(&looked, "sh/there.glsl"));
    assert_true(shader_src_uses(&looked, "sh/nope.glsl"));
    assert_true(shader_src_uses(&looked, "sh/./sub//gone.glsl"));
    assert_false(shader_src_uses(&looked, "sh/other.glsl"));
    /* a cycle waits on every file of it; the list before is replaced */
    assert_int_not_equal(shader_expand_looked(&s, &looked, "s/a.glsl", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(looked.waiting_count, 2);
    assert_true(shader_src_uses(&looked, "s/b.glsl"));
    assert_false(shader_src_uses(&looked, "sh/nope.glsl"));
    /* an unreadable root waits on itself */
    assert_int_not_equal(shader_expand_looked(&s, &looked, "sh/absent.frag", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(looked.waiting_count, 1);
    assert_true(shader_src_uses(&looked, "sh/absent.frag"));
    /* a good build lists the same as its files */
    assert_int_equal(shader_expand_looked(&s, &looked, "s/ok.glsl", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(looked.waiting_count, 1);
    assert_int_equal(s.waiting_count, 0);
    shader_src_free(&s);
    shader_src_free(&looked);
    assert_null(looked.waiting);
}

/* files whose length is given: they may hold NUL bytes */
static const char nul_root[] = "float a;\n#include \"z.glsl\"\nfloat\0 b;\n";
static const char nul_inc[] = "float z;\n\n\0\0junk";
static char *nul_read(void *user, const char *path, size_t *len)
{
    (void)user;
    const char *t = !strcmp(path, "n.frag") ? nul_root : !strcmp(path, "z.glsl") ? nul_inc : NULL;
    size_t n = t == nul_root ? sizeof nul_root - 1 : sizeof nul_inc - 1;
    if (!t)
        return NULL;
    char *b = malloc(n + 1);
    memcpy(b, t, n + 1);
    *len = n;
    return b;
}

static void test_nul_byte(void **state)
{
    (void)state;
    shader_src s;
    int errors = diag_error_count();
    assert_int_not_equal(shader_expand(&s, "n.frag", NULL, nul_read, NULL), 0);
    assert_null(s.text);
    /* each file's first NUL, at its line and column */
    assert_int_equal(g_cap.count, 2);
    assert_int_equal(diag_error_count(), errors + 2);
    assert_string_equal(g_cap.line[0], "n.frag:3:6: error: NUL byte (is this a binary file?)");
    assert_string_equal(g_cap.line[1], "z.glsl:3:1: error: NUL byte (is this a binary file?)");
}

/* d0 includes d1 ... includes d<n> */
static void chain_fs(memfile *fs, char (*names)[16], char (*texts)[64], int n)
{
    for (int i = 0; i <= n; i++) {
        snprintf(names[i], 16, "d%d.glsl", i);
        if (i < n)
            snprintf(texts[i], 64, "float v%d;\n#include \"d%d.glsl\"\n", i, i + 1);
        else
            snprintf(texts[i], 64, "float last;\n");
        fs[i] = (memfile){ names[i], texts[i] };
    }
    fs[n + 1] = (memfile){ NULL, NULL };
}

static void test_depth_limit(void **state)
{
    (void)state;
    memfile fs[SHADER_INCLUDE_DEPTH_MAX + 3];
    char names[SHADER_INCLUDE_DEPTH_MAX + 2][16], texts[SHADER_INCLUDE_DEPTH_MAX + 2][64];
    shader_src s;
    chain_fs(fs, names, texts, SHADER_INCLUDE_DEPTH_MAX);
    assert_int_equal(shader_expand(&s, "d0.glsl", NULL, mem_read, fs), 0);
    assert_int_equal(s.file_count, SHADER_INCLUDE_DEPTH_MAX + 1);
    check_mapping(&s, fs, NULL);
    shader_src_free(&s);
    assert_int_equal(g_cap.count, 0);

    chain_fs(fs, names, texts, SHADER_INCLUDE_DEPTH_MAX + 1);
    assert_int_not_equal(shader_expand(&s, "d0.glsl", NULL, mem_read, fs), 0);
    assert_int_equal(g_cap.count, 1);
    char want[64];
    snprintf(want, sizeof want, "d%d.glsl:2: error: ", SHADER_INCLUDE_DEPTH_MAX);
    assert_int_equal(strncmp(g_cap.line[0], want, strlen(want)), 0);
    assert_non_null(strstr(g_cap.line[0], "too deeply"));
}

static void test_malformed_include(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "m.frag", "#include ok.glsl\n"
                    "#include \"ok.glsl\n"
                    "#include \"\"\n"
                    "#include \"ok.glsl\" junk\n"
                    "#include\n"
                    "#include <ok.glsl\n"
                    "#includeok\n" /* not an include: left for the compiler */
                    "#include \"ok.glsl\" /* fine */\n" },
        { "good.frag", "/* a comment\n#include \"nope.glsl\"\n*/ #include \"ok.glsl\" // x\n"
                       "// #include \"nope.glsl\"\n" },
        { "ok.glsl", "float ok;\n" },
        { NULL, NULL },
    };
    shader_src s;
    assert_int_not_equal(shader_expand(&s, "m.frag", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(g_cap.count, 6);
    for (int i = 0; i < 6; i++) {
        char want[32];
        snprintf(want, sizeof want, "m.frag:%d: error: ", i + 1);
        assert_int_equal(strncmp(g_cap.line[i], want, strlen(want)), 0);
        assert_non_null(strstr(g_cap.line[i], "malformed #include"));
    }
    /* in comments, #include is text */
    g_cap.count = 0;
    assert_int_equal(shader_expand(&s, "good.frag", NULL, mem_read, (void *)fs), 0);
    assert_int_equal(g_cap.count, 0);
    assert_int_equal(s.file_count, 1);
    assert_int_equal(count_substr(s.text, "#include"), 3);
    shader_src_free(&s);
}

/* ---- logs ---- */

static void test_log_mesa(void **state)
{
    (void)state;
    const char *log = "0:12(5): error: syntax error, unexpected NEW_IDENTIFIER, expecting ',' or ';'\n"
                      "0:3(1): warning: `x' used uninitialized\n"
                      "2:100012(13): preprocessor error: Illegal non-directive after #\n"
                      "  0 : 7 ( 22 ) :  error :  spaced out  \n";
    shader_log_entry e[8];
    assert_int_equal(shader_log_parse(log, e, 8), 4);
    assert_int_equal(e[0].string, 0);
    assert_int_equal(e[0].line, 12);
    assert_int_equal(e[0].col, 5);
    assert_int_equal(e[0].level, DIAG_ERROR);
    assert_string_equal(e[0].message, "syntax error, unexpected NEW_IDENTIFIER, expecting ',' or ';'");
    assert_int_equal(e[1].level, DIAG_WARNING);
    assert_int_equal(e[1].line, 3);
    assert_int_equal(e[1].col, 1);
    assert_string_equal(e[1].message, "`x' used uninitialized");
    assert_int_equal(e[2].string, 2);
    assert_int_equal(e[2].line, 100012);
    assert_int_equal(e[2].col, 13);
    assert_int_equal(e[2].level, DIAG_ERROR);
    assert_string_equal(e[2].message, "Illegal non-directive after #");
    assert_int_equal(e[2].preprocessor, 1);
    assert_int_equal(e[0].preprocessor, 0);
    assert_int_equal(e[3].line, 7);
    assert_int_equal(e[3].col, 22);
    assert_string_equal(e[3].message, "spaced out");
}

static void test_log_nvidia(void **state)
{
    (void)state;
    const char *log = "0(12) : error C0000: syntax error, unexpected identifier, expecting \"::\" at token \"x\"\r\n"
                      "0(7) : warning C7022: unrecognized profile specifier \"core\"\r\n"
                      "3(200345):fatal error C9999: out of memory\r\n";
    shader_log_entry e[8];
    assert_int_equal(shader_log_parse(log, e, 8), 3);
    assert_int_equal(e[0].string, 0);
    assert_int_equal(e[0].line, 12);
    assert_int_equal(e[0].col, 0);
    assert_int_equal(e[0].level, DIAG_ERROR);
    assert_string_equal(e[0].message, "syntax error, unexpected identifier, expecting \"::\" at token \"x\"");
    assert_int_equal(e[1].line, 7);
    assert_int_equal(e[1].level, DIAG_WARNING);
    assert_string_equal(e[1].message, "unrecognized profile specifier \"core\"");
    assert_int_equal(e[2].string, 3);
    assert_int_equal(e[2].line, 200345);
    assert_int_equal(e[2].level, DIAG_ERROR);
    assert_string_equal(e[2].message, "out of memory");
}

static void test_log_amd_glslang(void **state)
{
    (void)state;
    const char *log = "ERROR: 0:12: 'foo' : undeclared identifier \n"
                      "WARNING: 0:4: 'x' : unused\n"
                      "ERROR:1:300012:'=' :  cannot convert from ' const float' to ' temp int'\n"
                      "ERROR: 2 compilation errors.  No code generated.\n"
                      "\n\n";
    shader_log_entry e[8];
    assert_int_equal(shader_log_parse(log, e, 8), 4);
    assert_int_equal(e[0].string, 0);
    assert_int_equal(e[0].line, 12);
    assert_int_equal(e[0].col, 0);
    assert_int_equal(e[0].level, DIAG_ERROR);
    assert_string_equal(e[0].message, "'foo' : undeclared identifier");
    assert_int_equal(e[1].level, DIAG_WARNING);
    assert_int_equal(e[1].line, 4);
    assert_int_equal(e[2].string, 1);
    assert_int_equal(e[2].line, 300012);
    assert_string_equal(e[2].message, "'=' :  cannot convert from ' const float' to ' temp int'");
    /* the summary is kept, unlocated, as a note (it counts nothing new) */
    assert_int_equal(e[3].string, -1);
    assert_int_equal(e[3].line, 0);
    assert_int_equal(e[3].level, DIAG_NOTE);
    assert_string_equal(e[3].message, "2 compilation errors.  No code generated.");
}

static void test_log_odd_input(void **state)
{
    (void)state;
    shader_log_entry e[4];
    assert_int_equal(shader_log_parse("", e, 4), 0);
    assert_int_equal(shader_log_parse(NULL, e, 4), 0);
    assert_int_equal(shader_log_parse(" \n\r\n\t\n", e, 4), 0);
    /* garbage is kept, unlocated, never dropped */
    const char *junk = "Fragment shader failed to compile with the following errors:\n"
                       "12(\n"
                       "0:x(3): error: no line\n"
                       "\x01\x02\xff\n"
                       "error: fragment shader lacks `main'\n"
                       "0:5(2) error missing colon\n";
    assert_int_equal(shader_log_parse(junk, NULL, 0), 6);
    assert_int_equal(shader_log_parse(junk, e, 4), 6); /* the count, though only 4 fit */
    for (int i = 0; i < 4; i++) {
        assert_int_equal(e[i].string, -1);
        assert_int_equal(e[i].line, 0);
        assert_int_equal(e[i].level, DIAG_NOTE);
    }
    assert_string_equal(e[0].message, "Fragment shader failed to compile with the following errors:");
    assert_string_equal(e[1].message, "12(");
    assert_string_equal(e[2].message, "0:x(3): error: no line");
    shader_log_entry f[6];
    shader_log_parse(junk, f, 6);
    assert_int_equal(f[4].level, DIAG_ERROR); /* a link error names no line */
    assert_int_equal(f[4].string, -1);
    assert_string_equal(f[4].message, "fragment shader lacks `main'");
    assert_int_equal(f[5].level, DIAG_NOTE);
    assert_string_equal(f[5].message, "0:5(2) error missing colon");
    /* long messages are cut, not overrun */
    char big[1200];
    memset(big, 'z', sizeof big);
    memcpy(big, "0:1(1): error: ", 15);
    big[sizeof big - 1] = '\0';
    assert_int_equal(shader_log_parse(big, e, 1), 1);
    assert_int_equal(strlen(e[0].message), sizeof e[0].message - 1);
    /* huge numbers do not overflow */
    assert_int_equal(shader_log_parse("0:99999999999999(1): error: x", e, 1), 1);
    assert_true(e[0].line > 0);
}

/* output line whose text is `content`, and the (string, line) a compiler names for it */
static int compiler_loc(const shader_src *s, const char *content, int *string, int *line)
{
    int off = next_line_offset(s->text), str = 0, ln = 1;
    for (int i = 1; i <= s->line_count; i++) {
        char out[256];
        int n, st;
        nth_line(s->text, i, out, sizeof out);
        if (is_line_directive(out, &n, &st)) {
            str = st;
            ln = n + off;
            continue;
        }
        if (strcmp(out, content) == 0) {
            *string = str;
            *line = ln;
            return 1;
        }
        ln++;
    }
    return 0;
}

static void test_report_mesa_two_files(void **state)
{
    (void)state;
    static const memfile fs[] = {
        { "shaders/scene.frag", "#version 330 core\n"
                                "out vec4 o;\n"
                                "#include \"lib/light.glsl\"\n"
                                "void main() {\n"
                                "    o = vec4(light(), 1.0)\n"
                                "}\n" },
        { "shaders/lib/light.glsl", "// lighting\n"
                                    "vec3 light() {\n"
                                    "    int k = 1.0;\n"
                                    "    return vec3(kk);\n"
                                    "}\n" },
        { NULL, NULL },
    };
    shader_src s;
    assert_int_equal(shader_expand(&s, "shaders/scene.frag", "#define FRAGMENT\n", mem_read, (void *)fs), 0);
    int s1, l1, s2, l2, s3, l3;
    assert_true(compiler_loc(&s, "    int k = 1.0;", &s1, &l1));
    assert_true(compiler_loc(&s, "    return vec3(kk);", &s2, &l2));
    assert_true(compiler_loc(&s, "}", &s3, &l3)); /* first "}": light.glsl:5 */
    char log[1024];
    /* Mesa says source 0 for semantic errors and the right one for syntax errors */
    snprintf(log, sizeof log,
             "0:%d(6): error: initializer of type float cannot be assigned to variable of type int\n"
             "0:%d(17): error: `kk' undeclared\n"
             "%d:%d(1): warning: something odd\n"
             "0:1(10): error: GLSL 3.30 is not supported\n"
             "error: linking failed\n",
             l1, l2, s3, l3);
    int errors = diag_error_count();
    shader_report_log(&s, log, "fragment");
    assert_int_equal(g_cap.count, 5);
    assert_string_equal(g_cap.line[0], "shaders/lib/light.glsl:3:6: error: initializer of type float "
                                       "cannot be assigned to variable of type int [fragment]");
    assert_string_equal(g_cap.line[1], "shaders/lib/light.glsl:4:17: error: `kk' undeclared [fragment]");
    assert_string_equal(g_cap.line[2], "shaders/lib/light.glsl:5:1: warning: something odd [fragment]");
    assert_int_equal(g_cap.level[2], DIAG_WARNING);
    /* the #version line, hoisted from scene.frag:1 */
    assert_string_equal(g_cap.line[3], "shaders/scene.frag:1:10: error: GLSL 3.30 is not supported [fragment]");
    assert_string_equal(g_cap.line[4], "shaders/scene.frag: error: linking failed [fragment]");
    assert_int_equal(diag_error_count(), errors + 4);

    /* a syntax error in the root, NVIDIA style, no stage */
    g_cap.count = 0;
    int s4, l4;
    assert_true(compiler_loc(&s, "    o = vec4(light(), 1.0)", &s4, &l4));
    snprintf(log, sizeof log, "%d(%d) : error C0000: syntax error\n", s4, l4 + 1);
    shader_report_log(&s, log, NULL);
    assert_int_equal(g_cap.count, 1);
    assert_string_equal(g_cap.line[0], "shaders/scene.frag:6: error: syntax error");

    /* Mesa's preprocessor numbers lines after "#line N" from N even before GLSL 3.30
     * (seen on Mesa 22.3.6), its compiler from N + 1 */
    static const memfile old[] = {
        { "old.frag", "#version 150\n#include \"inc.glsl\"\nvoid main() {}\n" },
        { "inc.glsl", "float a;\n#foo\nfloat b\n" },
        { NULL, NULL },
    };
    shader_src o;
    assert_int_equal(shader_expand(&o, "old.frag", NULL, mem_read, (void *)old), 0);
    assert_int_equal(o.line_bias, 1);
    int s5, l5, s6, l6;
    assert_true(compiler_loc(&o, "#foo", &s5, &l5));
    assert_true(compiler_loc(&o, "void main() {}", &s6, &l6));
    g_cap.count = 0;
    snprintf(log, sizeof log, "%d:%d(1): preprocessor error: Illegal non-directive after #\n"
             "%d:%d(1): error: syntax error, unexpected VOID_TOK\n", s5, l5 - 1, s6, l6);
    shader_report_log(&o, log, NULL);
    assert_int_equal(g_cap.count, 2);
    assert_string_equal(g_cap.line[0], "inc.glsl:2:1: error: Illegal non-directive after #");
    assert_string_equal(g_cap.line[1], "old.frag:3:1: error: syntax error, unexpected VOID_TOK");
    shader_src_free(&o);

    /* a location that names nothing stays visible */
    g_cap.count = 0;
    shader_report_log(&s, "7:9999999(1): error: lost\n", "vertex");
    assert_int_equal(g_cap.count, 1);
    assert_string_equal(g_cap.line[0], "shaders/scene.frag: error: lost (at 7:9999999) [vertex]");
    shader_src_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_nested_includes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_map_without_line_directives, setup, teardown),
        cmocka_unit_test_setup_teardown(test_relative_paths, setup, teardown),
        cmocka_unit_test_setup_teardown(test_version_hoisting, setup, teardown),
        cmocka_unit_test_setup_teardown(test_line_rule_follows_version, setup, teardown),
        cmocka_unit_test_setup_teardown(test_missing_include, setup, teardown),
        cmocka_unit_test_setup_teardown(test_include_cycle, setup, teardown),
        cmocka_unit_test_setup_teardown(test_looked_for, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nul_byte, setup, teardown),
        cmocka_unit_test_setup_teardown(test_depth_limit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_malformed_include, setup, teardown),
        cmocka_unit_test_setup_teardown(test_log_mesa, setup, teardown),
        cmocka_unit_test_setup_teardown(test_log_nvidia, setup, teardown),
        cmocka_unit_test_setup_teardown(test_log_amd_glslang, setup, teardown),
        cmocka_unit_test_setup_teardown(test_log_odd_input, setup, teardown),
        cmocka_unit_test_setup_teardown(test_report_mesa_two_files, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
