#!/usr/bin/env bash
# check-readme.sh BINDIR [--no-pd] — every command the README shows is run, and must succeed.
#
# Runs each line of the README's code blocks that starts with `build/bin/` (a line ending in a
# backslash continues on the next; a trailing `# comment` is dropped), with build/bin replaced by
# BINDIR, in a scratch directory that holds what the examples read: out/ (for out/demo.wav, made
# by the demo command itself), scene.ini (a scene file: the default scene's strike at 0.2 of the
# length) and force.wav (a mono 48 kHz force signal, rendered by reissner-render itself).  The
# help patch is opened in `pd -batch` (it must load without an error), unless --no-pd or no pd.
#
# Not run, by design (the skip list, also in docs/TESTING.md): `make demo` and `make check` (what
# CI runs), `make pd` (make check builds it), the interactive `pd -open` (run in batch instead),
# and the sanitizer, valgrind and fuzz targets.
# Prints one line per command and a summary; exits 1 at the first failure, with its output.
set -u
cd "$(dirname "$0")/.." || exit 2
BIN=${1:?usage: $0 BINDIR [--no-pd]}
BIN=$(cd "$BIN" && pwd) || exit 2
NOPD=${2:-}
ROOT=$(pwd)
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/out"
# under make sanitize the tools are ASan builds: fontconfig (behind cairo's text) keeps its caches
# to the end of the process, which LeakSanitizer reports; that library alone is suppressed (as in
# tests/test_analyze.c)
echo 'leak:libfontconfig' > "$tmp/lsan.supp"
export LSAN_OPTIONS="suppressions=$tmp/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
printf '[excite]\nposition = 0.2\n' > "$tmp/scene.ini"
"$BIN/reissner-render" --set listen.quantity=b2 --set listen.position=0.2 --set synth.duration=0.2 \
    --quiet -o "$tmp/force.wav" || { echo "check-readme: could not make force.wav"; exit 1; }

# the commands, one per line (continuations joined)
cmds=$(awk '
    /^```/ { inb = !inb; next }
    inb {
        line = $0
        if (cont != "") { line = cont " " line; cont = "" }
        if (line ~ /\\$/) { sub(/\\$/, "", line); cont = line; next }
        if (line ~ /^build\/bin\//) print line
    }' README.md)
n=0
while IFS= read -r c; do
    [ -z "$c" ] && continue
    c=${c%%#*}                       # the trailing comment
    run=${c/build\/bin/$BIN}
    n=$((n + 1))
    if ! out=$(cd "$tmp" && bash -c "$run" 2>&1); then
        echo "check-readme: FAILED: $c"
        echo "$out" | tail -20
        exit 1
    fi
    echo "check-readme: ok: $c"
done <<< "$cmds"

pd_note="the help patch not opened (--no-pd or no pd)"
if [ "$NOPD" != "--no-pd" ] && command -v pd > /dev/null 2>&1 &&
    [ -f "$ROOT/pd_external/reissner~.pd_linux" ]; then
    printf '#N canvas 0 0 300 200 12;\n#X obj 10 10 loadbang;\n#X obj 10 40 delay 200;\n#X msg 10 70 \\; pd quit;\n#X connect 0 0 1 0;\n#X connect 1 0 2 0;\n' > "$tmp/quit.pd"
    log=$(cd "$tmp" && timeout 60 pd -batch -nogui -noaudio -noprefs -stderr -path "$ROOT/pd_external" \
        -open "$ROOT/pd_external/reissner~-help.pd" -open quit.pd 2>&1)
    if [ $? -ne 0 ] || echo "$log" | grep -qiE 'error|couldn.t create|bad arguments'; then
        echo "check-readme: FAILED: the help patch in pd -batch:"
        echo "$log" | tail -20
        exit 1
    fi
    pd_note="the help patch opened in pd -batch without an error"
fi
if [ "$n" -lt 10 ]; then
    echo "check-readme: only $n commands found in README.md (the parser missed some?)"
    exit 1
fi
echo "check-readme: $n README commands ran; $pd_note"
