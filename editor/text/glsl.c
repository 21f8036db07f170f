/* glsl: GLSL's words and a lexer for its text (glsl.h). Shared by the minifier
 * (editor/export/minify.c), the export's unused-code pass (editor/export/unused.c) and the
 * parameter-name rules (params_ini.c), so the three agree on what a name may be. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glsl.h"

/* ---- words ---- */

/* Keywords, types and reserved words of GLSL 3.30, plus later versions' keywords: no
 * declaration may have one of these names, and a short name never becomes one. Each word
 * between spaces, so a word is found as " word ". */
static const char *const glsl_keywords =
    " attribute const uniform varying layout centroid flat smooth noperspective break continue do for"
    " while switch case default if else in out inout float int void bool true false invariant discard"
    " return mat2 mat3 mat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 vec2 vec3"
    " vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 uint uvec2 uvec3 uvec4 lowp mediump highp precision"
    " sampler1D sampler2D sampler3D samplerCube sampler1DShadow sampler2DShadow samplerCubeShadow"
    " sampler1DArray sampler2DArray sampler1DArrayShadow sampler2DArrayShadow isampler1D isampler2D"
    " isampler3D isamplerCube isampler1DArray isampler2DArray usampler1D usampler2D usampler3D"
    " usamplerCube usampler1DArray usampler2DArray sampler2DRect sampler2DRectShadow isampler2DRect"
    " usampler2DRect samplerBuffer isamplerBuffer usamplerBuffer sampler2DMS isampler2DMS usampler2DMS"
    " sampler2DMSArray isampler2DMSArray usampler2DMSArray struct"
    /* reserved */
    " common partition active asm class union enum typedef template this packed goto inline noinline"
    " volatile public static extern external interface long short double half fixed unsigned superp"
    " input output hvec2 hvec3 hvec4 dvec2 dvec3 dvec4 fvec2 fvec3 fvec4 sampler3DRect filter image1D"
    " image2D image3D imageCube iimage1D iimage2D iimage3D iimageCube uimage1D uimage2D uimage3D"
    " uimageCube image1DArray image2DArray iimage1DArray iimage2DArray uimage1DArray uimage2DArray"
    " image1DShadow image2DShadow image1DArrayShadow image2DArrayShadow imageBuffer iimageBuffer"
    " uimageBuffer sizeof cast namespace using row_major"
    /* later versions */
    " patch sample subroutine buffer shared coherent restrict readonly writeonly atomic_uint precise"
    " dmat2 dmat3 dmat4 dmat2x2 dmat2x3 dmat2x4 dmat3x2 dmat3x3 dmat3x4 dmat4x2 dmat4x3 dmat4x4"
    " samplerCubeArray samplerCubeArrayShadow isamplerCubeArray usamplerCubeArray image2DRect"
    " iimage2DRect uimage2DRect imageCubeArray iimageCubeArray uimageCubeArray image2DMS iimage2DMS"
    " uimage2DMS image2DMSArray iimage2DMSArray uimage2DMSArray resource ";

/* What else a shader's renaming leaves alone: names with a meaning of their own where
 * they appear (layout qualifiers) and the built-in functions (a user function of that
 * name would be an overload, a variable would hide them). */
