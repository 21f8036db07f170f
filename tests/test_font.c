/* test_font: the built-in stroke font and its extruded text meshes: glyph coverage,
 * well-formed flat-shaded triangles, closed solids, metrics, alignment, and glyphs
 * that look distinct (compared as rasterised front faces). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "font.h"

static const char REQUIRED[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 .,:;!?-+='\"/()&#";

typedef struct box3 { vec3 lo, hi; } box3;

static mesh_data build(const char *text, const font_desc *d)
{
    mesh_data m = { 0 };
    assert_int_equal(font_text_mesh(&m, text, d), 0);
    return m;
}

static void drop(mesh_data *m)
{
    free(m->v);
    free(m->idx);
    memset(m, 0, sizeof *m);
}

static box3 bounds(const mesh_data *m)
{
    box3 b = { v3(1e30f, 1e30f, 1e30f), v3(-1e30f, -1e30f, -1e30f) };
    for (int i = 0; i < m->nv; i++) {
        vec3 p = m->v[i].pos;
        b.lo = v3(m_min(b.lo.x, p.x), m_min(b.lo.y, p.y), m_min(b.lo.z, p.z));
        b.hi = v3(m_max(b.hi.x, p.x), m_max(b.hi.y, p.y), m_max(b.hi.z, p.z));
    }
    return b;
}

static int grid_width(int ch)
{
    font_stroke st[8];
    int n = font_glyph_strokes(ch, st, 8), w = 0;
    for (int k = 0; k < n; k++)
        for (int i = 0; i < st[k].n; i++)
            if (st[k].x[i] > w)
                w = st[k].x[i];
    return w;
}

static void near(float a, float b, float tol)
{
    if (m_abs(a - b) > tol)
        fail_msg("%.7f != %.7f (tolerance %g)", (double)a, (double)b, (double)tol);
}

static void test_required_glyphs(void **state)
{
    (void)state;
    for (const char *c = REQUIRED; *c; c++) {
        assert_true(font_has_glyph(*c));
        font_stroke st[8];
        int n = font_glyph_strokes(*c, st, 8);
        assert_in_range(n, *c == ' ' ? 0 : 1, 8);
        for (int k = 0; k < n; k++) {
            assert_in_range(st[k].n, 1, FONT_STROKE_POINTS);
            for (int i = 0; i < st[k].n; i++) {
                assert_in_range(st[k].y[i], 0, FONT_GRID);
                assert_in_range(st[k].x[i], 0, 14);
                if (i > 0)
                    assert_false(st[k].x[i] == st[k].x[i - 1] && st[k].y[i] == st[k].y[i - 1]);
            }
        }
        char s[2] = { *c, 0 };
        mesh_data m = build(s, NULL);
        if (*c == ' ') {
            assert_int_equal(m.nv, 0);
            assert_true(font_text_width(s, NULL) > 0.1f);
        } else {
            assert_true(m.nv > 0 && m.ni > 0);
            assert_int_equal(m.ni % 3, 0);
        }
        drop(&m);
    }
}

/* indices in range, no degenerate triangle, normals unit and agreeing with the
 * winding, and every face flat: front +z, back -z, sides in the xy plane */
static void check_triangles(const mesh_data *m, float size)
{
    assert_int_equal(m->ni % 3, 0);
    for (int t = 0; t < m->ni; t += 3) {
        for (int k = 0; k < 3; k++)
            assert_in_range(m->idx[t + k], 0, (uint32_t)m->nv - 1);
        const mesh_vertex *a = &m->v[m->idx[t]], *b = &m->v[m->idx[t + 1]], *c = &m->v[m->idx[t + 2]];
        vec3 cr = v3_cross(v3_sub(b->pos, a->pos), v3_sub(c->pos, a->pos));
        float l = v3_len(cr);
        assert_true(l > 1e-7f * size * size);
        for (int k = 0; k < 3; k++) {
            const mesh_vertex *v = &m->v[m->idx[t + k]];
            near(v3_len(v->normal), 1.0f, 1e-5f);
            assert_true(v3_dot(v3_scale(cr, 1.0f / l), v->normal) > 0.999f);
            assert_memory_equal(&v->pos, &v->pos2, sizeof v->pos);
            assert_memory_equal(&v->normal, &v->normal2, sizeof v->normal);
        }
        vec3 n = a->normal;
        assert_true(m_abs(n.z) == 1.0f || n.z == 0.0f);
    }
}

