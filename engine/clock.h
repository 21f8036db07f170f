/* clock: a monotonic millisecond clock supplied by the host (POSIX in the editor,
 * the Win32 player its own), used only to measure, never to decide what is drawn. */
#ifndef HL_CLOCK_H
#define HL_CLOCK_H
double clock_ms(void);
#endif
