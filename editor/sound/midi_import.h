/* midi_import: a Standard MIDI File (from any sequencer) turned into song text (docs/song.md).
 * Each MIDI channel becomes an instrument with a starting patch picked from its General MIDI
 * program; the drum channel (10) becomes kick, snare, hat, ohat, crash and tom. Notes are
 * quantised to 16ths, cut into bar-long patterns (longer when the song would not fit
 * otherwise), repeated patterns shared, and placed in the arrangement. */
#ifndef HL_MIDI_IMPORT_H
#define HL_MIDI_IMPORT_H

#include <stdio.h>

/* Writes the song to out. Returns the number of errors (reported through diag, naming
 * mid_path); on errors nothing usable was written. A file that is no Standard MIDI File, or
 * whose chunks claim more bytes than it holds, is refused; anything else imports into a song
 * that parses, and what the song form cannot keep (tempo changes, pitch bends, controllers,
 * notes past the limits) is said in warnings, one line per kind. */
int midi_import(const char *mid_path, FILE *out);

#endif
