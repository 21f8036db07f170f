/* link_map: the "by object" half of the size report. Which object file of the player each
 * byte of demo.raw.exe's code and constants came from, read from the link map
 * (demo.raw.map) and the COFF section tables of the objects compiled for the link. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "export_internal.h"
#include "platform/fsio.h"

/* With link-time optimization most of the player comes out of one object of the compiler's
 * (/tmp/cc....ltrans0.ltrans.o). Its sections are named for their functions (-ffunction-sections;
 * some variables get named sections too), and each object compiled for the link names its own in
 * its section table (-ffat-lto-objects keeps them there): a section of the link goes to the
 * object that has its name. Static names that several objects have come out numbered in the
 * order of the link (each scene's draw: draw.lto_priv.0 is the first scene's, ...). */
typedef struct sec_owner {
    char name[64]; /* "build_geometry" of ".text$build_geometry.part.0" */
    int obj;       /* index into export_sizes.obj */
} sec_owner;

/* the name in a section's name, and its .lto_priv number (0 if none) */
static int sec_key(const char *sec, char *key, size_t cap)
{
    const char *d = strchr(sec, '$'), *priv;
    snprintf(key, cap, "%.*s", d ? (int)strcspn(d + 1, ".") : 0, d ? d + 1 : "");
    return d && (priv = strstr(d, ".lto_priv.")) ? atoi(priv + 10) : 0;
}

static int obj_index(export_sizes *s, const char *name)
{
    int i = 0;
    while (i < s->nobj && strcmp(s->obj[i].name, name))
        i++;
    if (i == s->nobj) {
        if (s->nobj == (int)(sizeof s->obj / sizeof s->obj[0]))
            return -1;
        snprintf(s->obj[s->nobj++].name, sizeof s->obj[0].name, "%s", name);
    }
    return i;
}

/* the names of a COFF object's sections, once each, into own[n..cap) for object index obj */
static int coff_sections(const char *path, int obj, sec_owner *own, int n, int cap)
{
    size_t len = 0;
    uint8_t *f = (uint8_t *)fsio_read(NULL, path, &len);
    uint32_t nsec = f && len >= 20 ? pack_le(f + 2, 2) : 0; /* the COFF header, then the section table */
    uint32_t strtab = nsec ? pack_le(f + 8, 4) + 18 * pack_le(f + 12, 4) : 0; /* after the symbols */
    for (uint32_t i = 0, first = (uint32_t)n; i < nsec; i++) {
        size_t h = 20 + pack_le(f + 16, 2) + 40 * (size_t)i;
        char name[256] = "", key[64];
        if (h + 40 > len)
            break;
        if (f[h] == '/') { /* "/123": a long name at that offset in the string table */
            char digits[8];
            snprintf(digits, sizeof digits, "%.7s", (const char *)f + h + 1);
            size_t at = strtab + (size_t)strtoul(digits, NULL, 10);
            if (at < len)
                snprintf(name, sizeof name, "%.*s", (int)strnlen((const char *)f + at, len - at), f + at);
        } else
            snprintf(name, sizeof name, "%.8s", (const char *)f + h);
        sec_key(name, key, sizeof key);
        uint32_t k = first;
        while (k < (uint32_t)n && strcmp(own[k].name, key))
            k++;
        if (key[0] && k == (uint32_t)n && n < cap) {
            snprintf(own[n].name, sizeof own[n].name, "%s", key);
            own[n++].obj = obj;
        }
    }
    free(f);
    return n;
}

void ex_by_object(exporter *x, const pack_image *im, const float *cost, export_sizes *s)
{
    char path[PATH_MAX + 16], line[PATH_MAX + 128], sec[256] = "";
    enum { OWNERS = 4096 };
    sec_owner *own = malloc(OWNERS * sizeof *own);
    int nown = 0;
    snprintf(path, sizeof path, "%s/demo.raw.map", x->out);
    FILE *f = fopen(path, "r");
    while (f && fgets(line, sizeof line, f)) {
        char a[256], file[PATH_MAX];
        unsigned long long addr, size;
        int k; /* fields read from the line */
        const char *o;
        /* the objects compiled for the link (listed before the sections): their sections' names */
        if (sscanf(line, "LOAD %4095s", file) == 1) {
            if (own && (o = strstr(file, "/obj/win32/"))) {
                char obj[PATH_MAX + 16];
                snprintf(obj, sizeof obj, "%s%s", x->out, o);
                snprintf(a, sizeof a, "%.*s", (int)(strlen(o + 11) - 2), o + 11);
                int i = obj_index(s, a);
                if (i >= 0)
                    nown = coff_sections(obj, i, own, nown, OWNERS);
            }
            continue;
        }
        if (sec[0] && sscanf(line, " 0x%llx 0x%llx %4095s", &addr, &size, file) == 3) /* the rest of a long one */
            snprintf(a, sizeof a, "%s", sec);
        else if ((k = sscanf(line, " %255s 0x%llx 0x%llx %4095s", a, &addr, &size, file)) == 1 && a[0] == '.') {
            snprintf(sec, sizeof sec, "%s", a); /* a long name: the rest is on the next line */
            continue;
        } else if (k != 4) {
            sec[0] = 0;
            continue;
        }
        sec[0] = 0;
        if ((strncmp(a, ".text", 5) && strncmp(a, ".rdata", 6) && strncmp(a, ".data", 5)) || !size ||
            addr < im->base + im->first || addr + size > im->base + im->first + im->size)
            continue;
        /* build/release/obj/win32/engine/synth.o -> engine/synth; libgcc.a(...) -> libgcc; the
         * link-time optimizer's object by section name, else "shared constants" (its pool of
         * float and string constants, and the rare function no object names) */
        char name[48], key[64];
        const char *lib = strrchr(file, '/');
        int i = -1;
        o = strstr(file, "/obj/win32/");
        if (strstr(file, ".ltrans")) {
            int nth = sec_key(a, key, sizeof key);
            for (int j = 0; key[0] && i < 0 && j < nown; j++)
                if (!strcmp(own[j].name, key) && nth-- == 0)
                    i = own[j].obj;
            snprintf(name, sizeof name, "%s", i >= 0 ? s->obj[i].name : "shared constants");
        } else if (o)
            snprintf(name, sizeof name, "%.*s", (int)(strlen(o + 11) - 2), o + 11);
        else if (strstr(file, "frozen."))
            snprintf(name, sizeof name, "frozen data");
        else
            snprintf(name, sizeof name, "%.*s", (int)strcspn(lib ? lib + 1 : file, ".("), lib ? lib + 1 : file);
        if ((i = obj_index(s, name)) < 0)
            continue;
        double bits = 0;
        for (size_t b = (size_t)(addr - im->base - im->first); b < (size_t)(addr + size - im->base - im->first); b++)
            bits += cost[b];
        s->obj[i].linked += (long)size;
        s->obj[i].packed += lround(bits / 8);
    }
    if (f)
        fclose(f);
    free(own);
    int n = 0; /* objects the link kept nothing of (all inlined elsewhere) */
    for (int i = 0; i < s->nobj; i++)
        if (s->obj[i].linked)
            s->obj[n++] = s->obj[i];
    s->nobj = n;
}
