# release.mk: the Makefile of an installed hotloop (make install copies it to
# PREFIX/share/hotloop/Makefile), where `hotloop export` runs `make players`. Only the players:
# no packages installed, no editor built. Their rules are player/player.mk's, as in the repository.
BUILD   ?= build
RELEASE ?= $(BUILD)/release
CC      ?= cc
OPT     ?= -O2
WERROR  ?= $(if $(CI),-Werror,)
# the Linux player's flags as the repository's Makefile gives them (player.mk adds its own)
CFLAGS  += -std=c11 $(OPT) -g -Wall -Wextra -Wshadow -Wno-unused-parameter $(WERROR) \
           -fno-math-errno -D_POSIX_C_SOURCE=200809L -Iengine -MMD -MP
# the packer: the hotloop installed beside this tree (the export names itself)
HOTLOOP ?= $(abspath ../../bin/hotloop)

include sources.mk
include player/player.mk
.DEFAULT_GOAL := players

# a release inside $(BUILD) keeps its objects' dependencies there too (player.mk reads the others)
ifeq ($(filter $(BUILD)/%,$(RELEASE)),$(RELEASE))
-include $(shell find $(RELEASE) -name '*.d' 2>/dev/null)
endif
.SECONDARY:
