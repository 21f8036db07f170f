#!/usr/bin/env bash
# install_test: hotloop away from its repository. `make install` into a DESTDIR, the installed tree
# moved elsewhere and run there in a bare environment from a directory outside the repository:
# new, info, render (a shader scene and a C scene), export, and the export's Linux player drawing
# what render draws; every run under strace, and nothing it or its children open is the repository's.
set -u
. tests/lib/report.sh
build=${1:-build}
repo=$PWD
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# the sanitized build is installed as `make san` builds it; LeakSanitizer does not run under strace
san=() sanenv=()
case $build in *san*)
    san=(SAN=1 OPT=-O1)
    sanenv=("ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" ${UBSAN_OPTIONS:+"UBSAN_OPTIONS=$UBSAN_OPTIONS"}) ;;
esac

# differing pixels (any channel off by more than 3%) between two PNGs (nothing when compare fails)
differ() { compare -metric AE -fuzz 3% "$1" "$2" null: 2>&1 | awk 'NR == 1 && /^[0-9.e+]+( |$)/ { print int($1) }'; }

# --- make install, then the tree moved: nothing may depend on where it was installed
out=$(make --no-print-directory BUILD="$build" "${san[@]}" install DESTDIR="$tmp/d" PREFIX=/usr 2>&1); rc=$?
share=$tmp/d/usr/share/hotloop
missing=""
for f in bin/hotloop share/hotloop/Makefile share/hotloop/sources.mk share/hotloop/player/player.mk \
         share/hotloop/player/linux_main.c share/hotloop/engine/scene.h share/hotloop/engine/synth.c \
         share/hotloop/engine/shaders/fade.frag share/hotloop/editor/platform/image.c \
         share/hotloop/template/project.ini share/hotloop/template/.gitignore share/hotloop/demo/project.ini \
         share/hotloop/demo/scenes/intro.c share/hotloop/demo/shaders/lit.frag; do
    [ -e "$tmp/d/usr/$f" ] || missing+=" $f"
done
[ "$rc" -eq 0 ] && [ -x "$tmp/d/usr/bin/hotloop" ] && [ -z "$missing" ] &&
    ok "make install DESTDIR=... PREFIX=/usr: the binary and share/hotloop" ||
    bad "make install DESTDIR=... PREFIX=/usr (exit $rc, missing:${missing:- nothing})" "$out"
[ -x "$tmp/d/usr/bin/hotloop" ] || finish
cp -a "$tmp/d/usr" "$tmp/moved"
mkdir -p "$tmp/home" "$tmp/cwd" "$tmp/w" "$tmp/f"
hl=$tmp/moved/bin/hotloop

# hl NAME ARGS...: the moved hotloop, from outside the repository, with only PATH and HOME set,
# traced (every process it starts too) into $tmp/trace.NAME; its output in $out, its status in $rc
hl() {
    local name=$1; shift
    out=$(cd "$tmp/cwd" && env -i PATH=/usr/bin:/bin HOME="$tmp/home" "${sanenv[@]}" \
        strace -f -qq -s 4096 -e trace=open,openat,execve -o "$tmp/trace.$name" "$hl" "$@" 2>&1)
    rc=$?
}

if ! command -v strace >/dev/null; then bad "strace is missing (scripts/deps.sh installs it)"; finish; fi

hl info info
[ "$rc" -eq 0 ] && [ "$(grep -c '^scene ' <<<"$out")" -eq 4 ] && grep -q '^scene intro 0 ' <<<"$out" &&
    ok "info with no project: the installed bundled demo's four scenes" ||
    bad "info with no project: the installed bundled demo's four scenes (exit $rc)" "$out"

hl new new "$tmp/w/x"
[ "$rc" -eq 0 ] && [ -f "$tmp/w/x/project.ini" ] && [ -f "$tmp/w/x/scenes/orbit.c" ] &&
    ok "new: a project from the installed template" || bad "new (exit $rc)" "$out"

