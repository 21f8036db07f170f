/* hl_names: the names the player's C code passes to HL_NAME (engine/names.h), found by
 * scanning its sources. The release must have a define for each in frozen_names.h, and
 * no shader's short name may equal one that stays itself. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "export_internal.h"
#include "platform/fsio.h"
#include "text/glsl.h"
#include "text/path.h"

void ex_names_add(ex_names *l, const char *name, size_t len)
{
    for (int i = 0; i < l->n; i++)
        if (strlen(l->v[i]) == len && !strncmp(l->v[i], name, len))
            return;
    char **v = realloc(l->v, sizeof *v * (size_t)(l->n + 1));
    if (!v || !(v[l->n] = strndup(name, len))) {
        l->v = v ? v : l->v;
        l->oom = 1;
        return;
    }
    l->v = v;
    l->n++;
}

void ex_names_free(ex_names *l)
{
    for (int i = 0; i < l->n; i++)
        free(l->v[i]);
    free(l->v);
    l->v = NULL;
    l->n = 0;
}

/* a C source or header: NAME.c or NAME.h */
static int is_c_source(const char *name)
{
    size_t n = strlen(name);
    return n >= 3 && name[n - 2] == '.' && (name[n - 1] == 'c' || name[n - 1] == 'h');
}

/* depth: folders below the top, bounded so a tree of links cannot loop */
static void scan_dir(const char *base, ex_names *l, int depth)
{
    char path[PATH_MAX + 300];
    DIR *d = opendir(base);
    for (struct dirent *de; d && (de = readdir(d));) {
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", base, de->d_name);
        if (de->d_name[0] != '.' && depth < 16 && !lstat(path, &st) && S_ISDIR(st.st_mode)) {
            scan_dir(path, l, depth + 1);
            continue;
        }
        if (!is_c_source(de->d_name))
            continue;
        size_t len;
        char *t = fsio_read(NULL, path, &len);
        for (char *c = t; c && (c = strstr(c, "HL_NAME(")); c++) {
            c += 8;
            size_t k = 0;
            while (glsl_ident_char((unsigned char)c[k]))
                k++;
            if (k && c[k] == ')' && glsl_ident_start((unsigned char)c[0]))
                ex_names_add(l, c, k);
        }
        free(t);
    }
    if (d)
        closedir(d);
}

void ex_scan_hl_names(const char *dir, ex_names *l) { scan_dir(dir, l, 0); }

void ex_c_names(exporter *x, ex_names *l)
{
    static const char *const std[] = {
#define HL_STR(s) #s,
#define HL_U_STR(e, s) #s,
        HL_STD_UNIFORMS(HL_U_STR) HL_ATTRIBUTES(HL_STR)
#undef HL_U_STR
#undef HL_STR
    };
    for (size_t i = 0; i < sizeof std / sizeof std[0]; i++)
        ex_names_add(l, std[i], strlen(std[i]));
    for (int i = 0; i < x->proj.count; i++)
        for (int k = 0; k < x->ps[i].count; k++)
            ex_names_add(l, x->ps[i].items[k].name, strlen(x->ps[i].items[k].name));
    /* hotloop's own C (engine, players) and the project's scenes */
    static const char *const dirs[] = { "engine", "player" };
    for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        char base[PATH_MAX + 16];
        snprintf(base, sizeof base, "%s/%s", x->o->src_root, dirs[i]);
        ex_scan_hl_names(base, l);
    }
    char scenes[PATH_MAX + 16];
    path_join(scenes, sizeof scenes, x->root, "scenes");
    ex_scan_hl_names(scenes[0] ? scenes : "scenes", l);
}
