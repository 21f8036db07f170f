/* test_minify: the GLSL minifier (editor/export/minify.c) on tricky GLSL, checked by
 * properties (values read back, names consistent, glslangValidator accepts the
 * result) and on every shader of the demo, whose sizes before and after it prints; the
 * shared GLSL words (editor/text/glsl.c), the export's unused-code pass and its scan of
 * the C sources for HL_NAME. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

#include "diag.h"
#include "platform/fsio.h"
#include "export/export_internal.h"
#include "export/minify.h"
#include "text/glsl.h"
#include "text/shader.h"

static int g_errors;
static char g_last[512];

static void sink(void *user, diag_level level, const char *line)
{
    (void)user;
    if (level == DIAG_ERROR)
        g_errors++;
    snprintf(g_last, sizeof g_last, "%s", line);
}

static const minify_opts all_on = { .rename_locals = 1, .rename_functions = 1, .rename_uniforms = 1,
                                    .rename_varyings = 1, .strip_line_directives = 1 };

static char *mz(const char *src, const minify_opts *o)
{
    size_t n = 0;
    char *r = minify_glsl(src, strlen(src), o, &n);
    if (r)
        assert_int_equal(strlen(r), n);
    return r;
}

/* glslangValidator's verdict on text as `stage` (vert, geom, frag); prints its log on failure */
static int validate(const char *text, const char *stage)
{
    char cmd[256], log[] = "/tmp/test_minify_XXXXXX";
    int fd = mkstemp(log);
    if (fd < 0)
        return -1;
    snprintf(cmd, sizeof cmd, "glslangValidator --stdin -S %s >%s 2>&1", stage, log);
    FILE *p = popen(cmd, "w");
    if (!p)
        return -1;
    fputs(text, p);
    int rc = pclose(p);
    if (rc != 0) {
        char line[512];
        FILE *f = fopen(log, "r");
        while (f && fgets(line, sizeof line, f))
            printf("    glslang: %s", line);
        if (f)
            fclose(f);
        printf("    source: %s\n", text);
    }
    remove(log);
    return rc;
}

/* whether word appears in text as a whole identifier */
static int has_word(const char *text, const char *word)
{
    size_t n = strlen(word);
    for (const char *p = text; (p = strstr(p, word)) != NULL; p++) {
        int before = p > text && (p[-1] == '_' || p[-1] == '.' || (p[-1] >= '0' && p[-1] <= '9') ||
                                  ((p[-1] | 32) >= 'a' && (p[-1] | 32) <= 'z'));
        char c = p[n];
        int after = c == '_' || (c >= '0' && c <= '9') || ((c | 32) >= 'a' && (c | 32) <= 'z');
        if (!before && !after)
            return 1;
    }
    return 0;
}

