# install.sh: sourced by deps.sh and deps-wine.sh. install_missing NAME PACKAGE...
# installs the packages not installed yet (as root or through sudo) and says which;
# nothing when all are there. PRE_INSTALL, if set, runs (with sudo) before apt-get.
install_missing() {
    local name=$1; shift
    local missing=() p sudo=()
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    if [ "$(id -u)" -ne 0 ]; then
        if ! command -v sudo >/dev/null; then
            echo "$name: need root or sudo to install: ${missing[*]}" >&2
            return 1
        fi
        sudo=(sudo)
    fi
    echo "$name: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    if [ -n "${PRE_INSTALL:-}" ]; then "${sudo[@]}" bash -c "$PRE_INSTALL"; fi
    "${sudo[@]}" apt-get update -qq || return 1
    "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null || return 1
    echo "$name: done"
}
