/* crt_win32: the little of a C library the engine calls, for a release with no C
 * runtime: string and memory helpers, and malloc and friends over the process heap.
 * The string ops are `rep` instructions: a few bytes each. */
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#include <stddef.h>

void *memset(void *d, int c, size_t n);
void *memcpy(void *d, const void *s, size_t n);
void *memmove(void *d, const void *s, size_t n);
int memcmp(const void *a, const void *b, size_t n);
size_t strlen(const char *s);
int strcmp(const char *a, const char *b);
void *malloc(size_t n);
void *calloc(size_t n, size_t k);
void *realloc(void *p, size_t n);
void free(void *p);

void *memset(void *d, int c, size_t n)
{
    void *r = d;
    __asm__ volatile("rep stosb" : "+D"(d), "+c"(n) : "a"(c) : "memory");
    return r;
}

void *memcpy(void *d, const void *s, size_t n)
{
    void *r = d;
    __asm__ volatile("rep movsb" : "+D"(d), "+S"(s), "+c"(n) : : "memory");
    return r;
}

void *memmove(void *d, const void *s, size_t n)
{
    if ((const char *)d <= (const char *)s || (const char *)d >= (const char *)s + n)
        return memcpy(d, s, n);
    /* overlapping with d above s: copy from the end down */
    void *r = d;
    d = (char *)d + n - 1;
    s = (const char *)s + n - 1;
    __asm__ volatile("std\n\trep movsb\n\tcld" : "+D"(d), "+S"(s), "+c"(n) : : "memory");
    return r;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const unsigned char *p = a, *q = b;
    for (; n; n--, p++, q++)
        if (*p != *q)
            return *p - *q;
    return 0;
}

size_t strlen(const char *s)
{
    const char *e = s;
    while (*e)
        e++;
    return (size_t)(e - s);
}

int strcmp(const char *a, const char *b)
{
    while (*a && *a == *b)
        a++, b++;
    return (unsigned char)*a - (unsigned char)*b;
}

void *malloc(size_t n) { return HeapAlloc(GetProcessHeap(), 0, n); }
void *calloc(size_t n, size_t k) { return HeapAlloc(GetProcessHeap(), HEAP_ZERO_MEMORY, n * k); }
void free(void *p)
{
    if (p)
        HeapFree(GetProcessHeap(), 0, p);
}

void *realloc(void *p, size_t n)
{
    return p ? HeapReAlloc(GetProcessHeap(), 0, p, n) : malloc(n);
}
