#!/usr/bin/env bash
# Installs 32-bit wine with Mesa's GL, which the export test uses to run the Win32
# release under Xvfb. Kept apart from deps.sh: it adds the i386 architecture and about
# a minute of downloads that the plain build does not need. Idempotent.
set -euo pipefail

# wine32 runs demo.exe where the kernel runs 32-bit code, and through qemu-i386 where it does
# not (ia32_emulation=off); wine64 and the x86-64 compiler build and run the same player as
# demo64.exe, which runs natively on either
packages=(wine wine32:i386 libgl1:i386 libgl1-mesa-dri:i386 libglx-mesa0:i386 wine64 gcc-mingw-w64-x86-64 qemu-user)

. "$(dirname "$0")/install.sh"
# wine32 needs the i386 architecture first
PRE_INSTALL='dpkg --print-foreign-architectures | grep -qx i386 || dpkg --add-architecture i386' \
    install_missing deps-wine "${packages[@]}"

# A kernel without 32-bit emulation runs i386 programs through qemu-i386 once binfmt_misc names
# it their interpreter (as Debian's qemu-user-binfmt does where systemd runs). Only there: a
# registered interpreter comes before the kernel's own loader.
native32() { /lib/ld-linux.so.2 --version >/dev/null 2>&1; [ $? -ne 126 ]; }
binfmt=/proc/sys/fs/binfmt_misc
if [ -x /lib/ld-linux.so.2 ] && [ ! -e "$binfmt/qemu-i386" ] && ! native32; then
    sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    [ -e "$binfmt/register" ] || "${sudo[@]}" mount -t binfmt_misc binfmt_misc "$binfmt" ||
        { echo "deps-wine: cannot mount binfmt_misc: 32-bit wine will not run" >&2; exit 0; }
    # an i386 ELF executable (type 2, machine 3), as qemu's own binfmt table has it
    printf '%s' ':qemu-i386:M::\x7fELF\x01\x01\x01\x00\x00\x00\x00\x00\x00\x00\x00\x00\x02\x00\x03\x00:\xff\xff\xff\xff\xff\xfe\xfe\x00\xff\xff\xff\xff\xff\xff\xff\xff\xfe\xff\xff\xff:/usr/bin/qemu-i386:' |
        "${sudo[@]}" tee "$binfmt/register" >/dev/null ||
        { echo "deps-wine: cannot register qemu-i386: 32-bit wine will not run" >&2; exit 0; }
    echo "deps-wine: i386 programs run through qemu-i386 (binfmt_misc)"
fi
