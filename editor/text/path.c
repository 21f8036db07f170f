/* path: joining paths without a C library's help that could overflow. */
#include <string.h>
#include "path.h"

int path_join(char *out, size_t n, const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name), k = 0;
    if (n == 0)
        return 0;
    for (size_t i = 0; i < a && k + 1 < n; i++)
        out[k++] = dir[i];
    if (a && k + 1 < n)
        out[k++] = '/';
    for (size_t i = 0; i < b && k + 1 < n; i++)
        out[k++] = name[i];
    out[k] = 0;
    return a + (a ? 1 : 0) + b < n;
}
