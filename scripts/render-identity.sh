#!/usr/bin/env bash
# The renders as a safety net for changes that must not change a sample (a refactor, a faster
# runtime at the same settings): renders a fixed set of scenes with the tools of a base revision
# and with the working tree's, then compares the sample data (sndfile-cmp: the audio frames, not
# the header, whose PEAK chunk holds a timestamp).
#
# Usage: scripts/render-identity.sh [BASE_REV]     (default BASE_REV: HEAD)
#        scripts/render-identity.sh --render BIN_DIR OUT_DIR   (only render the set)
#
# The set: every preset at orders 1, 2 and 3 (0.2 s, synth.modes = 16, one channel per order),
# the default scene at every evaluation strategy and order that accepts it, and the exact
# reference of every preset (5 ms, synth.modes = 8).  Exit status 0 when every file is
# sample-identical, 1 when one differs or is missing, 2 on a build or render failure.
set -u
cd "$(dirname "$0")/.."
PRESETS="steel-e2 steel-e4 piano-c4 nylon-g3 steel-bar rubber-bar"

render_set() { # BIN_DIR OUT_DIR
  local bin=$1 out=$2 p n
  mkdir -p "$out"
  for p in $PRESETS; do
    for n in 1 2 3; do
      "$bin/reissner-render" --quiet --preset "$p" --set synth.order=$n --set synth.modes=16 \
        --set synth.duration=0.2 --per-order -o "$out/$p-o$n.wav" || return 2
    done
    "$bin/reissner-render" --quiet --preset "$p" --set synth.engine=reference --set synth.modes=8 \
      --set synth.duration=0.005 -o "$out/$p-ref.wav" || return 2
  done
  for s in quadrature fft tensor; do
    for n in 1 2 3; do
      [ "$s" = tensor ] && [ $n != 2 ] && continue
      "$bin/reissner-render" --quiet --preset steel-e2 --set synth.order=$n --set synth.modes=16 \
        --set synth.duration=0.2 --set synth.strategy=$s --per-order -o "$out/strategy-$s-o$n.wav" \
        || return 2
    done
  done
}

if [ "${1:-}" = --render ]; then
  render_set "$2" "$3"; exit $?
fi

command -v sndfile-cmp >/dev/null 2>&1 || {
  echo "render-identity: sndfile-cmp missing (Debian package sndfile-programs; scripts/install-deps.sh installs it)"; exit 2; }

base=${1:-HEAD}
rev=$(git rev-parse --verify "$base^{commit}") || { echo "render-identity: no revision $base"; exit 2; }
work=build/identity
wt=$work/base-src
rm -rf "$work"; mkdir -p "$work"
git worktree prune
git worktree add --detach -q "$wt" "$rev" || exit 2
trap 'git worktree remove --force "$wt" >/dev/null 2>&1; git worktree prune' EXIT

echo "render-identity: building $base ($rev) and the working tree"
make -C "$wt" -j2 tools BUILD=build >"$work/base-build.log" 2>&1 || { tail "$work/base-build.log"; exit 2; }
make -j2 tools >"$work/new-build.log" 2>&1 || { tail "$work/new-build.log"; exit 2; }
render_set "$wt/build/bin" "$work/base" || { echo "render-identity: the base revision failed to render"; exit 2; }
render_set build/bin "$work/new" || { echo "render-identity: the working tree failed to render"; exit 2; }

same=0; diff=0
for f in "$work"/base/*.wav; do
  n=$(basename "$f")
  if [ ! -f "$work/new/$n" ]; then echo "MISSING  $n"; diff=$((diff + 1)); continue; fi
  if sndfile-cmp "$f" "$work/new/$n" >"$work/cmp.log" 2>&1; then
    same=$((same + 1))
  else
    echo "DIFFERS  $n: $(head -1 "$work/cmp.log")"; diff=$((diff + 1))
  fi
done
echo "render-identity: $same files sample-identical, $diff differ (against $base)"
[ $diff = 0 ]