static void test_triangles(void **state)
{
    (void)state;
    mesh_data m = build(REQUIRED, NULL);
    check_triangles(&m, 1.0f);
    drop(&m);
    font_desc d = { .size = 3.0f, .thickness = 0.3f, .depth = 0.05f, .spacing = 0.02f, .align = FONT_ALIGN_CENTER };
    m = build(REQUIRED, &d);
    check_triangles(&m, 3.0f);
    drop(&m);
    d = (font_desc){ .size = 0.25f, .thickness = 0.04f, .depth = 1.0f };
    m = build("HOTLOOP 2011 THE END @", &d);
    check_triangles(&m, 0.25f);
    drop(&m);
}

/* Each glyph is a closed solid: the area-weighted normals of a closed surface sum
 * to zero, which fails for a missing or misoriented side, front or back face. */
static void test_closed_solids(void **state)
{
    (void)state;
    for (const char *c = REQUIRED; *c; c++) {
        char s[2] = { *c, 0 };
        mesh_data m = build(s, NULL);
        vec3 sum = v3(0, 0, 0);
        float total = 0.0f;
        for (int t = 0; t < m.ni; t += 3) {
            vec3 a = m.v[m.idx[t]].pos, b = m.v[m.idx[t + 1]].pos, cc = m.v[m.idx[t + 2]].pos;
            vec3 cr = v3_cross(v3_sub(b, a), v3_sub(cc, a));
            sum = v3_add(sum, cr);
            total += v3_len(cr);
        }
        if (v3_len(sum) > 1e-4f * (total + 1e-6f))
            fail_msg("'%c' is not closed: area vector (%g %g %g)", *c, (double)sum.x, (double)sum.y, (double)sum.z);
        drop(&m);
    }
}

/* The ink of each glyph stays in its box [0, width] x [0, size] x [-depth/2, depth/2],
 * where width = grid width * grid + thickness; letters and digits fill it. */
