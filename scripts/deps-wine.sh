#!/usr/bin/env bash
# Installs 32-bit wine with Mesa's GL, which the export test uses to run the Win32
# release under Xvfb. Kept apart from deps.sh: it adds the i386 architecture and about
# a minute of downloads that the plain build does not need. Idempotent.
set -euo pipefail

# wine32 runs demo.exe where the kernel runs 32-bit code; wine64 and the x86-64 compiler
# build and run the same player as demo64.exe where it does not (ia32_emulation=off)
packages=(wine wine32:i386 libgl1:i386 libgl1-mesa-dri:i386 libglx-mesa0:i386 wine64 gcc-mingw-w64-x86-64)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
    exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
    sudo=()
elif command -v sudo >/dev/null; then
    sudo=(sudo)
else
    echo "deps-wine: need root or sudo to install: ${missing[*]}" >&2
    exit 1
fi
echo "deps-wine: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! dpkg --print-foreign-architectures | grep -qx i386; then
    "${sudo[@]}" dpkg --add-architecture i386
fi
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "deps-wine: done"
