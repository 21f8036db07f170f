/* test_synth_x87: every synth test again on the release's code path as the release compiles
 * it, its float math on the x87 (the Makefile adds -mfpmath=387): the same samples, bit for
 * bit, as the SSE builds (test_same_samples_every_build). */
#define SYNTH_SMALL 1
#include "../engine/synth.c"
#if !SYNTH_X87
#error "test_synth_x87 needs -mfpmath=387 (on x86)"
#endif
#include "test_synth.c"