static void test_glyph_bounds(void **state)
{
    (void)state;
    const font_desc descs[2] = { { 0 }, { .size = 2.0f, .thickness = 0.25f, .depth = 0.5f, .spacing = 0.4f } };
    for (int di = 0; di < 2; di++) {
        const font_desc *d = &descs[di];
        float size = d->size > 0 ? d->size : 1.0f, t = (d->thickness > 0 ? d->thickness : 0.12f) * size;
        float depth = (d->depth > 0 ? d->depth : 0.2f) * size, sp = (d->spacing > 0 ? d->spacing : 0.15f) * size;
        float grid = (size - t) / FONT_GRID, eps = 1e-4f * size;
        for (const char *c = REQUIRED; *c; c++) {
            if (*c == ' ')
                continue;
            char s[2] = { *c, 0 }, s2[3] = { *c, *c, 0 };
            float w = grid_width(*c) * grid + t;
            near(font_text_width(s, d), w, eps);
            near(font_text_width(s2, d) - w, w + sp, eps); /* advance = width + spacing */
            mesh_data m = build(s, d);
            box3 b = bounds(&m);
            assert_true(b.lo.x >= -eps && b.hi.x <= w + eps);
            assert_true(b.lo.y >= -eps && b.hi.y <= size + eps);
            near(b.lo.z, -0.5f * depth, eps);
            near(b.hi.z, 0.5f * depth, eps);
            if ((*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9')) {
                near(b.lo.x, 0.0f, eps);
                near(b.hi.x, w, eps);
                near(b.lo.y, 0.0f, eps);
                near(b.hi.y, size, eps);
            }
            drop(&m);
        }
    }
}

static void test_width(void **state)
{
    (void)state;
    const char *text = "HOTLOOP2011THEEND";
    font_desc d = { .size = 2.5f, .thickness = 0.2f, .spacing = 0.3f };
    float t = 0.2f * 2.5f, grid = (2.5f - t) / FONT_GRID, sp = 0.3f * 2.5f;
    float prev = 0.0f, expect = -sp;
    char buf[32];
    assert_true(font_text_width("", &d) == 0.0f);
    assert_true(font_text_width(NULL, &d) == 0.0f);
    for (size_t n = 1; n <= strlen(text); n++) {
        memcpy(buf, text, n);
        buf[n] = 0;
        float w = font_text_width(buf, &d);
        assert_true(w > prev);
        expect += grid_width(text[n - 1]) * grid + t + sp;
        near(w, expect, 1e-4f);
        prev = w;
    }
    /* the mesh spans exactly that width when both ends are full-width glyphs */
    const char *s = "HOTLOOP 2011 THE END";
    mesh_data m = build(s, &d);
    box3 b = bounds(&m);
    near(b.lo.x, 0.0f, 1e-4f);
    near(b.hi.x, font_text_width(s, &d), 1e-4f);
    drop(&m);
    /* a space widens the text but adds no geometry */
    assert_true(font_text_width("A B", &d) > font_text_width("AB", &d) + sp);
    mesh_data a = build("AB", &d), ab = build("A B", &d);
    assert_int_equal(a.nv, ab.nv);
    drop(&a);
    drop(&ab);
}

static void test_align(void **state)
{
    (void)state;
    const char *s = "HOTLOOP 2011 THE END";
    for (int al = FONT_ALIGN_LEFT; al < FONT_ALIGN_COUNT; al++) {
        font_desc d = { .size = 1.5f, .align = (font_align)al };
        float w = font_text_width(s, &d);
        mesh_data m = build(s, &d);
        box3 b = bounds(&m);
        float lo = al == FONT_ALIGN_LEFT ? 0.0f : (al == FONT_ALIGN_CENTER ? -0.5f * w : -w);
        near(b.lo.x, lo, 1e-4f);
        near(b.hi.x, lo + w, 1e-4f);
        if (al == FONT_ALIGN_CENTER)
            near(b.lo.x, -b.hi.x, 1e-4f);
        /* u runs 0..1 across the text, v is the height over the cap height */
        float umin = 1e30f, umax = -1e30f;
        for (int i = 0; i < m.nv; i++) {
            umin = m_min(umin, m.v[i].uv.x);
            umax = m_max(umax, m.v[i].uv.x);
            near(m.v[i].uv.x, (m.v[i].pos.x - lo) / w, 1e-5f);
            near(m.v[i].uv.y, m.v[i].pos.y / 1.5f, 1e-5f);
        }
        near(umin, 0.0f, 1e-5f);
        near(umax, 1.0f, 1e-5f);
        drop(&m);
    }
}

static void test_lowercase(void **state)
{
    (void)state;
    mesh_data lo = build("the quick brown fox jumps over the lazy dog", NULL);
    mesh_data up = build("THE QUICK BROWN FOX JUMPS OVER THE LAZY DOG", NULL);
    assert_int_equal(lo.nv, up.nv);
    assert_int_equal(lo.ni, up.ni);
    assert_memory_equal(lo.v, up.v, (size_t)lo.nv * sizeof *lo.v);
    assert_memory_equal(lo.idx, up.idx, (size_t)lo.ni * sizeof *lo.idx);
    drop(&lo);
    drop(&up);
    for (int c = 'a'; c <= 'z'; c++) {
        font_stroke a[8], b[8];
        memset(a, 0, sizeof a);
        memset(b, 0, sizeof b);
        assert_true(font_has_glyph(c));
        int na = font_glyph_strokes(c, a, 8), nb = font_glyph_strokes(c - 'a' + 'A', b, 8);
        assert_int_equal(na, nb);
        assert_memory_equal(a, b, sizeof a);
    }
}

static void test_unknown(void **state)
{
    (void)state;
    const char *unknown = "@~*\n\t";
    for (const char *c = unknown; *c; c++) {
        assert_false(font_has_glyph(*c));
        font_stroke st[8];
        assert_int_equal(font_glyph_strokes(*c, st, 8), -1);
    }
    assert_false(font_has_glyph(0));
    assert_false(font_has_glyph(-1));
    assert_false(font_has_glyph(300));
    /* an unknown character draws a box, and a multi-byte UTF-8 one a single box */
    mesh_data at = build("@", NULL), e = build("\xc3\xa9", NULL), none = build("", NULL);
    assert_true(at.nv > 0);
    assert_int_equal(none.nv, 0);
    assert_int_equal(at.nv, e.nv);
    assert_memory_equal(at.v, e.v, (size_t)at.nv * sizeof *at.v);
    near(font_text_width("A\xc3\xa9" "B", NULL), font_text_width("A@B", NULL), 1e-6f);
    assert_true(font_text_width("A@B", NULL) > font_text_width("AB", NULL));
    drop(&at);
    drop(&e);
    drop(&none);
}

static void test_append(void **state)
{
    (void)state;
    mesh_data m = build("HOT", NULL);
    int nv0 = m.nv, ni0 = m.ni;
    mesh_vertex first = m.v[0];
    uint32_t first_idx = m.idx[0];
    assert_int_equal(font_text_mesh(&m, "LOOP", &(font_desc){ .align = FONT_ALIGN_RIGHT }), 0);
    mesh_data loop = build("LOOP", &(font_desc){ .align = FONT_ALIGN_RIGHT });
    assert_int_equal(m.nv, nv0 + loop.nv);
    assert_int_equal(m.ni, ni0 + loop.ni);
    assert_true(m.cap_v >= m.nv && m.cap_i >= m.ni);
    assert_memory_equal(&m.v[0], &first, sizeof first);
    assert_int_equal(m.idx[0], first_idx);
    for (int i = 0; i < loop.ni; i++)
        assert_int_equal(m.idx[ni0 + i], loop.idx[i] + (uint32_t)nv0);
    assert_memory_equal(&m.v[nv0], loop.v, (size_t)loop.nv * sizeof *loop.v);
    drop(&m);
    drop(&loop);
}

/* ---- rasterised front faces ---- */

#define RES 48           /* samples per cap height */
#define RW (RES + 8)     /* raster covers x, y in [-4, RES + 4) samples */

static int covered(const mesh_data *m, float x, float y)
{
    for (int t = 0; t < m->ni; t += 3) {
        const mesh_vertex *a = &m->v[m->idx[t]], *b = &m->v[m->idx[t + 1]], *c = &m->v[m->idx[t + 2]];
        if (a->normal.z < 0.5f)
            continue;
        float e0 = (b->pos.x - a->pos.x) * (y - a->pos.y) - (b->pos.y - a->pos.y) * (x - a->pos.x);
        float e1 = (c->pos.x - b->pos.x) * (y - b->pos.y) - (c->pos.y - b->pos.y) * (x - b->pos.x);
        float e2 = (a->pos.x - c->pos.x) * (y - c->pos.y) - (a->pos.y - c->pos.y) * (x - c->pos.x);
        if (e0 >= 0 && e1 >= 0 && e2 >= 0)
            return 1;
    }
    return 0;
}

static void raster(int ch, unsigned char *img)
{
    char s[2] = { (char)ch, 0 };
    mesh_data m = build(s, NULL);
    for (int j = 0; j < RW; j++)
        for (int i = 0; i < RW; i++)
            img[j * RW + i] = (unsigned char)covered(&m, (i - 4 + 0.5f) / RES, (j - 4 + 0.5f) / RES);
    drop(&m);
}

/* background regions not connected to the outside: the counters of a glyph */
static int count_holes(unsigned char *img)
{
    static int stack[RW * RW];
    int holes = -1; /* the first region filled is the outside */
    for (int start = 0; start < RW * RW; start++) {
        if (img[start])
            continue;
        holes++;
        int sp = 0;
        stack[sp++] = start;
        img[start] = 2;
        while (sp > 0) {
            int p = stack[--sp], x = p % RW, y = p / RW;
            const int nb[4][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } };
            for (int k = 0; k < 4; k++) {
                int nx = x + nb[k][0], ny = y + nb[k][1];
                if (nx >= 0 && ny >= 0 && nx < RW && ny < RW && !img[ny * RW + nx]) {
                    img[ny * RW + nx] = 2;
                    stack[sp++] = ny * RW + nx;
                }
            }
        }
    }
    return holes;
}