static const char *const glsl_others =
    /* layout qualifier names (also kept by position inside layout(...)) */
    " location index origin_upper_left pixel_center_integer points lines lines_adjacency triangles"
    " triangles_adjacency line_strip triangle_strip max_vertices invocations std140 column_major binding"
    " offset component"
    /* built-in functions */
    " radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2"
    " sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step"
    " smoothstep isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat length"
    " distance dot cross normalize ftransform faceforward reflect refract matrixCompMult outerProduct"
    " transpose determinant inverse lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual"
    " any all not textureSize texture textureProj textureLod textureOffset texelFetch texelFetchOffset"
    " textureProjOffset textureLodOffset textureProjLod textureProjLodOffset textureGrad"
    " textureGradOffset textureProjGrad textureProjGradOffset texture1D texture1DProj texture1DLod"
    " texture1DProjLod texture2D texture2DProj texture2DLod texture2DProjLod texture3D texture3DProj"
    " texture3DLod texture3DProjLod textureCube textureCubeLod shadow1D shadow2D shadow1DProj"
    " shadow2DProj shadow1DLod shadow2DLod shadow1DProjLod shadow2DProjLod dFdx dFdy fwidth noise1"
    " noise2 noise3 noise4 EmitVertex EndPrimitive"
    /* later versions' built-ins */
    " fma frexp ldexp packUnorm2x16 packSnorm2x16 packUnorm4x8 packSnorm4x8 unpackUnorm2x16"
    " unpackSnorm2x16 unpackUnorm4x8 unpackSnorm4x8 packDouble2x32 unpackDouble2x32 packHalf2x16"
    " unpackHalf2x16 uaddCarry usubBorrow umulExtended imulExtended bitfieldExtract bitfieldInsert"
    " bitfieldReverse bitCount findLSB findMSB textureQueryLod textureQueryLevels textureSamples"
    " textureGather textureGatherOffset textureGatherOffsets interpolateAtCentroid interpolateAtSample"
    " interpolateAtOffset EmitStreamVertex EndStreamPrimitive barrier memoryBarrier"
    " memoryBarrierAtomicCounter memoryBarrierBuffer memoryBarrierShared memoryBarrierImage"
    " groupMemoryBarrier imageLoad imageStore imageSize imageSamples imageAtomicAdd imageAtomicMin"
    " imageAtomicMax imageAtomicAnd imageAtomicOr imageAtomicXor imageAtomicExchange"
    " imageAtomicCompSwap atomicAdd atomicMin atomicMax atomicAnd atomicOr atomicXor atomicExchange"
    " atomicCompSwap atomicCounter atomicCounterIncrement atomicCounterDecrement dFdxFine dFdyFine"
    " dFdxCoarse dFdyCoarse fwidthFine fwidthCoarse ";

/* 1 when the list holds s[0, n) as a word */
static int in_list(const char *list, const char *s, size_t n)
{
    char key[64];
    if (n + 2 >= sizeof key)
        return 0;
    key[0] = ' ';
    memcpy(key + 1, s, n);
    key[n + 1] = ' ';
    key[n + 2] = 0;
    return strstr(list, key) != NULL;
}

int glsl_is_keyword(const char *s, size_t n) { return in_list(glsl_keywords, s, n); }

int glsl_is_word(const char *s, size_t n)
{
    if (n >= 3 && (strncmp(s, "gl_", 3) == 0 || strncmp(s, "GL_", 3) == 0))
        return 1;
    for (size_t i = 0; i + 1 < n; i++)
        if (s[i] == '_' && s[i + 1] == '_')
            return 1; /* reserved for the implementation (__LINE__, __VERSION__) */
    return in_list(glsl_keywords, s, n) || in_list(glsl_others, s, n);
}

/* ---- operators and numbers ---- */

