/* glsl: what hotloop knows of GLSL's text, in one place: its words (keywords, reserved
 * words, built-ins) and a lexer (identifiers, numbers, operators, comments, preprocessor
 * lines). The minifier, the export's unused-code pass and the parameter-name check use it. */
#ifndef HL_GLSL_H
#define HL_GLSL_H

#include <stddef.h>

/* ---- characters and words ---- */

static inline int glsl_ident_start(int c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
static inline int glsl_is_digit(int c) { return c >= '0' && c <= '9'; }
static inline int glsl_ident_char(int c) { return glsl_ident_start(c) || glsl_is_digit(c); }

/* 1 for a keyword, a type or a reserved word of GLSL 3.30 or a later version: a name no
 * declaration may have (a parameter, which names a uniform, included) */
int glsl_is_keyword(const char *s, size_t n);
/* 1 for every name a shader's own renaming must leave alone and never produce: the
 * keywords, the built-in functions, layout qualifier names, gl_* / GL_* and names with "__"
 * (the implementation's: __LINE__, __VERSION__) */
int glsl_is_word(const char *s, size_t n);

/* the length of the operator at s (GLSL's and the preprocessor's "##"), 0 if none */
int glsl_op_len(const char *s, size_t avail);
/* the length of the number at s (s[0] is a digit, or '.' then a digit), 0 if malformed */
size_t glsl_number_len(const char *s, size_t n);

/* ---- the lexer ---- */

/* GLSL_PP is the '#' that opens a preprocessor line, GLSL_PPEND its end (length 0, at the
 * newline or the end of the text); GLSL_STR a "string" and GLSL_OTHER any other character,
 * both only inside preprocessor lines */
enum { GLSL_IDENT = 1, GLSL_NUM, GLSL_OP, GLSL_PP, GLSL_PPEND, GLSL_STR, GLSL_OTHER };

typedef struct glsl_tok {
    const char *s; /* into the text lexed */
    int len;
    int kind;      /* GLSL_* */
    int line, col;
    int space;     /* whitespace or a comment before it */
    int pp;        /* inside a preprocessor line */
    int mark;      /* 0 from the lexer; the caller's, for its own passes */
} glsl_tok;

typedef struct glsl_lexer {
    glsl_tok *t;   /* malloc'd: free it */
    int n, cap;
    /* on a lexing error: where, and what ("unterminated comment"); msg empty when out of memory */
    int err_line, err_col;
    char err[64];
} glsl_lexer;

/* Appends the tokens of s[0, n) (comments and blanks dropped, line continuations joined) to
 * L->t. Returns 0, or -1 on malformed text or out of memory (L->err says which). */
int glsl_lex(glsl_lexer *L, const char *s, size_t n);

/* 1 when the token spells s */
int glsl_tok_is(const glsl_tok *t, const char *s);

#endif