hl info-x info --project "$tmp/w/x"
[ "$rc" -eq 0 ] && grep -q '^scene plasma 0 ' <<<"$out" && grep -q '^scene orbit ' <<<"$out" &&
    ok "info --project: the new project's scenes" || bad "info --project (exit $rc)" "$out"

hl render-a render --project "$tmp/w/x" --time 3 --size 160x90 --out "$tmp/a.png"
[ "$rc" -eq 0 ] && [ -s "$tmp/a.png" ] && ok "render a shader scene (t = 3)" || bad "render a shader scene (exit $rc)" "$out"

hl render-c render --project "$tmp/w/x" --time 12 --size 160x90 --out "$tmp/c.png"
[ "$rc" -eq 0 ] && [ -s "$tmp/c.png" ] && ls "$tmp/w/x/build/live-scenes"/orbit-*.so >/dev/null 2>&1 &&
    ok "render a C scene (t = 12), built against the installed scene API" ||
    bad "render a C scene (exit $rc)" "$out"
grep -qE "\"$tmp/moved/(bin/\.\./)?share/hotloop/engine/scene\.h\"" "$tmp/trace.render-c" &&
    ok "the C scene's compiler read the moved tree's engine/scene.h" ||
    bad "the C scene's compiler read the moved tree's engine/scene.h" "$(grep -h 'scene\.h' "$tmp/trace.render-c" | head -5)"

case $build in
*san*) echo "skip export: its players are built the same from any hotloop; the plain build's run checks them" ;;
*)
    hl export export "$tmp/w/x" --out "$tmp/rel"
    if [ -f "$tmp/rel/demo.exe" ] && [ -x "$tmp/rel/demo" ]; then
        ok "export: demo.exe and demo built from the installed tree"
        if (cd "$tmp/cwd" && env -i PATH=/usr/bin:/bin HOME="$tmp/home" "$tmp/rel/demo" --time 12 --size 160x90 \
                --out "$tmp/f" >"$tmp/player.log" 2>&1); then
            d=$(differ "$tmp/c.png" "$tmp/f/frame_00000.png")
            [ "${d:-x}" = 0 ] && ok "the export's Linux player draws what render draws (t = 12, 0 pixels differ)" ||
                bad "the export's Linux player against render at t = 12: ${d:-no comparison} pixels differ"
        else bad "the export's Linux player" "$(cat "$tmp/player.log")"; fi
    else
        bad "export: demo.exe and demo built from the installed tree (exit $rc)" "$out"
    fi ;;
esac

# --- nothing any of them opened or ran lies in the repository (the trace's quoted paths; a
# relative one is below the process's own directory: outside, or the moved tree for make -C)
hits=$(sed -n 's/^[0-9]* *\(open\|openat\|execve\)(\([A-Z_0-9]*, \)\{0,1\}"\([^"]*\)".*/\3/p' "$tmp"/trace.* |
       awk -v r="$repo" '$0 == r || index($0, r "/") == 1' | sort -u)
seen=$(cat "$tmp"/trace.* | grep -cE "\"$tmp/moved/(bin/\.\./)?share/hotloop/")
[ -z "$hits" ] && [ "$seen" -gt 0 ] &&
    ok "strace: no opened or executed path in $repo ($seen opens in the moved tree)" ||
    bad "strace: opened or executed in the repository ($seen opens in the moved tree)" "$(head -20 <<<"$hits")"

# --- make uninstall takes it all away again
out=$(make --no-print-directory BUILD="$build" "${san[@]}" uninstall DESTDIR="$tmp/d" PREFIX=/usr 2>&1); rc=$?
[ "$rc" -eq 0 ] && [ ! -e "$tmp/d/usr/bin/hotloop" ] && [ ! -e "$share" ] &&
    ok "make uninstall removes the binary and share/hotloop" || bad "make uninstall (exit $rc)" "$out"
finish