static const char *const ops3[] = { "<<=", ">>=", NULL };
static const char *const ops2[] = { "++", "--", "&&", "||", "^^", "<<", ">>", "<=", ">=", "==", "!=",
                                    "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "##", NULL };
static const char ops1[] = "()[]{}.,;+-*/%&|^!~=<>?:#";

int glsl_op_len(const char *s, size_t avail)
{
    for (int i = 0; avail >= 3 && ops3[i]; i++)
        if (memcmp(s, ops3[i], 3) == 0)
            return 3;
    for (int i = 0; avail >= 2 && ops2[i]; i++)
        if (memcmp(s, ops2[i], 2) == 0)
            return 2;
    return avail >= 1 && s[0] && strchr(ops1, s[0]) ? 1 : 0;
}

static int is_xdigit(int c) { return glsl_is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

size_t glsl_number_len(const char *s, size_t n)
{
    size_t i = 0;
    if (n >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        i = 2;
        while (i < n && is_xdigit(s[i]))
            i++;
        if (i == 2)
            return 0;
        if (i < n && (s[i] == 'u' || s[i] == 'U'))
            i++;
    } else {
        int flt = 0;
        while (i < n && glsl_is_digit(s[i]))
            i++;
        if (i < n && s[i] == '.') {
            flt = 1;
            i++;
            while (i < n && glsl_is_digit(s[i]))
                i++;
        }
        if (i < n && (s[i] == 'e' || s[i] == 'E')) {
            flt = 1;
            i++;
            if (i < n && (s[i] == '+' || s[i] == '-'))
                i++;
            if (i >= n || !glsl_is_digit(s[i]))
                return 0;
            while (i < n && glsl_is_digit(s[i]))
                i++;
        }
        if (i < n && (s[i] == 'f' || s[i] == 'F') && flt)
            i++;
        else if (i + 1 < n && flt && (s[i] == 'l' || s[i] == 'L') && (s[i + 1] == 'f' || s[i + 1] == 'F'))
            i += 2;
        else if (i < n && (s[i] == 'u' || s[i] == 'U') && !flt)
            i++;
    }
    if (i < n && (glsl_ident_char(s[i]) || s[i] == '.'))
        return 0;
    return i;
}

/* ---- the lexer ---- */

static int push(glsl_lexer *L, int kind, const char *s, size_t len, int line, int col, int space, int pp)
{
    if (L->n == L->cap) {
        int cap = L->cap ? L->cap * 2 : 1024;
        glsl_tok *t = realloc(L->t, (size_t)cap * sizeof *t);
        if (!t)
            return -1;
        L->t = t;
        L->cap = cap;
    }
    L->t[L->n++] = (glsl_tok){ s, (int)len, kind, line, col, space, pp, 0 };
    return 0;
}

/* msg NULL: L->err holds the message already */
static int fail(glsl_lexer *L, int line, int col, const char *msg)
{
    L->err_line = line;
    L->err_col = col;
    if (msg)
        snprintf(L->err, sizeof L->err, "%s", msg);
    return -1;
}

int glsl_lex(glsl_lexer *L, const char *s, size_t n)
{
    size_t i = 0, bol = 0;
    int line = 1, space = 0, in_pp = 0, line_start = 1;
    L->err[0] = 0;
    while (i < n) {
        char c = s[i];
        int col = (int)(i - bol) + 1;
        if (c == '\n') {
            if (in_pp && push(L, GLSL_PPEND, s + i, 0, line, col, 0, 1))
                return -1;
            in_pp = 0;
            line_start = 1;
            space = 1;
            line++;
            bol = ++i;
            continue;
        }
        if (c == '\\' && (i + 1 < n && (s[i + 1] == '\n' || (s[i + 1] == '\r' && i + 2 < n && s[i + 2] == '\n')))) {
            i += s[i + 1] == '\n' ? 2 : 3;
            line++;
            bol = i;
            space = 1;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
            space = 1;
            i++;
            continue;
        }
        if (c == '/' && i + 1 < n && s[i + 1] == '/') {
            while (i < n && s[i] != '\n')
                i++;
            space = 1;
            continue;
        }
        if (c == '/' && i + 1 < n && s[i + 1] == '*') {
            size_t j = i + 2;
            while (j + 1 < n && !(s[j] == '*' && s[j + 1] == '/')) {
                if (s[j] == '\n') {
                    line++;
                    bol = j + 1;
                }
                j++;
            }
            if (j + 1 >= n)
                return fail(L, line, col, "unterminated comment");
            i = j + 2;
            space = 1;
            continue;
        }
        int kind = 0;
        size_t len = 0;
        if (c == '#' && line_start && !in_pp) {
            kind = GLSL_PP;
            len = 1;
            in_pp = 1;
        } else if (glsl_ident_start(c)) {
            kind = GLSL_IDENT;
            len = 1;
            while (i + len < n && glsl_ident_char(s[i + len]))
                len++;
        } else if (glsl_is_digit(c) || (c == '.' && i + 1 < n && glsl_is_digit(s[i + 1]))) {
            kind = GLSL_NUM;
            len = glsl_number_len(s + i, n - i);
            if (!len)
                return fail(L, line, col, "malformed number");
        } else if (c == '"' && in_pp) {
            len = 1;
            while (i + len < n && s[i + len] != '"' && (uint8_t)s[i + len] >= ' ' && s[i + len] != 127)
                len++;
            if (i + len >= n || s[i + len] != '"')
                return fail(L, line, col, "unterminated string");
            kind = GLSL_STR;
            len++;
        } else if ((len = (size_t)glsl_op_len(s + i, n - i)) != 0 && (c != '#' || in_pp)) {
            kind = GLSL_OP;
        } else if (in_pp && c > ' ' && c < 127) {
            kind = GLSL_OTHER;
            len = 1;
        } else {
            if (c > ' ' && c < 127)
                snprintf(L->err, sizeof L->err, "unexpected character '%c'", c);
            else
                snprintf(L->err, sizeof L->err, "unexpected byte 0x%02x", (unsigned)(uint8_t)c);
            return fail(L, line, col, NULL);
        }
        if (push(L, kind, s + i, len, line, col, space, in_pp))
            return -1;
        i += len;
        space = 0;
        line_start = 0;
    }
    if (in_pp && push(L, GLSL_PPEND, s + n, 0, line, (int)(n - bol) + 1, 0, 1))
        return -1;
    return 0;
}

int glsl_tok_is(const glsl_tok *t, const char *s)
{
    return (int)strlen(s) == t->len && memcmp(t->s, s, (size_t)t->len) == 0;
}
