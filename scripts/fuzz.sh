#!/usr/bin/env bash
# Builds each libFuzzer target (tests/fuzz_*.c) with ASan + UBSan and runs it for N
# seconds (first argument, default 60), seeded from tests/data and scenes/*.ini.
# Prints one summary line "N passed, N failed": one count per fuzzer.
# Needs clang and its fuzzer runtime (Debian: clang, libclang-rt-14-dev).
set -u
secs=${1:-60}
build=${BUILD:-build}/fuzz
mkdir -p "$build"
cc=${FUZZ_CC:-clang}
flags="-std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
       -D_POSIX_C_SOURCE=200809L -Iengine -Ieditor -I."
passed=0 failed=0
for src in tests/fuzz_*.c; do
    name=$(basename "$src" .c)
    bin=$build/$name
    corpus=$build/$name.corpus
    mkdir -p "$corpus"
    case $name in
        fuzz_ini) seeds="tests/data/*.ini scenes/*.ini project.ini"
                  srcs="engine/params.c engine/params_ini.c engine/project.c engine/diag.c engine/hlmath.c
                        editor/inifile.c editor/fsio.c" ;;
        fuzz_shaderlog) seeds="tests/data/*.log tests/data/*.txt tests/data/*.frag"
                  srcs="engine/shader.c engine/diag.c engine/hlmath.c" ;;
        fuzz_minify) seeds="shaders/*.vert shaders/*.frag shaders/*.geom shaders/*.glsl tests/data/*.frag"
                  srcs="editor/minify.c engine/diag.c" ;;
        fuzz_midi) seeds="" srcs="editor/midi_parse.c" ;;
        fuzz_hid) seeds="" srcs="editor/hid_learn.c" ;;
        fuzz_song) seeds="scenes/song.txt"
                  srcs="engine/song.c engine/synth.c engine/hlmath.c engine/diag.c" ;;
        fuzz_pack) seeds="tests/data/*.frag" srcs="editor/pack.c engine/unpack.c editor/fsio.c engine/diag.c" ;;
        *) seeds="" srcs="engine/*.c" ;;
    esac
    for s in $seeds; do [ -f "$s" ] && cp "$s" "$corpus/"; done
    # shellcheck disable=SC2086
    if ! $cc $flags "$src" $srcs -linih -lm -o "$bin" 2>"$build/$name.build.log"; then
        echo "$name: build failed:" && sed 's/^/    /' "$build/$name.build.log"
        failed=$((failed + 1))
        continue
    fi
    if "$bin" -max_total_time="$secs" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
            -artifact_prefix="$build/$name-" "$corpus" >"$build/$name.log" 2>&1; then
        echo "$name: ok ($(grep -o 'Done [0-9]* runs' "$build/$name.log" | tail -1))"
        passed=$((passed + 1))
    else
        echo "$name: FAILED, see $build/$name.log and $build/$name-crash-*"
        tail -30 "$build/$name.log" | sed 's/^/    /'
        failed=$((failed + 1))
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
