/* song_text: the song's text form (docs/song.md) read into the engine's song model
 * (engine/song.h), hot reload, lookups by name, and the compact binary form the export
 * writes (the release's synth reads it, engine/synth.c). The editor's only. */
#ifndef HL_SONG_TEXT_H
#define HL_SONG_TEXT_H

#include <stddef.h>
#include <stdint.h>
#include "song.h"

/* Parses song text (docs/song.md). Every problem goes to diag as "path:line: error: ..."
 * (or warning); good lines are applied and bad ones skipped. Returns the number of errors:
 * use the song only when it is 0. text needs no NUL; len 0 is an (empty-file) error. */
int song_parse(song *out, const char *path, const char *text, size_t len);

/* Hot reload: parses into a temporary and replaces *cur only when there are no errors, so
 * a bad save keeps the last good song. Returns the number of errors. A synth playing *cur
 * must be synth_init'ed again after a successful reload. */
int song_reload(song *cur, const char *path, const char *text, size_t len);

/* The same from a file; a file that cannot be read is one error. The engine does no file I/O:
 * this one is the host's (editor/sound/song_file.c). */
int song_load_file(song *out, const char *path);

double song_length_seconds(const song *s);
int song_find_instr(const song *s, const char *name);     /* -1 when absent */
int song_find_pattern(const song *s, const char *name);   /* -1 when absent */
/* the parameter named `name` in an instrument row (master 0) or the master row (master 1),
 * SP_NONE if none */
song_param song_param_by_name(const char *name, int master);

/* The compact form the release embeds (engine/song.h reads it back): no names, no line
 * numbers. Returns the size written, or the size needed when cap is too small (nothing
 * written then). */
size_t song_to_binary(const song *s, uint8_t *buf, size_t cap);

#endif
