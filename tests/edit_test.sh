#!/usr/bin/env bash
# edit_test: the editor's real window under Xvfb. Opens `hotloop edit` on a copy of
# the demo, turns a shader that is on screen into a flat colour and checks that
# screenshots (of the X screen, and F12's own) show it, that a broken save keeps the
# last good picture, and that SIGTERM quits cleanly. Without Xvfb it fails, saying why.
set -u
. tests/lib/report.sh
build=${1:-build}
. tests/lib/xvfb.sh
window_test "$build"


# --- without a display: one line, exit 1; bad options: exit 2
out=$(env -u DISPLAY -u WAYLAND_DISPLAY "$hl" edit 2>&1); rc=$?
if [ "$rc" -eq 1 ] && [ "$(wc -l <<<"$out")" -eq 1 ] && grep -q 'no display' <<<"$out"; then
    ok "no display: one line, exit 1"
else bad "no display: one line, exit 1 (exit $rc)" "$out"; fi
out=$(DISPLAY=:0 "$hl" edit --size 12 2>&1); rc=$?
[ "$rc" -eq 2 ] && grep -q 'WxH' <<<"$out" && ok "edit: bad --size is exit 2" || bad "edit: bad --size is exit 2 (exit $rc)" "$out"
out=$(DISPLAY=:0 "$hl" edit --loop 9:3 2>&1); rc=$?
[ "$rc" -eq 2 ] && grep -q -- '--loop' <<<"$out" && ok "edit: bad --loop is exit 2" || bad "edit: bad --loop is exit 2 (exit $rc)" "$out"
"$hl" --help | grep -q 'edit \[DIR\]' && ok "help names edit" || bad "help names edit"

