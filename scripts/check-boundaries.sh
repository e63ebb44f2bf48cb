#!/bin/sh
# The build's boundary checks (make check-boundaries, run by make check):
#   scripts/check-boundaries.sh --syntax FILE... [--exports LIB.so HEADER...]...
# with CC and CFLAGS in the environment (CFLAGS: the public include path and the packages' flags,
# never -Ilibreissner/src).
#
#  --syntax FILE...   every FILE (tools, fuzz targets: the library's users) compiles with
#                     -fsyntax-only without the private include path, and includes no header from
#                     libreissner/src/ (by any path: the compiler's dependency list is read).
#  --exports LIB HEADER...
#                     the dynamic symbols LIB defines are exactly the functions HEADER... declare:
#                     none outside the reissner_ prefix (the linker's own _init, _fini, _edata,
#                     _end, __bss_start aside), none the headers do not declare, and every
#                     function they declare is exported (a missing REISSNER_API, see
#                     scripts/add-export-macro.sh).  The declarations are read by the compiler
#                     (gcc -aux-info: prototypes that are declarations, not static inline
#                     definitions); without a compiler that has -aux-info that last part is
#                     skipped and the summary says so.
# Prints one line saying what was checked; on a failure, what failed, and exits 1.
# Plain POSIX sh, grep, sort, comm and nm: no awk, sed or python in the build.
set -u
CC=${CC:-cc}
CFLAGS=${CFLAGS:-}
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail=0
summary=""

# --- arguments -------------------------------------------------------------------------------
mode=
syntax=
nlib=0
for a in "$@"; do
    case $a in
    --syntax) mode=syntax; continue ;;
    --exports) mode=lib; nlib=$((nlib + 1)); continue ;;
    esac
    case $mode in
    syntax) syntax="$syntax $a" ;;
    lib) eval "lib_$nlib=\"\${lib_$nlib:-}\${lib_$nlib:+ }\$a\"" ;;
    *) echo "usage: $0 --syntax FILE... [--exports LIB.so HEADER...]..." >&2; exit 2 ;;
    esac
done

# --- the users compile against the public headers only ----------------------------------------
nsyn=0
synfail=0
for f in $syntax; do
    nsyn=$((nsyn + 1))
    # shellcheck disable=SC2086
    if ! $CC $CFLAGS -fsyntax-only -MMD -MF "$tmp/dep" "$f" > "$tmp/out" 2>&1; then
        echo "check-boundaries: $f does not compile without -Ilibreissner/src (a private header?):"
        cat "$tmp/out"
        synfail=1
        continue
    fi
    if grep -q 'libreissner/src/' "$tmp/dep"; then
        echo "check-boundaries: $f includes a private header of libreissner/src/:"
        grep -o '[^ ]*libreissner/src/[^ ]*' "$tmp/dep"
        synfail=1
    fi
done
if [ "$synfail" -ne 0 ]; then
    fail=1
    summary="$nsyn tools/fuzz sources for private headers"
elif [ "$nsyn" -gt 0 ]; then
    summary="$nsyn tools/fuzz sources compile without -Ilibreissner/src, include nothing of it"
fi

# --- the shared libraries export exactly the declared API ---------------------------------------
auxcc=
for c in "$CC" gcc; do
    if $c -aux-info "$tmp/probe" -fsyntax-only -x c /dev/null > /dev/null 2>&1; then
        auxcc=$c
        break
    fi
done

i=1
while [ "$i" -le "$nlib" ]; do
    eval "set -- \$lib_$i"
    i=$((i + 1))
    so=$1
    shift
    if [ ! -f "$so" ]; then
        echo "check-boundaries: $so is missing (build it first)"
        fail=1
        continue
    fi
    if ! nm -D --defined-only "$so" > "$tmp/nm"; then
        echo "check-boundaries: nm -D failed on $so"
        fail=1
        continue
    fi
    libfail=0
    : > "$tmp/exported"
    : > "$tmp/foreign"
    while read -r addr type name; do
        [ -n "${name:-}" ] || { name=$type; type=$addr; }   # (a symbol without an address)
        name=${name%%@*}                                     # (a symbol version)
        case $name in
        reissner_*) echo "$name" >> "$tmp/exported" ;;
        _init | _fini | _edata | _end | __bss_start) ;;
        *) echo "  $type $name" >> "$tmp/foreign" ;;
        esac
    done < "$tmp/nm"
    if [ -s "$tmp/foreign" ]; then
        echo "check-boundaries: $so exports symbols outside the reissner_ prefix (internal names:" \
             "give them hidden visibility, i.e. leave REISSNER_API off):"
        cat "$tmp/foreign"
        libfail=1
    fi
    sort -u "$tmp/exported" -o "$tmp/exported"
    nexp=$(grep -c . "$tmp/exported")
    if [ -n "$auxcc" ]; then
        : > "$tmp/declared"
        : > "$tmp/where"
        for h in "$@"; do
            # shellcheck disable=SC2086
            if ! $auxcc $CFLAGS -fsyntax-only -aux-info "$tmp/aux" -x c "$h" > "$tmp/out" 2>&1; then
                echo "check-boundaries: $h does not compile on its own:"
                cat "$tmp/out"
                libfail=1
                continue
            fi
            # "/* FILE:LINE:NC */ extern TYPE NAME (ARGS);": N prototyped, C a declaration
            grep -F "/* $h:" "$tmp/aux" | grep -F ':NC */' > "$tmp/decl" || true
            while read -r line; do
                proto=${line#*\*/ }
                name=${proto%% (*}
                name=${name##* }
                name=${name##*\*}
                echo "$name" >> "$tmp/declared"
                echo "$name (${h##*/})" >> "$tmp/where"
            done < "$tmp/decl"
        done
        sort -u "$tmp/declared" -o "$tmp/declared"
        ndecl=$(grep -c . "$tmp/declared")
        comm -13 "$tmp/exported" "$tmp/declared" > "$tmp/missing"
        comm -23 "$tmp/exported" "$tmp/declared" > "$tmp/extra"
        if [ -s "$tmp/missing" ]; then
            echo "check-boundaries: $so does not export $(grep -c . "$tmp/missing") of the" \
                 "$ndecl functions its headers declare (REISSNER_API missing, or not defined):"
            grep -F -w -f "$tmp/missing" "$tmp/where" | sort -u | while read -r l; do echo "  $l"; done
            libfail=1
        fi
        if [ -s "$tmp/extra" ]; then
            echo "check-boundaries: $so exports functions no header of it declares:"
            while read -r l; do echo "  $l"; done < "$tmp/extra"
            libfail=1
        fi
        hs="$# public header"
        [ "$#" -eq 1 ] || hs="${hs}s"
        if [ "$libfail" -eq 0 ]; then
            what="$so exports exactly the $ndecl functions declared in its $hs, nothing else"
        else
            what="$so exports $nexp reissner_* symbols for the $ndecl functions declared in its $hs"
        fi
    elif [ "$libfail" -eq 0 ]; then
        what="$so exports only reissner_* ($nexp; not checked against its headers: no gcc -aux-info)"
    else
        what="$so exports more than reissner_*"
    fi
    [ "$libfail" -eq 0 ] || fail=1
    summary="$summary${summary:+; }$what"
done

if [ "$fail" -ne 0 ]; then
    echo "check-boundaries: FAILED (checked: $summary)"
    exit 1
fi
echo "check-boundaries: ok: $summary"
