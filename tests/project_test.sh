#!/usr/bin/env bash
# project_test: a project of one's own, as a new user makes it. `hotloop new` writes one
# that info, render and export take unchanged, and whose frames the export's Linux player
# draws pixel for pixel; it refuses a directory that is not empty. A Shadertoy fragment is
# a scene; NAME = SECONDS CODE plays another scene's code; a scene with neither a .c nor a
# .frag, a C scene that does not compile and a mainImage of the wrong shape are named at
# their file and line.
set -u
. tests/lib/report.sh
build=${1:-build}
case $build in /*) hl="$build/hotloop" ;; *) hl="$PWD/$build/hotloop" ;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# expect NAME RC PATTERN CMD...: exit status RC (never a signal), output matching PATTERN
expect() {
    local name=$1 want=$2 pat=$3; shift 3
    local out rc
    out=$("$@" 2>&1); rc=$?
    if [ "$rc" -ge 128 ]; then bad "$name (killed by signal $((rc - 128)))" "$out"; return; fi
    if [ "$rc" -ne "$want" ]; then bad "$name (exit $rc, wanted $want)" "$out"; return; fi
    if ! grep -qE -- "$pat" <<<"$out"; then bad "$name (no line matching '$pat')" "$out"; return; fi
    ok "$name"
}
# differing pixels between two PNGs (nothing when compare fails: never counts as a match)
differ() { compare -metric AE -fuzz 3% "$1" "$2" null: 2>&1 | awk 'NR == 1 && /^[0-9.e+]+( |$)/ { print int($1) }'; }
# the mean brightness of a PNG, 0..100
bright() { convert "$1" -colorspace gray -format '%[fx:int(100*mean)]' info: 2>/dev/null; }

p="$tmp/work/demo"
expect "new: a project in a new directory" 0 "new project 'demo' in $p" "$hl" new "$p"
for f in project.ini scenes/plasma.ini shaders/plasma.frag scenes/orbit.c scenes/orbit.ini song.txt .gitignore; do
    [ -f "$p/$f" ] || bad "new wrote $f"
done
grep -q '^name = demo$' "$p/project.ini" && ok "new: the project is named after its directory" ||
    bad "new: the project is named after its directory" "$(cat "$p/project.ini")"
grep -qx 'build/' "$p/.gitignore" && ok "new: .gitignore keeps build/ out" || bad "new: .gitignore keeps build/ out"
before=$(cd "$p" && find . -type f -exec md5sum {} + | sort)
expect "new: refuses a directory that is not empty" 1 "not empty.*nothing was changed" "$hl" new "$p"
after=$(cd "$p" && find . -type f -exec md5sum {} + | sort)
[ "$before" = "$after" ] && ok "new: the files of a refused directory are left alone" ||
    bad "new: the files of a refused directory are left alone"
touch "$tmp/plain"
expect "new: refuses a file" 1 "not a directory" "$hl" new "$tmp/plain"
mkdir -p "$tmp/empty"
expect "new: takes an empty directory" 0 "new project 'empty'" "$hl" new "$tmp/empty"
expect "new: a place that cannot be written" 1 "cannot write" "$hl" new /proc/hl-new-test/x
expect "new: --help" 0 "usage: hotloop new DIR" "$hl" new --help
expect "new: one directory" 2 "new takes one directory" "$hl" new

expect "info on the new project" 0 "scene orbit 8 16" "$hl" info --project "$p"
expect "render the shader scene" 0 "wrote" "$hl" render --project "$p" --time 3 --size 160x90 --out "$tmp/s.png"
b=$(bright "$tmp/s.png")
[ "${b:-0}" -gt 20 ] && ok "the Shadertoy-style scene draws (brightness $b)" || bad "the Shadertoy-style scene draws (brightness ${b:-none})"
expect "render the C scene" 0 "wrote" "$hl" render --project "$p" --time 12 --size 160x90 --out "$tmp/c.png"
b=$(bright "$tmp/c.png")
[ "${b:-0}" -gt 0 ] && [ "$(differ "$tmp/s.png" "$tmp/c.png")" != 0 ] && ok "the C scene draws (brightness $b)" ||
    bad "the C scene draws (brightness ${b:-none})"
expect "the song renders" 0 "wrote" "$hl" render --project "$p" --wav "$tmp/s.wav"

# the export of the new project: its Linux player draws what render draws
case $build in
*san*) echo "skip the export: the plain build's run of this test covers it (a sanitized hotloop packs slowly)" ;;
*)
    expect "export the new project" 0 'demo.exe: [0-9]+ bytes' "$hl" export "$p" --out "$tmp/rel"
    for t in 3 12; do
        mkdir -p "$tmp/f$t"
        "$tmp/rel/demo" --time "$t" --size 160x90 --out "$tmp/f$t" >"$tmp/log" 2>&1
        "$hl" render --project "$p" --time "$t" --size 160x90 --out "$tmp/r$t.png" >/dev/null 2>&1
        d=$(differ "$tmp/r$t.png" "$tmp/f$t/frame_00000.png")
        [ "$d" = 0 ] && ok "the Linux player's frame at $t s is render's" ||
            bad "the Linux player's frame at $t s is render's (${d:-no picture} px differ)" "$(cat "$tmp/log")"
    done ;;
esac

# a Shadertoy fragment as it is pasted from there, and the same code under a second name
q="$tmp/toy"
mkdir -p "$q/shaders" "$q/scenes"
cat >"$q/shaders/toy.frag" <<'EOF'
void mainImage( out vec4 fragColor, in vec2 fragCoord )
{
    vec2 uv = fragCoord/iResolution.xy;
    vec3 col = 0.5 + 0.5*cos(iTime+uv.xyx+vec3(0,2,4));
    fragColor = vec4(col,1.0);
}
EOF
printf '[params]\n' >"$q/scenes/toy.ini"
printf '[params]\n' >"$q/scenes/again.ini"
printf '[project]\nname = toy\n[scenes]\ntoy = 4\nagain = 4 toy\n' >"$q/project.ini"
expect "a Shadertoy fragment renders as a scene" 0 "wrote" "$hl" render --project "$q" --time 1 --size 64x36 --out "$tmp/t1.png"
b=$(bright "$tmp/t1.png")
[ "${b:-0}" -gt 10 ] && ok "its picture is drawn (brightness $b)" || bad "its picture is drawn (brightness ${b:-none})"
expect "NAME = SECONDS CODE: the second name plays the code" 0 "wrote" "$hl" render --project "$q" --time 5 --size 64x36 --out "$tmp/t5.png"
expect "info shows both" 0 "scene again 4 8" "$hl" info --project "$q"

# bad input: a clear message with file and line, never a crash
printf '[project]\nname = toy\n[scenes]\ntoy = 4\nghost = 4\n' >"$q/project.ini"
printf '[params]\n' >"$q/scenes/ghost.ini"
expect "a scene with neither .c nor .frag names both" 1 "project.ini:5: error: no scene 'ghost': neither scenes/ghost.c nor shaders/ghost.frag" \
    "$hl" render --project "$q" --time 1 --size 64x36 --out "$tmp/x.png"
expect "info names it too, and fails" 1 "project.ini:5: error: no scene 'ghost'" "$hl" info --project "$q"
printf '[project]\nname = toy\n[scenes]\ntoy = 4\nagain = 4 nosuch\n' >"$q/project.ini"
expect "a CODE that names no scene" 1 "project.ini:5: error: scene 'again': no code named 'nosuch'" \
    "$hl" render --project "$q" --time 1 --size 64x36 --out "$tmp/x.png"
printf '[project]\nname = toy\n[scenes]\ntoy = 4\n' >"$q/project.ini"
sed -i 's/in vec2 fragCoord/in vec3 fragCoord/' "$q/shaders/toy.frag"
expect "a mainImage of the wrong shape is named at its file" 1 "shaders/toy.frag:[0-9]+(:[0-9]+)?: error" \
    "$hl" render --project "$q" --time 1 --size 64x36 --out "$tmp/x.png"
cp -r "$p" "$tmp/broken"
sed -i 's/^static void draw(scene_ctx \*c, float t)$/static void draw(scene_ctx *c, float t) oops/' "$tmp/broken/scenes/orbit.c"
expect "a C scene that does not compile is named at its line" 1 "scenes/orbit.c:[0-9]+:[0-9]+: error" \
    "$hl" render --project "$tmp/broken" --time 12 --size 64x36 --out "$tmp/x.png"
printf '#include "scene.h"\nint nothing_here;\n' >"$tmp/broken/scenes/orbit.c"
expect "a C file without the scene's definition" 1 "scenes/orbit.c: error: no scene definition.*scene_orbit" \
    "$hl" render --project "$tmp/broken" --time 12 --size 64x36 --out "$tmp/x.png"
finish