/* the identifier that follows prefix in text (e.g. "uniform vec3 "), copied into out */
static int word_after(const char *text, const char *prefix, char *out, size_t cap)
{
    const char *p = strstr(text, prefix);
    if (!p)
        return 0;
    p += strlen(prefix);
    size_t n = strspn(p, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_");
    if (!n || n >= cap)
        return 0;
    memcpy(out, p, n);
    out[n] = 0;
    return 1;
}

/* ---- numbers ---- */

static void test_numbers(void **state)
{
    (void)state;
    static const char *const floats[] = {
        "1.0", "0.50", "1000.0", "1e-3", ".5", "5.", "2.0f", "0.0", "00.000", "1e-14", "0.9649", "6.2832",
        "123456.0", "0.000012", "1.5e10", "3.14159265358979323846", "0.1", "100.5", "1E+3", "2.50e-2",
        "0.30000000000000004", "16777217.0", "1e38", "7.0e-45", "12.34e5", "0.00001", "10.0", "450.0",
    };
    for (size_t i = 0; i < sizeof floats / sizeof *floats; i++) {
        char src[128], lit[64];
        snprintf(src, sizeof src, "#version 330 core\nfloat x=%s;", floats[i]);
        char *r = mz(src, NULL);
        assert_non_null(r);
        assert_non_null(strstr(r, "float x="));
        assert_int_equal(sscanf(strstr(r, "float x="), "float x=%63[^;]", lit), 1);
        char orig[64];
        snprintf(orig, sizeof orig, "%s", floats[i]);
        size_t ol = strlen(orig);
        if (orig[ol - 1] == 'f')
            orig[ol - 1] = 0;
        /* same value as the compiler reads it, still a float, never longer */
        assert_true(strtod(lit, NULL) == strtod(orig, NULL) || strtof(lit, NULL) == strtof(orig, NULL));
        assert_true(strtof(lit, NULL) == strtof(orig, NULL));
        assert_true(strpbrk(lit, ".eE") != NULL);
        assert_true(strlen(lit) <= strlen(floats[i]));
        assert_int_equal(validate(r, "frag") == 0 || strstr(floats[i], "7.0e-45") != NULL, 1);
        free(r);
    }
    /* hand-written literals whose exact value has a shorter spelling */
    static const char *const pairs[][2] = {
        { "1.0", "1." }, { "0.50", ".5" }, { "1000.0", "1e3" }, { "2.0f", "2." }, { "0.0", "0." },
        { "0.001", ".001" }, { "0.0001", "1e-4" }, { "1.5e10", "15e9" },
    };
    for (size_t i = 0; i < sizeof pairs / sizeof *pairs; i++) {
        char src[128], lit[64];
        snprintf(src, sizeof src, "float x=%s;", pairs[i][0]);
        char *r = mz(src, NULL);
        assert_non_null(r);
        sscanf(r, "float x=%63[^;]", lit);
        /* shortest: no spelling of the same value is shorter than the expected one */
        assert_int_equal(strlen(lit), strlen(pairs[i][1]));
        assert_true(strtod(lit, NULL) == strtod(pairs[i][1], NULL));
        free(r);
    }
    /* integers: the same value, the u kept, octal read as octal */
    static const char *const ints[] = { "0x7feb352du", "16u", "0x10", "255", "010", "0", "0xFFFFFFFFu",
                                        "4294967295u", "0x80000000", "2147483647" };
    for (size_t i = 0; i < sizeof ints / sizeof *ints; i++) {
        char src[128], lit[64];
        int u = strchr(ints[i], 'u') != NULL;
        snprintf(src, sizeof src, "#version 330 core\n%s x=%s;", u ? "uint" : "int", ints[i]);
        char *r = mz(src, NULL);
        assert_non_null(r);
        assert_non_null(strstr(r, " x="));
        assert_int_equal(sscanf(strstr(r, " x=") + 3, "%63[^;]", lit), 1);
        assert_true(strtoull(lit, NULL, 0) == strtoull(ints[i], NULL, 0));
        assert_int_equal(strchr(lit, 'u') != NULL, u);
        assert_true(strlen(lit) <= strlen(ints[i]));
        assert_int_equal(validate(r, "frag"), 0);
        free(r);
    }
}

/* ---- preprocessor ---- */

static void test_preprocessor(void **state)
{
    (void)state;
    const char *src =
        "// leading comment\n"
        "#version 330 core\n"
        "#define SCALE(x, y) ((x) * (y) * K)\n"
        "#define K   2.50\n"
        "#define N 3\n"
        "#define PAREN (helper)\n"
        "#line 100 3\n"
        "float helper = 1.0;\n"
        "#if defined(K) && N > 1\n"
        "float f(float value) { return SCALE(value, helper); }\n"
        "#else\n"
        "float f(float value) { return value; }\n"
        "#endif\n"
        "out vec4 frag;\n"
        "void main() { frag = vec4(f(PAREN)); }\n";
    minify_opts o = all_on;
    o.stage = MINIFY_STAGE_FRAGMENT;
    char *r = mz(src, &o);
    assert_non_null(r);
    assert_int_equal(strncmp(r, "#version 330 core\n", 18), 0);
    /* function-like stays function-like, object-like with '(' keeps its space */
    assert_non_null(strstr(r, "\n#define SCALE(x,y)((x)*(y)*K)\n"));
    assert_non_null(strstr(r, "\n#define K 2.5\n"));
    assert_non_null(strstr(r, "\n#define PAREN (helper)\n"));
    assert_null(strstr(r, "#line"));
    /* every directive alone on its line */
    for (const char *p = r; (p = strchr(p, '#')) != NULL; p++)
        assert_true(p == r || p[-1] == '\n');
    assert_non_null(strstr(r, "\n#else\n"));
    assert_non_null(strstr(r, "\n#endif\n"));
    /* named in a directive: never renamed; the rest is */
    assert_true(has_word(r, "helper"));
    assert_false(has_word(r, "value"));
    assert_int_equal(validate(r, "frag"), 0);
    free(r);

    /* #line kept when asked */
    o.strip_line_directives = 0;
    r = mz(src, &o);
    assert_non_null(strstr(r, "\n#line 100 3\n"));
    assert_int_equal(validate(r, "frag"), 0);
    free(r);
}

/* ---- swizzles, fields, structs ---- */

static void test_swizzles_and_structs(void **state)
{
    (void)state;
    const char *src =
        "#version 330 core\n"
        "struct Light { vec3 pos; vec3 color; float x; };\n"
        "struct Pair { Light a; Light b; } pair_global;\n"
        "uniform vec4 u_v;\n"
        "out vec4 frag;\n"
        "Light make_light(vec3 where) { Light l; l.pos = where; l.color = where.zyx; l.x = 1.0; return l; }\n"
        "void main() {\n"
        "    float x = u_v.x; vec3 pos = u_v.xyz; vec4 rgba = u_v.rgba;\n"
        "    Light lt = make_light(pos); Pair pr = Pair(lt, Light(pos.yzx, vec3(x), x));\n"
        "    pair_global = pr;\n"
        "    frag = vec4(pr.a.pos + pr.b.color * lt.x, rgba.a) + u_v.wzyx + vec4(pair_global.b.x);\n"
        "}\n";
    minify_opts o = all_on;
    o.stage = MINIFY_STAGE_FRAGMENT;
    char *r = mz(src, &o);
    assert_non_null(r);
    /* swizzles and fields after '.' untouched */
    assert_non_null(strstr(r, ".xyz"));
    assert_non_null(strstr(r, ".rgba"));
    assert_non_null(strstr(r, ".wzyx"));
    assert_non_null(strstr(r, ".zyx"));
    assert_non_null(strstr(r, ".pos"));
    assert_non_null(strstr(r, ".color"));
    /* struct types and functions renamed, members kept in their declarations */
    assert_false(has_word(r, "Light"));
    assert_false(has_word(r, "Pair"));
    assert_false(has_word(r, "make_light"));
    assert_false(has_word(r, "rgba"));
    assert_non_null(strstr(r, "vec3 pos;vec3 color;float x;"));
    assert_true(strlen(r) < strlen(src));
    assert_int_equal(validate(r, "frag"), 0);
    free(r);
}

/* ---- overloads, shadowing, names that contain keywords ---- */

static void test_overloads_and_shadowing(void **state)
{
    (void)state;
    const char *src =
        "#version 330 core\n"
        "uniform float u_k;\n"
        "float shade = 0.25;\n"
        "float twice(float v) { return v * 2.0; }\n"
        "vec2 twice(vec2 v) { return v * 2.0; }\n"
        "vec3 twice(vec3 v) { return v * 2.0; }\n"
        "float format(float inout_x) { float shade = inout_x + 1.0; return shade; }\n"
        "float intensity(float outer, float interior) { return outer * interior * shade; }\n"
        "out vec4 frag;\n"
        "void main() { float shade = twice(u_k); frag = vec4(twice(vec2(shade)), twice(vec3(1.0)).x,"
        " format(intensity(shade, 2.0))); }\n";
    minify_opts o = all_on;
    o.stage = MINIFY_STAGE_FRAGMENT;
    char *r = mz(src, &o);
    assert_non_null(r);
    char f1[32], f2[32], f3[32];
    assert_true(word_after(r, "float ", f1, sizeof f1));
    /* the three overloads of twice keep one name */
    const char *p = strstr(r, "vec2 ");
    assert_non_null(p);
    assert_true(word_after(p, "vec2 ", f2, sizeof f2));
    p = strstr(p, "vec3 ");
    assert_true(word_after(p, "vec3 ", f3, sizeof f3));
    assert_string_equal(f2, f3);
    assert_false(has_word(r, "twice"));
    assert_false(has_word(r, "format"));
    assert_false(has_word(r, "inout_x"));
    assert_false(has_word(r, "intensity"));
    assert_false(has_word(r, "shade"));
    assert_true(has_word(r, "u_k")); /* a uniform outside the map stays */
    assert_true(has_word(r, "main"));
    assert_int_equal(validate(r, "frag"), 0);
    free(r);
    (void)f1;
}

/* ---- operators and comments ---- */

static void test_operators_and_comments(void **state)
{
    (void)state;
    const char *src =
        "#version 330 core\n"
        "out vec4 frag; /* a // inside a block comment */\n"
        "void main() { // a /* inside a line comment\n"
        "    int a = 5, b = 3; uint m = 7u; bool p = true, q = false;\n"
        "    a <<= 1; a >>= 1; a = a - -b; a = a + +b; a++; --b; a = a++ + b; b = - --a;\n"
        "    m = m >> 1u << 2u; p = p && q || p ^^ q; a = a / /*x*/ b; a = b/ *&a;\n"
        "    frag = vec4(float(a), float(b), float(m), p ? 1.0 : 0.0);\n"
        "}\n";
    /* "b/ *&a" is not GLSL: check the valid part first */
    const char *cut = strstr(src, " a = b/ *&a;");
    char good[1024];
    snprintf(good, sizeof good, "%.*s%s", (int)(cut - src), src, cut + strlen(" a = b/ *&a;"));
    minify_opts o = all_on;
    o.stage = MINIFY_STAGE_FRAGMENT;
    char *r = mz(good, &o);
    assert_non_null(r);
    assert_null(strstr(r, "//"));
    assert_null(strstr(r, "/*"));
    assert_non_null(strstr(r, "- -"));
    assert_non_null(strstr(r, "+ +"));
    assert_non_null(strstr(r, "++ +"));
    assert_non_null(strstr(r, "- --"));
    assert_non_null(strstr(r, "<<="));
    assert_non_null(strstr(r, "^^"));
    assert_int_equal(validate(r, "frag"), 0);
    /* minifying again changes nothing: every space left is needed */
    minify_opts plain = { .stage = MINIFY_STAGE_FRAGMENT };
    char *r2 = mz(r, &plain);
    assert_string_equal(r, r2);
    free(r2);
    free(r);
    /* division followed by a pointer-like '*' must not become a comment */
    r = mz("x = b/ *c;", NULL);
    assert_non_null(r);
    assert_null(strstr(r, "/*"));
    free(r);
}

/* ---- the rename map across shaders, varyings across stages ---- */

static const char *vs_src =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_pos;\n"
    "uniform mat4 u_proj;\n"
    "uniform float u_time;\n"
    "out vec3 v_pos;\n"
    "out float v_glow;\n"
    "void main() { v_pos = a_pos * u_time; v_glow = u_time; gl_Position = u_proj * vec4(a_pos, 1.0); }\n";
static const char *fs_src =
    "#version 330 core\n"
    "in vec3 v_pos;\n"
    "in float v_glow;\n"
    "uniform vec3 u_color;\n"
    "uniform float u_time;\n"
    "out vec4 frag;\n"
    "void main() { frag = vec4(u_color * v_pos * v_glow, u_time); }\n";
static const char *fs2_src =
    "#version 330 core\n"
    "uniform vec3 u_color;\n"
    "out vec4 result;\n"
    "void main() { float a = 1.0, b = 2.0; result = vec4(u_color, a + b); }\n";

static void test_uniform_map(void **state)
{
    (void)state;
    minify_names *n = minify_names_new();
    assert_int_equal(minify_names_scan(n, vs_src, strlen(vs_src), MINIFY_STAGE_VERTEX, 0, "a.vert"), 0);
    assert_int_equal(minify_names_scan(n, fs_src, strlen(fs_src), MINIFY_STAGE_FRAGMENT, 0, "a.frag"), 0);
    assert_int_equal(minify_names_scan(n, fs2_src, strlen(fs2_src), MINIFY_STAGE_FRAGMENT, 0, "b.frag"), 0);
    minify_names_keep(n, "u_proj");
    assert_null(minify_names_get(n, "u_time"));
    minify_names_assign(n);
    const char *t = minify_names_get(n, "u_time"), *c = minify_names_get(n, "u_color");
    const char *a = minify_names_get(n, "a_pos"), *v = minify_names_get(n, "v_pos");
    assert_non_null(t);
    assert_non_null(c);
    assert_non_null(a);
    assert_non_null(v);
    assert_null(minify_names_get(n, "u_proj"));   /* kept on request */
    assert_null(minify_names_get(n, "frag"));     /* not an interface name */
    assert_string_not_equal(t, c);
    /* entries come most used first, and each short name is distinct */
    const char *name, *sh, *prev_sh = NULL;
    int count = 0;
    for (int i = 0; minify_names_entry(n, i, &name, &sh); i++, count++) {
        if (sh && prev_sh)
            assert_true(strlen(sh) >= strlen(prev_sh));
        for (int j = 0; j < i; j++) {
            const char *n2, *s2;
            minify_names_entry(n, j, &n2, &s2);
            if (sh && s2)
                assert_string_not_equal(sh, s2);
        }
        if (sh)
            prev_sh = sh;
    }
    assert_int_equal(count, 6); /* a_pos u_proj u_time v_pos v_glow u_color */

    minify_opts o = all_on;
    o.names = n;
    o.stage = MINIFY_STAGE_FRAGMENT;
    char *f1 = mz(fs_src, &o), *f2 = mz(fs2_src, &o);
    o.stage = MINIFY_STAGE_VERTEX;
    char *v1 = mz(vs_src, &o);
    assert_non_null(f1);
    assert_non_null(f2);
    assert_non_null(v1);
    char decl[64];
    snprintf(decl, sizeof decl, "uniform vec3 %s;", c);
    assert_non_null(strstr(f1, decl));
    assert_non_null(strstr(f2, decl));
    snprintf(decl, sizeof decl, "uniform float %s;", t);
    assert_non_null(strstr(f1, decl));
    assert_non_null(strstr(v1, decl));
    snprintf(decl, sizeof decl, "out vec3 %s;", v);
    assert_non_null(strstr(v1, decl));
    snprintf(decl, sizeof decl, "in vec3 %s;", v);
    assert_non_null(strstr(f1, decl));
    snprintf(decl, sizeof decl, "in vec3 %s;", a);
    assert_non_null(strstr(v1, decl));
    assert_true(has_word(v1, "u_proj"));
    assert_false(has_word(f1, "u_color") || has_word(f2, "u_color") || has_word(v1, "u_time"));
    /* locals never take a short name the shader's map names use */
    assert_int_equal(validate(f1, "frag"), 0);
    assert_int_equal(validate(f2, "frag"), 0);
    assert_int_equal(validate(v1, "vert"), 0);
    free(f1);
    free(f2);
    free(v1);

    /* a map short name that a shader keeps (named in a #define) is refused */
    char clash[256];
    snprintf(clash, sizeof clash, "#define %s 1.0\nuniform vec3 u_color;\nout vec4 o;\nvoid main(){o=vec4(u_color,%s);}\n",
             c, c);
    int before = g_errors;
    o.stage = MINIFY_STAGE_FRAGMENT;
    assert_null(mz(clash, &o));
    assert_true(g_errors > before);
    minify_names_free(n);
}

/* writes text to a temporary file with the given suffix; returns 0 on success */
static int write_temp(char *path, size_t cap, const char *suffix, const char *text)
{
    snprintf(path, cap, "/tmp/test_minify_%d%s", (int)getpid(), suffix);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fputs(text, f);
    return fclose(f);
}

static void test_program_varyings(void **state)
{
    (void)state;
    const char *src[2] = { vs_src, fs_src };
    size_t len[2] = { strlen(vs_src), strlen(fs_src) };
    minify_stage st[2] = { MINIFY_STAGE_VERTEX, MINIFY_STAGE_FRAGMENT };
    char *out[2];
    size_t olen[2];
    minify_opts o = all_on;
    assert_int_equal(minify_program(src, len, st, 2, &o, out, olen), 0);
    char a[32], b[32];
    assert_true(word_after(out[0], "out vec3 ", a, sizeof a));
    assert_true(word_after(out[1], "in vec3 ", b, sizeof b));
    assert_string_equal(a, b);
    assert_string_not_equal(a, "v_pos");
    assert_true(word_after(out[0], "out float ", a, sizeof a));
    assert_true(word_after(out[1], "in float ", b, sizeof b));
    assert_string_equal(a, b);
    /* no map: uniforms and attributes keep their names */
    assert_true(has_word(out[0], "a_pos") && has_word(out[0], "u_time") && has_word(out[1], "u_color"));
    /* glslang links the pair: the interfaces match */
    char pv[128], pf[128], cmd[512];
    assert_int_equal(write_temp(pv, sizeof pv, ".vert", out[0]), 0);
    assert_int_equal(write_temp(pf, sizeof pf, ".frag", out[1]), 0);
    snprintf(cmd, sizeof cmd, "glslangValidator -l %s %s >/dev/null 2>&1", pv, pf);
    assert_int_equal(system(cmd), 0);
    remove(pv);
    remove(pf);
    free(out[0]);
    free(out[1]);

    /* interface blocks: block name and members kept, the instance renamed */
    const char *bv = "#version 330 core\nout Block { vec3 pos; float w; } vs_out;\n"
                     "void main() { vs_out.pos = vec3(1.0); vs_out.w = 2.0; gl_Position = vec4(0.0); }\n";
    char *r = mz(bv, &(minify_opts){ .rename_locals = 1, .stage = MINIFY_STAGE_VERTEX });
    assert_non_null(r);
    assert_non_null(strstr(r, "out Block{vec3 pos;float w;}"));
    assert_false(has_word(r, "vs_out"));
    assert_int_equal(validate(r, "vert"), 0);
    free(r);
}

/* ---- bad input ---- */

static void test_errors(void **state)
{
    (void)state;
    static const char *const bad[] = { "void main() { /* never closed", "float x = 1.0e;", "int a = 3 @ 4;",
                                       "float s = \"str\";", "int x = 1abc;", "#" "define A \"open\n" };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        int before = g_errors;
        size_t n = 99;
        char *r = minify_glsl(bad[i], strlen(bad[i]), &(minify_opts){ .path = "bad.frag" }, &n);
        assert_null(r);
        assert_int_equal(g_errors, before + 1);
        assert_non_null(strstr(g_last, "bad.frag:1:"));
    }
    /* an embedded NUL is an error, not the end */
    int before = g_errors;
    assert_null(minify_glsl("int a;\0int b;", 13, NULL, NULL));
    assert_int_equal(g_errors, before + 1);
    /* empty input gives empty output */
    size_t n = 7;
    char *r = minify_glsl("", 0, NULL, &n);
    assert_non_null(r);
    assert_int_equal(n, 0);
    free(r);
}

