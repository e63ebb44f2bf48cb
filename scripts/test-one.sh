#!/usr/bin/env bash
# Build and run one test suite in isolation (useful while other modules are being written):
#   scripts/test-one.sh NAME [extra library sources...]
# compiles tests/test_NAME.c + tests/main.c + libreissner/src/NAME.c or libreissner/analysis/NAME.c
# (if present; an analysis file with libreissner/src/common.c, the FFTW lock) + the extra sources.
set -eu
name=$1; shift
dir=$(mktemp -d)
echo "SUITE($name)" > "$dir/suites.inc"
srcs="tests/test_$name.c tests/main.c"
[ -f "libreissner/src/$name.c" ] && srcs="$srcs libreissner/src/$name.c"
[ -f "libreissner/analysis/$name.c" ] && srcs="$srcs libreissner/analysis/$name.c libreissner/src/common.c"
gcc -std=c99 -Wall -Wextra -Wpedantic -Werror -O2 -g ${SAN:+-fsanitize=address,undefined} \
  -Ilibreissner/include -Ilibreissner/src -I"$dir" $(pkg-config --cflags check gsl fftw3 sndfile inih) \
  $srcs "$@" -o "$dir/run" $(pkg-config --libs check gsl fftw3 sndfile inih) -lm
"$dir/run"
rc=$?
rm -rf "$dir"
exit $rc