/* Closed shapes stay closed (no gaps at joints) and nothing else encloses a
 * stray counter (no notches between strokes). */
static void test_counters(void **state)
{
    (void)state;
    static const char *two = "B8", *one = "ADOPQR0469#";
    static unsigned char img[RW * RW];
    for (const char *c = REQUIRED; *c; c++) {
        if (*c == '&')
            continue; /* its loops cross: no single right answer */
        int expect = strchr(two, *c) ? 2 : (strchr(one, *c) ? 1 : 0);
        raster(*c, img);
        int holes = count_holes(img);
        if (holes != expect)
            fail_msg("'%c' has %d counters, expected %d", *c, holes, expect);
    }
}

/* No two glyphs (the box for unknown characters included) look alike: their
 * front faces differ by at least half a dot (a square of stroke width; ',' and ';'
 * differ by one dot), and their strokes differ. */
static void test_distinct(void **state)
{
    (void)state;
    static char set[sizeof REQUIRED + 1];
    static unsigned char img[sizeof REQUIRED + 1][RW * RW];
    const int dot = (int)(0.12f * RES * 0.12f * RES);
    int n = 0;
    for (const char *c = REQUIRED; *c; c++)
        if (*c != ' ')
            set[n++] = *c;
    set[n++] = '@';
    for (int i = 0; i < n; i++)
        raster(set[i], img[i]);
    for (int i = 0; i < n; i++) {
        for (int j = i + 1; j < n; j++) {
            int diff = 0;
            for (int k = 0; k < RW * RW; k++)
                diff += img[i][k] != img[j][k];
            if (diff < dot / 2)
                fail_msg("'%c' and '%c' differ in only %d samples", set[i], set[j], diff);
            font_stroke a[8], b[8];
            memset(a, 0, sizeof a);
            memset(b, 0, sizeof b);
            int na = font_glyph_strokes(set[i], a, 8), nb = font_glyph_strokes(set[j], b, 8);
            assert_false(na == nb && memcmp(a, b, sizeof a) == 0);
        }
    }
}

static void test_data_size(void **state)
{
    (void)state;
    assert_true(font_data_bytes() > sizeof REQUIRED);
    assert_true(font_data_bytes() < 2048);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_required_glyphs),
        cmocka_unit_test(test_triangles),
        cmocka_unit_test(test_closed_solids),
        cmocka_unit_test(test_glyph_bounds),
        cmocka_unit_test(test_width),
        cmocka_unit_test(test_align),
        cmocka_unit_test(test_lowercase),
        cmocka_unit_test(test_unknown),
        cmocka_unit_test(test_append),
        cmocka_unit_test(test_counters),
        cmocka_unit_test(test_distinct),
        cmocka_unit_test(test_data_size),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