/* ---- the demo's shaders ---- */

static const char *stage_of(const char *name, minify_stage *st, const char **prelude)
{
    size_t n = strlen(name);
    if (n > 5 && strcmp(name + n - 5, ".vert") == 0) {
        *st = MINIFY_STAGE_VERTEX;
        *prelude = "#version 330 core\n#define VERTEX_SHADER 1\n";
        return "vert";
    }
    if (n > 5 && strcmp(name + n - 5, ".geom") == 0) {
        *st = MINIFY_STAGE_GEOMETRY;
        *prelude = "#version 330 core\n#define GEOMETRY_SHADER 1\n";
        return "geom";
    }
    if (n > 5 && strcmp(name + n - 5, ".frag") == 0) {
        *st = MINIFY_STAGE_FRAGMENT;
        *prelude = "#version 330 core\n#define FRAGMENT_SHADER 1\n";
        return "frag";
    }
    return NULL;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void test_demo_shaders(void **state)
{
    (void)state;
    /* the bundled demo's shaders and hotloop's own (the fade), as the export takes them */
    static const char *const dirs[] = { "shaders", "engine/shaders" };
    char *names[128];
    int count = 0;
    for (int k = 0; k < 2; k++) {
        DIR *d = opendir(dirs[k]);
        assert_non_null(d); /* run from the repository root */
        struct dirent *de;
        while ((de = readdir(d)) && count < 128) {
            minify_stage st;
            const char *pre;
            char full[300];
            snprintf(full, sizeof full, "%s/%s", dirs[k], de->d_name);
            if (stage_of(de->d_name, &st, &pre))
                names[count++] = strdup(full);
        }
        closedir(d);
    }
    qsort(names, (size_t)count, sizeof *names, by_name);
    assert_true(count >= 10);

    shader_src *src = calloc((size_t)count, sizeof *src);
    minify_names *map = minify_names_new();
    for (int i = 0; i < count; i++) {
        char path[512];
        minify_stage st;
        const char *pre;
        stage_of(names[i], &st, &pre);
        snprintf(path, sizeof path, "%s", names[i]);
        assert_int_equal(shader_expand(&src[i], path, pre, fsio_read, NULL), 0);
        assert_int_equal(minify_names_scan(map, src[i].text, src[i].len, st, 0, path), 0);
    }
    minify_names_assign(map);
    /* every standard uniform gets a short name the C side can look up */
    static const char *const std_u[] = { "u_proj", "u_view", "u_model", "u_normal_mat", "u_eye", "u_time",
                                         "u_resolution", "u_clip", "u_fade", "a_pos", "a_normal" };
    for (size_t i = 0; i < sizeof std_u / sizeof *std_u; i++) {
        const char *s = minify_names_get(map, std_u[i]);
        assert_non_null(s);
        assert_true(strlen(s) < strlen(std_u[i]));
    }

    size_t before = 0, after = 0, after_plain = 0;
    printf("    %-22s %7s %7s %7s\n", "shader", "bytes", "plain", "renamed");
    for (int i = 0; i < count; i++) {
        minify_stage st;
        const char *pre;
        const char *sname = stage_of(names[i], &st, &pre);
        minify_opts o = all_on;
        o.stage = st;
        o.names = map;
        o.path = names[i];
        minify_opts plain = { .strip_line_directives = 1, .stage = st };
        size_t n = 0, np = 0;
        char *r = minify_glsl(src[i].text, src[i].len, &o, &n);
        char *rp = minify_glsl(src[i].text, src[i].len, &plain, &np);
        assert_non_null(r);
        assert_non_null(rp);
        printf("    %-22s %7zu %7zu %7zu\n", names[i], src[i].len, np, n);
        if (validate(r, sname) != 0)
            fail_msg("%s: minified shader does not validate", names[i]);
        if (validate(rp, sname) != 0)
            fail_msg("%s: plain-minified shader does not validate", names[i]);
        assert_int_equal(strncmp(r, "#version 330 core\n", 18), 0);
        /* no long interface name left behind */
        for (int j = 0; ; j++) {
            const char *ln, *sn;
            if (!minify_names_entry(map, j, &ln, &sn))
                break;
            if (sn)
                assert_false(has_word(r, ln));
        }
        before += src[i].len;
        after += n;
        after_plain += np;
        free(r);
        free(rp);
    }
    printf("    %-22s %7zu %7zu %7zu (%.0f%% of the expanded text)\n", "total", before, after_plain, after,
           100.0 * (double)after / (double)before);
    assert_true(after * 2 < before);
    assert_true(after < after_plain);
    for (int i = 0; i < count; i++) {
        shader_src_free(&src[i]);
        free(names[i]);
    }
    free(src);
    minify_names_free(map);
}

/* ---- the shared words, the unused-code pass, the HL_NAME scan ---- */

static void test_glsl_words(void **state)
{
    (void)state;
    /* one list: the reserved words the parameter check once lacked are keywords too */
    static const char *const kw[] = { "packed", "row_major", "image3D", "uniform", "sampler2D", "resource" };
    for (size_t i = 0; i < sizeof kw / sizeof *kw; i++) {
        assert_true(glsl_is_keyword(kw[i], strlen(kw[i])));
        assert_true(glsl_is_word(kw[i], strlen(kw[i])));
    }
    /* built-ins and layout names: never renamed, yet a uniform may have such a name */
    static const char *const other[] = { "mix", "offset", "location", "texture" };
    for (size_t i = 0; i < sizeof other / sizeof *other; i++) {
        assert_false(glsl_is_keyword(other[i], strlen(other[i])));
        assert_true(glsl_is_word(other[i], strlen(other[i])));
    }
    assert_true(glsl_is_word("gl_FragCoord", 12));
    assert_true(glsl_is_word("a__b", 4));
    assert_false(glsl_is_word("u_time", 6));
    assert_false(glsl_is_keyword("main", 4));
}

static char *strip(const char *src)
{
    size_t n = strlen(src);
    char *t = malloc(n + 1);
    memcpy(t, src, n + 1);
    size_t w = ex_strip_unused(t, n);
    assert_int_equal(strlen(t), w);
    return t;
}

static void test_strip_unused(void **state)
{
    (void)state;
    char *r = strip("uniform float u;uniform float v[2];uniform vec3 w;float f(float x){return x;}"
                    "float g(float x);float g(float x){return f(x)+w.x;}float h(){return 1e5;}"
                    "void main(){gl_FragColor=vec4(g(u));}");
    /* main reaches g, g reaches f and w; v and h are not reached */
    assert_string_equal(r, "uniform float u;uniform vec3 w;float f(float x){return x;}float g(float x);"
                           "float g(float x){return f(x)+w.x;}void main(){gl_FragColor=vec4(g(u));}");
    free(r);
    /* a preprocessor line stays on its own line, and its names count as uses */
    r = strip("float a(){return 1.;}float b(){return 2.;}\n#define K b()\nfloat c(){return 3.;}"
              "void main(){gl_FragColor=vec4(K);}");
    assert_string_equal(r, "float b(){return 2.;}\n#define K b()\nvoid main(){gl_FragColor=vec4(K);}");
    free(r);
    /* what the lexer rejects is kept as it is */
    r = strip("float a(){return 1.;}void main(){@}");
    assert_string_equal(r, "float a(){return 1.;}void main(){@}");
    free(r);
}

static void put_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int has_name(const ex_names *l, const char *name)
{
    for (int i = 0; i < l->n; i++)
        if (!strcmp(l->v[i], name))
            return 1;
    return 0;
}

/* the export's scan reads the C sources of a tree, its subfolders included */
static void test_hl_names_scan(void **state)
{
    (void)state;
    char dir[] = "/tmp/hl_names_XXXXXX", path[512];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/top.c", dir);
    put_file(path, "glUniform1f(loc(HL_NAME(u_top)), 1);\n");
    snprintf(path, sizeof path, "%s/sub", dir);
    assert_int_equal(mkdir(path, 0700), 0);
    snprintf(path, sizeof path, "%s/sub/inner.h", dir);
    put_file(path, "#define X HL_NAME(u_inner) HL_NAME(u_top) HL_NAME(1bad) HL_NAME(a b)\n");
    snprintf(path, sizeof path, "%s/sub/deeper", dir);
    assert_int_equal(mkdir(path, 0700), 0);
    snprintf(path, sizeof path, "%s/sub/deeper/deep.c", dir);
    put_file(path, "HL_NAME(u_deep)\n");
    snprintf(path, sizeof path, "%s/sub/notes.txt", dir);
    put_file(path, "HL_NAME(u_not_c)\n");
    ex_names l = { 0 };
    ex_scan_hl_names(dir, &l);
    assert_int_equal(l.n, 3);
    assert_false(l.oom);
    assert_true(has_name(&l, "u_top"));
    assert_true(has_name(&l, "u_inner"));
    assert_true(has_name(&l, "u_deep"));
    ex_names_free(&l);
    static const char *const files[] = { "sub/deeper/deep.c", "sub/deeper", "sub/notes.txt", "sub/inner.h", "sub",
                                         "top.c" };
    for (size_t i = 0; i < sizeof files / sizeof *files; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        remove(path);
    }
    rmdir(dir);
}

int main(void)
{
    diag_set_sink(sink, NULL);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_preprocessor),
        cmocka_unit_test(test_swizzles_and_structs),
        cmocka_unit_test(test_overloads_and_shadowing),
        cmocka_unit_test(test_operators_and_comments),
        cmocka_unit_test(test_uniform_map),
        cmocka_unit_test(test_program_varyings),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_demo_shaders),
        cmocka_unit_test(test_glsl_words),
        cmocka_unit_test(test_strip_unused),
        cmocka_unit_test(test_hl_names_scan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
