/* font: the built-in stroke font and its extrusion into 3D text meshes.
 * Glyphs are polylines on a small integer grid (one byte per point), so the font
 * costs well under 1 KiB in the release and looks the same on every platform. */
#ifndef HL_FONT_H
#define HL_FONT_H

#include <stddef.h>
#include "mesh.h"

#define FONT_GRID 12          /* cap height of the design grid, in grid units */
#define FONT_STROKE_POINTS 16 /* most points in one stroke */

typedef enum font_align { FONT_ALIGN_LEFT = 0, FONT_ALIGN_CENTER, FONT_ALIGN_RIGHT, FONT_ALIGN_COUNT } font_align;

/* Zero fields take the defaults shown; a NULL desc means all defaults. */
typedef struct font_desc {
    float size;       /* cap height in world units, default 1 */
    float thickness;  /* stroke width as a fraction of size, default 0.12 (at most 0.5;
                         counters start to fill above about 0.2) */
    float depth;      /* extrusion depth as a fraction of size, default 0.2 */
    float spacing;    /* extra advance between glyphs as fraction of size, default 0.15 */
    font_align align; /* about x = 0: left edge, centre or right edge of the text there */
} font_desc;

/* Glyphs: A-Z, 0-9, space and . , : ; ! ? - + = ' " / ( ) & #; lowercase letters
 * use the uppercase glyphs. Any other byte draws a box the height of a capital
 * (UTF-8 continuation bytes are skipped, so one unknown character is one box). */
int font_has_glyph(int ch);

/* Width of the text from the left edge of its first glyph to the right edge of its
 * last: the sum of the glyph advances less one spacing. 0 for an empty string. */
float font_text_width(const char *text, const font_desc *d);

/* Appends the text as flat-shaded closed prisms, one per stroke segment (they
 * overlap where strokes cross, with identical coplanar faces): in the xy plane, baseline
 * y = 0, cap height y = size, from z = -depth/2 to +depth/2, front face normal +z.
 * uv: u = 0..1 across the text's width, v = y / size.
 * Returns 0, or -1 when out of memory (the mesh is then left as it was). */
int font_text_mesh(mesh_data *out, const char *text, const font_desc *d);

/* The outline of a glyph on the design grid (x right, y up, y in 0..FONT_GRID):
 * a stroke of one point is a square dot, a stroke that ends where it starts is a
 * closed loop. Writes at most max strokes; returns the stroke count (0 for space),
 * or -1 for a character without a glyph. */
typedef struct font_stroke {
    int n;
    unsigned char x[FONT_STROKE_POINTS], y[FONT_STROKE_POINTS];
} font_stroke;
int font_glyph_strokes(int ch, font_stroke *out, int max);

/* bytes of built-in font tables, so the size budget can be checked */
size_t font_data_bytes(void);

#endif
