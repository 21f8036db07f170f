/* build: the export's sixth step. Builds both players from frozen.c through make
 * (player/player.mk): demo.exe for Win32, packed by this very program, and demo for Linux. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "diag.h"
#include "export_internal.h"

int ex_build_players(exporter *x)
{
    if (strchr(x->out, '\'') || strchr(x->o->src_root, '\'')) {
        diag_error(NULL, 0, "the export paths may not contain a quote");
        return -1;
    }
    /* the players are packed by this very program */
    char self[PATH_MAX] = "", cmd[4 * PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0 || strchr(self, '\'')) {
        diag_error(NULL, 0, "cannot find its own path to pack the players");
        return -1;
    }
    self[n] = 0;
    snprintf(cmd, sizeof cmd, "make -C '%s' --no-print-directory -s players RELEASE='%s' PACKER='%s' PACKFLAGS='%s' >&2",
             x->o->src_root, x->out, self, x->o->best ? "--best" : "");
    if (system(cmd) != 0) {
        diag_error(NULL, 0, "building the players failed (above)");
        return -1;
    }
    return 0;
}
