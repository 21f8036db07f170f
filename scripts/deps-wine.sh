#!/usr/bin/env bash
# Installs 32-bit wine with Mesa's GL, which the export test uses to run the Win32
# release under Xvfb. Kept apart from deps.sh: it adds the i386 architecture and about
# a minute of downloads that the plain build does not need. Idempotent.
set -euo pipefail

# wine32 runs demo.exe where the kernel runs 32-bit code; wine64 and the x86-64 compiler
# build and run the same player as demo64.exe where it does not (ia32_emulation=off)
packages=(wine wine32:i386 libgl1:i386 libgl1-mesa-dri:i386 libglx-mesa0:i386 wine64 gcc-mingw-w64-x86-64)

. "$(dirname "$0")/install.sh"
# wine32 needs the i386 architecture first
PRE_INSTALL='dpkg --print-foreign-architectures | grep -qx i386 || dpkg --add-architecture i386' \
    install_missing deps-wine "${packages[@]}"
