# xvfb.sh: sourced by the window tests. start_xvfb [LOG [FIRST]] starts Xvfb on the
# first free display from :FIRST (default 90), exports DISPLAY and sets xvfb_pid; it
# returns 1 (after saying why) if it cannot.
start_xvfb() {
    local n=${2:-90}
    while [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ]; do n=$((n + 1)); done
    export DISPLAY=":$n"
    unset WAYLAND_DISPLAY
    Xvfb "$DISPLAY" -screen 0 1024x768x24 -nolisten tcp -noreset >"${1:-/dev/null}" 2>&1 &
    xvfb_pid=$!
    for _ in $(seq 50); do xwd -root -silent >/dev/null 2>&1 && return 0; sleep 0.1; done
    echo "Xvfb $DISPLAY did not start"
    return 1
}