# --- the tools the window test needs
missing=()
for tool in Xvfb xwd convert xdotool; do command -v "$tool" >/dev/null || missing+=("$tool"); done
if [ ${#missing[@]} -ne 0 ]; then
    bad "window test: missing ${missing[*]} (apt-get install xvfb x11-apps imagemagick xdotool)"
    finish
fi

# a free display number
start_xvfb "$tmp/xvfb.log" 90 || { bad "Xvfb did not start" "$(cat "$tmp/xvfb.log")"; finish; }

mkdir -p "$tmp/p"
cp -r project.ini scenes shaders "$tmp/p/"
log="$tmp/edit.log"
"$hl" edit "$tmp/p" --size 640x360 --time 30 --paused >"$log" 2>&1 &
ed_pid=$!
for _ in $(seq 300); do grep -q 'editing' "$log" && break; kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
if ! grep -q 'editing' "$log"; then
    bad "the window opened" "$(cat "$log")"
    finish
fi
ok "the window opened"

# pixels of colour $2 (within 3%) in image $1
count() {
    convert "$1" -alpha off -fuzz 3% -fill black +opaque "$2" -fill white -opaque "$2" \
        -format '%[fx:int(mean*w*h+0.5)]' info:
}
shot() { xwd -root -silent | convert xwd:- "png:$1"; }
flat='#ff00ff'
area=$((640 * 360))

shot "$tmp/before.png"
before=$(count "$tmp/before.png" "$flat")
[ "$before" -lt $((area / 100)) ] && ok "before: no $flat on screen ($before px)" \
    || bad "before: no $flat on screen ($before px)"

# the intro's backdrop (a full-screen pass behind everything) becomes flat magenta,
# saved the way editors save: a temp file renamed over the original
bg="$tmp/p/shaders/intro_bg.frag"
printf '// flat\nout vec4 frag;\nvoid main()\n{\n    frag = vec4(1.0, 0.0, 1.0, 1.0);\n}\n' >"$bg.tmp"
mv "$bg.tmp" "$bg"
after=0
for _ in $(seq 40); do
    sleep 0.25
    shot "$tmp/after.png"
    after=$(count "$tmp/after.png" "$flat")
    [ "$after" -ge $((area / 5)) ] && break
done
[ "$after" -ge $((area / 5)) ] && ok "after the save: $after px of $flat in the window" \
    || bad "after the save: $after px of $flat in the window (wanted >= $((area / 5)))" "$(cat "$log")"

# F12 writes the viewport at its render size
xdotool mousemove 600 150 2>/dev/null
xdotool key F12
png="$tmp/p/build/screenshots/t0030.000.png"
for _ in $(seq 40); do [ -s "$png" ] && break; sleep 0.1; done
sleep 0.3
if [ -s "$png" ] && grep -q "screenshot $png" "$log"; then
    size=$(convert "$png" -format '%wx%h' info:)
    in_png=$(count "$png" "$flat")
    [ "$size" = 640x360 ] && [ "$in_png" -ge $((area / 5)) ] && ok "F12 screenshot $size, $in_png px of $flat" \
        || bad "F12 screenshot $size, $in_png px of $flat"
else
    bad "F12 wrote $png and said so" "$(cat "$log")"
fi

# a broken save: an error, and the last good picture stays
printf 'out vec4 frag;\nvoid main() { frag = vec4(1.0, 0.0, 1.0, 1.0) +; }\n' >"$bg.tmp"
mv "$bg.tmp" "$bg"
for _ in $(seq 40); do grep -q 'intro_bg.frag:[0-9]*.*error' "$log" && break; sleep 0.1; done
grep -q 'intro_bg.frag:[0-9]*.*error' "$log" && ok "a broken save names file and line" \
    || bad "a broken save names file and line" "$(cat "$log")"
sleep 0.3
shot "$tmp/broken.png"
kept=$(count "$tmp/broken.png" "$flat")
kill -0 "$ed_pid" 2>/dev/null && [ "$kept" -ge $((area / 5)) ] && ok "after it: still running, last good picture kept" \
    || bad "after it: still running, last good picture kept ($kept px)" "$(cat "$log")"

# SIGTERM quits cleanly
kill -TERM "$ed_pid"
rc=0
for _ in $(seq 100); do kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$ed_pid" 2>/dev/null; then
    bad "SIGTERM: still running after 10 s"
    kill -KILL "$ed_pid"
else
    wait "$ed_pid"; rc=$?
    [ "$rc" -eq 0 ] && ok "SIGTERM: exit 0" || bad "SIGTERM: exit $rc" "$(cat "$log")"
fi
ed_pid=""
grep -qiE 'sanitizer|segmentation|core dumped|abort' "$log" && bad "no crash in the log" "$(cat "$log")" \
    || ok "no crash in the log"

# Escape quits too (a fresh window on a fresh copy)
mkdir -p "$tmp/q"
cp -r project.ini scenes shaders "$tmp/q/"
"$hl" edit "$tmp/q" --size 320x180 --time 5 --paused >"$log" 2>&1 &
ed_pid=$!
for _ in $(seq 300); do grep -q 'editing' "$log" && break; kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
sleep 0.3
xdotool mousemove 400 100 2>/dev/null
xdotool key Escape
for _ in $(seq 100); do kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$ed_pid" 2>/dev/null; then
    bad "Escape: still running after 10 s" "$(cat "$log")"
    kill -KILL "$ed_pid"
else
    wait "$ed_pid"; rc=$?
    [ "$rc" -eq 0 ] && ok "Escape: exit 0" || bad "Escape: exit $rc" "$(cat "$log")"
fi
ed_pid=""

# a project that does not open at start: the window shows why and opens it once a save fixes it
mkdir -p "$tmp/b"
cp -r project.ini scenes shaders "$tmp/b/"
cp shaders/lit.frag "$tmp/lit.frag.good"
echo 'this is not GLSL' >>"$tmp/b/shaders/lit.frag"
"$hl" edit "$tmp/b" --size 320x180 --time 5 --paused --no-audio >"$log" 2>&1 &
ed_pid=$!
for _ in $(seq 300); do grep -q 'does not open' "$log" && break; kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
if grep -q 'does not open' "$log" && grep -qE 'shaders/lit.frag:[0-9]+:[0-9]+: error' "$log" && kill -0 "$ed_pid" 2>/dev/null; then
    ok "a broken project at start: the window waits, naming file:line"
else bad "a broken project at start: the window waits, naming file:line" "$(cat "$log")"; fi
cp "$tmp/lit.frag.good" "$tmp/b/shaders/lit.frag.new" && mv "$tmp/b/shaders/lit.frag.new" "$tmp/b/shaders/lit.frag"
for _ in $(seq 600); do grep -q 'editing' "$log" && break; kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
grep -q 'opens now' "$log" && grep -q 'editing' "$log" && ok "fixed on disk: the project opens" \
    || bad "fixed on disk: the project opens" "$(cat "$log")"
kill "$ed_pid" 2>/dev/null; wait "$ed_pid"; ed_pid=""

# paused late in the physics scene, a save that changes gravity: the re-simulation runs over
# the next frames with no input, and the balls end up elsewhere (the viewport, not the panels)
mkdir -p "$tmp/g"
cp -r project.ini scenes shaders "$tmp/g/"
"$hl" edit "$tmp/g" --size 320x180 --time 136 --paused --no-audio >"$log" 2>&1 &
ed_pid=$!
for _ in $(seq 300); do grep -q 'editing' "$log" && break; kill -0 "$ed_pid" 2>/dev/null || break; sleep 0.1; done
sleep 1
view() { xwd -root -silent | convert xwd:- -crop 300x160+310+10 +repage "png:$1"; }
view "$tmp/g0.png"
sed 's/^gravity *= *9.81/gravity = 2.5/' "$tmp/g/scenes/physics.ini" >"$tmp/physics.ini.new"
mv "$tmp/physics.ini.new" "$tmp/g/scenes/physics.ini"
moved=0
for _ in $(seq 60); do
    sleep 0.5
    view "$tmp/g1.png"
    moved=$(compare -metric AE "$tmp/g0.png" "$tmp/g1.png" null: 2>&1 | cut -d' ' -f1)
    [ "${moved%.*}" -gt 500 ] 2>/dev/null && break
done
[ "${moved%.*}" -gt 500 ] 2>/dev/null && ok "gravity saved while paused: the balls moved ($moved px) with no input" \
    || bad "gravity saved while paused: the balls moved with no input ($moved px)" "$(cat "$log")"
kill "$ed_pid" 2>/dev/null; wait "$ed_pid"; ed_pid=""

finish
