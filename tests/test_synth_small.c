/* test_synth_small: every synth test again on the release's code path (SYNTH_SMALL,
 * the scalar voice loop the -Os build takes), so the two paths cannot drift apart:
 * the same goldens, determinism and seek checks hold for both. */
#define SYNTH_SMALL 1
#include "../engine/synth.c"
#include "test_synth.c"
