#!/usr/bin/env bash
# Installs the Debian packages hotloop's build and tests need. Idempotent: does
# nothing when they are present. Works as root or through sudo.
set -euo pipefail

packages=(
    gcc make pkg-config
    libinih-dev          # .ini parsing
    libcmocka-dev        # unit test runner
    libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri   # headless GL (Mesa EGL surfaceless, llvmpipe)
    libstb-dev           # stb_image_write for PNG output
    glslang-tools        # glslangValidator checks every shader
    g++ libglfw3-dev libimgui-dev   # the editor window: GLFW + Dear ImGui (one C++ file)
    libasound2-dev libhidapi-dev liblo-dev   # controllers: MIDI (ALSA sequencer), HID, OSC
    clang libclang-rt-14-dev        # libFuzzer for the parsers' fuzz targets
    python3                         # the controller test sends an OSC packet; the audio test compares WAVs
    ffmpeg                          # render --video
    libsmf-dev                      # Standard MIDI File import into the song format
    gcc-mingw-w64-i686              # Win32 release builds (the synth's code-size figure in make bench)
    xvfb x11-apps imagemagick xdotool   # the editor's window test runs under Xvfb
)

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
    echo "deps: need root or sudo to install: ${missing[*]}" >&2
    exit 1
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "deps: done"
