# player.mk: the release players. The engine and the scenes are compiled a second time
# with -DHL_PLAYER (editor-only code out: no parser, no file I/O, no messages), around the
# one frozen.c that `hotloop export` writes into $(RELEASE). Included from the Makefile;
# the export runs `make players RELEASE=DIR`.
RELEASE ?= $(BUILD)/release

PLAYER_SRC := $(addprefix engine/,gl.c hlmath.c mesh.c noise.c params.c physics.c sim.c font.c spline.c \
              synth.c scene.c program.c demo.c project.c) $(SCENE_SRC)

# --- Win32: i686, -Os, no C runtime (docs/export.md has what each flag saves)
WIN_CC      ?= i686-w64-mingw32-gcc
WIN_CFLAGS  := -std=c11 -Os -DHL_PLAYER -Iengine -Wall -Wextra -Wshadow -Wno-unused-parameter $(WERROR) \
               -msse2 -mfpmath=sse -fno-math-errno -ffunction-sections -fno-asynchronous-unwind-tables \
               -fno-unwind-tables -fno-stack-protector -fno-ident -mno-stack-arg-probe -fomit-frame-pointer \
               -MMD -MP
# the whole stack committed up front: without stack probes a big frame must not skip the guard page
WIN_LDFLAGS := -nostdlib -nostartfiles -Wl,-e,_entry -s -Wl,--gc-sections -Wl,--subsystem,windows \
               -Wl,--disable-reloc-section -Wl,--no-insert-timestamp -Wl,--disable-dynamicbase \
               -Xlinker --stack -Xlinker 0x200000,0x200000
WIN_LIBS    := -lopengl32 -lwinmm -lgdi32 -luser32 -lkernel32 -lgcc
WIN_OBJ     := $(patsubst %.c,$(BUILD)/player/win32/%.o,$(PLAYER_SRC) player/win32_main.c player/crt_win32.c)

$(BUILD)/player/win32/%.o: %.c
	@mkdir -p $(dir $@)
	$(WIN_CC) $(WIN_CFLAGS) -c $< -o $@

# its own memset and memcpy: keep gcc from turning their loops back into calls to themselves
$(BUILD)/player/win32/player/crt_win32.o: WIN_CFLAGS += -fno-tree-loop-distribute-patterns -fno-builtin

$(RELEASE)/frozen.win32.o: $(RELEASE)/frozen.c engine/frozen.h
	$(WIN_CC) $(WIN_CFLAGS) -c $< -o $@

$(RELEASE)/demo.exe: $(WIN_OBJ) $(RELEASE)/frozen.win32.o
	$(WIN_CC) $(WIN_CFLAGS) $(WIN_LDFLAGS) -o $@ $^ $(WIN_LIBS)

# --- Linux: the same frozen data and HL_PLAYER engine, drawn headless through EGL
LINUX_OBJ := $(patsubst %.c,$(BUILD)/player/linux/%.o,$(PLAYER_SRC) player/linux_main.c) \
             $(BUILD)/editor/offscreen_egl.o $(BUILD)/editor/image.o

$(BUILD)/player/linux/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -DHL_PLAYER -c $< -o $@

$(RELEASE)/frozen.linux.o: $(RELEASE)/frozen.c engine/frozen.h
	$(CC) $(CFLAGS) -DHL_PLAYER -c $< -o $@

$(RELEASE)/demo: $(LINUX_OBJ) $(RELEASE)/frozen.linux.o
	$(CC) $(LDFLAGS) -o $@ $^ -lEGL -lOpenGL -lm

.PHONY: players
players: $(RELEASE)/demo.exe $(RELEASE)/demo

# --- the same Win32 player for x86-64: for running the release under wine64 where the
# kernel runs no 32-bit code (ia32_emulation=off); not the release itself
WIN64_CC    ?= x86_64-w64-mingw32-gcc
WIN64_OBJ   := $(patsubst %.c,$(BUILD)/player/win64/%.o,$(PLAYER_SRC) player/win32_main.c player/crt_win32.c)
WIN64_CFLAGS = $(filter-out -msse2 -mfpmath=sse,$(WIN_CFLAGS))

$(BUILD)/player/win64/%.o: %.c
	@mkdir -p $(dir $@)
	$(WIN64_CC) $(WIN64_CFLAGS) -c $< -o $@

$(BUILD)/player/win64/player/crt_win32.o: WIN_CFLAGS += -fno-tree-loop-distribute-patterns -fno-builtin

$(RELEASE)/frozen.win64.o: $(RELEASE)/frozen.c engine/frozen.h
	$(WIN64_CC) $(WIN64_CFLAGS) -c $< -o $@

$(RELEASE)/demo64.exe: $(WIN64_OBJ) $(RELEASE)/frozen.win64.o
	$(WIN64_CC) $(WIN64_CFLAGS) $(subst _entry,entry,$(WIN_LDFLAGS)) -o $@ $^ $(WIN_LIBS)

.PHONY: player-win64
player-win64: $(RELEASE)/demo64.exe
