#!/usr/bin/env bash
# check-math-tags.sh — every equation tag and section the code cites must resolve in docs/MATH.md.
#
# Collects, from the C sources (*.c, *.h) under libreissner/ tools/ tests/ pd_external/ fuzz/
# (override with MATH_TAG_DIRS="dir ..."; MATH_DOC=FILE checks another copy of the document):
#   - every equation tag D<n> (a whole word: D1, D11; not D2Q, not the D1D of a hex literal), with
#     ranges such as "D1–D5" expanded;
#   - every section reference §<n> ("DESIGN §6", "MATH §6", "MATH.md §6", the "§3" of
#     "DESIGN §2–§3", a bare "(§6)"), with ranges such as "§5–§7" expanded; a § that follows the
#     name of another document ("SCENES.md §2") is not counted.
# Checks that docs/MATH.md defines each tag exactly once (a line ending with "(Dn)") and has a
# heading "## n." for each section.  Prints what is missing with the places that cite it and exits 1,
# else prints one line "check-math-tags: N tags and M sections resolve" and exits 0.
# Uses bash, grep and sed only.  Run from the repository root (it changes there itself).
set -u
export LC_ALL=C # byte-wise matching: "§" is \xC2\xA7 and "–" \xE2\x80\x93 in UTF-8

cd "$(dirname "$0")/.." || exit 2
MATH=${MATH_DOC:-docs/MATH.md}
if [ ! -f "$MATH" ]; then
    echo "check-math-tags: $MATH not found" >&2
    exit 1
fi

read -r -a DIRS <<< "${MATH_TAG_DIRS:-libreissner tools tests pd_external fuzz}"
present=()
for d in "${DIRS[@]}"; do [ -d "$d" ] && present+=("$d"); done
if [ ${#present[@]} -eq 0 ]; then
    echo "check-math-tags: none of the source directories (${DIRS[*]}) exists" >&2
    exit 1
fi

DASH='(–|-)'
# the source text to scan: file:line:text
src() { grep -rnI --include='*.c' --include='*.h' -e '' "${present[@]}"; }

# expand "A" or "A<dash>B" (numbers) into one number per line
expand() {
    local a b i
    while IFS=' ' read -r a b; do
        [ -z "$a" ] && continue
        if [ -n "${b:-}" ] && [ "$b" -ge "$a" ] 2>/dev/null && [ $((b - a)) -le 50 ]; then
            for ((i = a; i <= b; i++)); do echo "$i"; done
        else
            echo "$a"
            [ -n "${b:-}" ] && echo "$b"
        fi
    done
}

# --- equation tags -------------------------------------------------------------------------------
tags=$(src | grep -oE "\bD[0-9]{1,2}(${DASH}D[0-9]{1,2})?\b" |
       sed -E "s/^D([0-9]+)(–|-)D([0-9]+)$/\1 \3/; s/^D([0-9]+)$/\1/" | expand | sort -un)

# --- section references --------------------------------------------------------------------------
# a token: an optional preceding word (a document's name), then §n, §n–§m or §n–m; tokens after
# another document's name ("SCENES.md §2") are dropped, DESIGN(.md) and MATH(.md) kept
secs=$(src | grep -oE "([A-Za-z_][A-Za-z0-9_]*(\.md)?,? )?§ ?[0-9]+(${DASH}§? ?[0-9]+)?" |
       sed -E 's/^(DESIGN|MATH)\.md/\1/' | grep -vE '^[A-Za-z_][A-Za-z0-9_]*\.md' |
       sed -E "s/^[^§]*§ ?//; s/^([0-9]+)${DASH}§? ?([0-9]+)$/\1 \3/" | expand | sort -un)

# --- check ---------------------------------------------------------------------------------------
missing=0
ntags=0
nsecs=0
where() { # the places citing a pattern (at most 5)
    src | grep -E "$1" | sed -E 's/^([^:]*:[0-9]+):.*/\1/' | head -5 | tr '\n' ' ' | sed 's/ $//'
}
for n in $tags; do
    ntags=$((ntags + 1))
    c=$(grep -cE "\(D${n}\)[[:space:]]*$" "$MATH")
    if [ "$c" -eq 0 ]; then
        echo "check-math-tags: D$n is cited but $MATH does not define it (no line ending with (D$n)): $(where "\bD${n}\b")"
        missing=1
    elif [ "$c" -gt 1 ]; then
        echo "check-math-tags: D$n is defined $c times in $MATH (lines ending with (D$n))"
        missing=1
    fi
done
for n in $secs; do
    nsecs=$((nsecs + 1))
    if ! grep -qE "^## ${n}\. " "$MATH"; then
        echo "check-math-tags: §$n is cited but $MATH has no heading '## $n.': $(where "§ ?${n}([^0-9]|$)")"
        missing=1
    fi
done
if [ "$missing" -ne 0 ]; then
    exit 1
fi
echo "check-math-tags: $ntags tags and $nsecs sections resolve"
exit 0
