/* midi_import: a Standard MIDI File (from any sequencer) turned into song text (docs/song.md),
 * read with libsmf. Each MIDI channel becomes an instrument with a starting patch picked from
 * its General MIDI program; the drum channel (10) becomes kick, snare, hat, ohat and crash.
 * Notes are quantised to 16ths, cut into bar-long patterns (longer when the song would not fit
 * otherwise), repeated patterns shared, and placed in the arrangement. */
#ifndef HL_MIDI_IMPORT_H
#define HL_MIDI_IMPORT_H

#include <stdio.h>

/* Writes the song to out. Returns the number of errors (reported through diag, naming
 * mid_path); on errors nothing usable was written. Things the song form cannot keep (tempo
 * changes, pitch bends, controllers) are warnings. */
int midi_import(const char *mid_path, FILE *out);

#endif
