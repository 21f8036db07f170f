/* project_ini: parses the project file through the INI plumbing of params_ini.c. */
#include <stdlib.h>
#include <string.h>
#include "params_ini.h"
#include "project_ini.h"

enum { PSEC_NONE, PSEC_PROJECT, PSEC_SCENES };

typedef struct project_parser {
    params_ini_scan scan;
    project *out;
    int sec;
    int cap;
    int scenes_line;      /* line of the [scenes] header, 0 if none */
    int seen[4];          /* line where name, tempo, fade, song were set */
} project_parser;

static int project_section(params_ini_scan *s, const char *name, int line)
{
    project_parser *pp = s->user;
    char shown[48];
    if (strcmp(name, "project") == 0) {
        pp->sec = PSEC_PROJECT;
        return 1;
    }
    if (strcmp(name, "scenes") == 0) {
        pp->sec = PSEC_SCENES;
        if (!pp->scenes_line)
            pp->scenes_line = line;
        return 1;
    }
    params_ini_error(s, line, "unknown section [%s] (expected [project] or [scenes])",
                     params_shown(shown, sizeof shown, name));
    pp->sec = PSEC_NONE;
    return 0;
}

static void project_key(project_parser *pp, const char *name, const char *value, int line)
{
    static const char *const keys[4] = { "name", "tempo", "fade", "song" };
    params_ini_scan *s = &pp->scan;
    project *p = pp->out;
    char shown[48];
    int k = 0;
    while (k < 4 && strcmp(keys[k], name) != 0)
        k++;
    if (k == 4) {
        params_ini_error(s, line, "unknown key '%s' in [project] (expected name, tempo, fade or song)",
                         params_shown(shown, sizeof shown, name));
        return;
    }
    if (pp->seen[k])
        params_ini_warn(s, line, "'%s' was already set on line %d: this one counts", name, pp->seen[k]);
    if (k == 0) {
        size_t n = strlen(value);
        if (n >= sizeof p->name) {
            params_ini_warn(s, line, "the name is cut to %d characters", (int)sizeof p->name - 1);
            n = sizeof p->name - 1;
        }
        memcpy(p->name, value, n);
        p->name[n] = '\0';
        pp->seen[k] = line;
        return;
    }
    if (k == 3) {
        /* a path relative to the project directory; checked when the song is read */
        size_t n = strlen(value);
        if (n == 0 || n >= sizeof p->song || value[0] == '/' || strstr(value, "..")) {
            params_ini_error(s, line, "song: '%s' must be a path inside the project, at most %d characters",
                             params_shown(shown, sizeof shown, value), (int)sizeof p->song - 1);
            return;
        }
        memcpy(p->song, value, n + 1);
        p->song_line = line;
        pp->seen[k] = line;
        return;
    }
    float v;
    if (!params_parse_number(value, &v)) {
        params_ini_error(s, line, "%s: '%s' is not a number", name, params_shown(shown, sizeof shown, value));
        return;
    }
    if (k == 1 && !(v > 0.0f)) {
        params_ini_error(s, line, "tempo %g: beats per minute must be positive", (double)v);
        return;
    }
    if (k == 2 && !(v >= 0.0f)) {
        params_ini_error(s, line, "fade %g: seconds cannot be negative", (double)v);
        return;
    }
    *(k == 1 ? &p->tempo : &p->fade) = v;
    pp->seen[k] = line;
}

static void project_add_scene(project_parser *pp, const char *name, const char *value, int line)
{
    params_ini_scan *s = &pp->scan;
    project *p = pp->out;
    char shown[48];
    if (!params_is_identifier(name)) {
        params_ini_error(s, line, "bad scene name '%s': a C identifier of at most %d characters (it names "
                         "scenes/NAME.ini and the scene's code)", params_shown(shown, sizeof shown, name),
                         PROJECT_SCENE_NAME_MAX - 1);
        return;
    }
    for (int i = 0; i < p->count; i++)
        if (strcmp(p->scenes[i].name, name) == 0) {
            params_ini_error(s, line, "duplicate scene '%s' (first on line %d)", name, p->scenes[i].line);
            return;
        }
    /* "SECONDS" or "SECONDS CODE": CODE's C or shader under this scene's name */
    char num[64];
    const char *code = value;
    while (*code && *code != ' ' && *code != '\t')
        code++;
    size_t n = (size_t)(code - value);
    while (*code == ' ' || *code == '\t')
        code++;
    if (n >= sizeof num)
        n = sizeof num - 1;
    memcpy(num, value, n);
    num[n] = 0;
    float len;
    if (!params_parse_number(num, &len)) {
        params_ini_error(s, line, "scene '%s': length '%s' is not a number of seconds", name,
                         params_shown(shown, sizeof shown, num));
        return;
    }
    if (*code && !params_is_identifier(code)) {
        params_ini_error(s, line, "scene '%s': bad code name '%s' after the length: the name of another "
                         "scene's C or shader (scenes/CODE.c or shaders/CODE.frag)", name,
                         params_shown(shown, sizeof shown, code));
        return;
    }
    if (!(len > 0.0f)) {
        params_ini_error(s, line, "scene '%s': length %g must be positive", name, (double)len);
        return;
    }
    if (p->count == pp->cap) {
        int cap = pp->cap ? pp->cap * 2 : 8;
        project_scene *sc = realloc(p->scenes, sizeof *sc * (size_t)cap);
        if (!sc) {
            params_ini_error(s, line, "out of memory");
            s->stop = 1;
            return;
        }
        p->scenes = sc;
        pp->cap = cap;
    }
    project_scene *sc = &p->scenes[p->count++];
    memset(sc, 0, sizeof *sc);
    strcpy(sc->name, name);
    strcpy(sc->code, *code ? code : name);
    sc->length = len;
    sc->line = line;
}

static void project_entry(params_ini_scan *s, const char *name, const char *value, int line)
{
    project_parser *pp = s->user;
    if (pp->sec == PSEC_PROJECT)
        project_key(pp, name, value, line);
    else if (pp->sec == PSEC_SCENES)
        project_add_scene(pp, name, value, line);
}

int project_parse(project *out, const char *path, const char *text, size_t len)
{
    memset(out, 0, sizeof *out);
    project_parser pp = { .out = out };
    pp.scan.path = path;
    pp.scan.user = &pp;
    pp.scan.section = project_section;
    pp.scan.entry = project_entry;
    params_ini_scan_text(&pp.scan, text, len);
    if (out->count == 0 && !pp.scan.empty && !pp.scan.stop)
        params_ini_error(&pp.scan, pp.scenes_line ? pp.scenes_line : 1,
                         "no scenes: list them in [scenes] as NAME = SECONDS, in playing order");
    /* starts accumulate in float, so start + length of one scene is exactly the next start */
    float t = 0.0f;
    for (int i = 0; i < out->count; i++) {
        out->scenes[i].start = t;
        t += out->scenes[i].length;
    }
    out->length = t;
    return pp.scan.errors;
}

