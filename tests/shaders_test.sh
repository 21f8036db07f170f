#!/usr/bin/env bash
# shaders_test: every shader of the bundled demo and hotloop's own, after #include expansion, is valid
# GLSL 3.30 for glslangValidator (the Khronos reference front end).
set -u
build=${1:-build}
pass=0 fail=0
if ! command -v glslangValidator >/dev/null; then
    echo "glslangValidator is missing (scripts/deps.sh installs glslang-tools)"
    echo "0 passed, 1 failed"
    exit 1
fi
for f in shaders/*.vert shaders/*.geom shaders/*.frag engine/shaders/*.vert engine/shaders/*.frag; do
    [ -f "$f" ] || continue
    case $f in *.vert) stage=vert ;; *.geom) stage=geom ;; *) stage=frag ;; esac
    if out=$("$build/hotloop" expand "$f" 2>&1 | glslangValidator --stdin -S "$stage" 2>&1); then
        pass=$((pass + 1)); echo "ok   $f"
    else
        fail=$((fail + 1)); echo "FAIL $f"; sed 's/^/     | /' <<<"$out"
    fi
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
