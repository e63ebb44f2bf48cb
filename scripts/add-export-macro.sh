#!/bin/sh
# Put the export macro in front of every top-level declaration of a public header, in place:
#   scripts/add-export-macro.sh [-m MACRO] FILE...        (MACRO: REISSNER_API by default)
#
# A developer's tool, not part of the build (the headers are committed with the macro; the build's
# check-boundaries target then checks that libreissner.so exports exactly the functions the
# headers declare).  Idempotent: a declaration that already starts with the macro is left alone.
#
# What it changes: a statement that starts in column 0 at file scope (outside comments, the
# preprocessor and braces other than those of `extern "C" {`) and ends with `;` before any `{`,
# and is either a function prototype (it holds a `(`; `typedef` and `static` are left out, so are
# `static inline` definitions) or an `extern` variable declaration.  The macro goes at the start
# of its first line; the continuation lines move right by the macro's width so that arguments
# aligned under the opening parenthesis stay aligned.  Plain awk (POSIX; mawk is enough).
set -eu
macro=REISSNER_API
if [ "${1:-}" = "-m" ]; then
    [ $# -ge 2 ] || { echo "usage: $0 [-m MACRO] FILE..." >&2; exit 2; }
    macro=$2
    shift 2
fi
[ $# -ge 1 ] || { echo "usage: $0 [-m MACRO] FILE..." >&2; exit 2; }

for f in "$@"; do
    tmp=$(mktemp "${f}.XXXXXX")
    if ! awk -v macro="$macro" '
    # code(): the line without its comments (block comments may span lines: state in incomment)
    function code(s,    out, i, j) {
        out = ""
        while (length(s) > 0) {
            if (incomment) {
                i = index(s, "*/")
                if (i == 0) return out
                s = substr(s, i + 2)
                incomment = 0
                continue
            }
            i = index(s, "/*")
            j = index(s, "//")
            if (j > 0 && (i == 0 || j < i)) return out substr(s, 1, j - 1)
            if (i == 0) return out s
            out = out substr(s, 1, i - 1) " "
            s = substr(s, i + 2)
            incomment = 1
        }
        return out
    }
    function count(s, ch,    n, i) {
        n = 0
        for (i = 1; i <= length(s); i++) if (substr(s, i, 1) == ch) n++
        return n
    }
    function braces(c) {
        if (c ~ /^extern[ \t]*"C"/) return  # the C++ linkage block is not a scope
        depth += count(c, "{") - count(c, "}")
        if (depth < 0) depth = 0
    }
    # reflow(): a prototype wider than `width` once the macro is in: joined into one line, then
    # its parameters (split at the commas outside nested parentheses) filled greedily into lines
    # of at most `width` columns, the continuation lines aligned after the opening parenthesis.
    function reflow(l, n,    s, i, piece, p, head, rest, d, ch, tok, ntok, cur, pad) {
        s = l[1]
        for (i = 2; i <= n; i++) {
            piece = l[i]
            sub(/^[ \t]+/, "", piece)
            s = s (s ~ /\($/ ? "" : " ") piece
        }
        p = index(s, "(")
        head = substr(s, 1, p)
        rest = substr(s, p + 1)
        ntok = 0
        d = 0
        cur = ""
        for (i = 1; i <= length(rest); i++) {
            ch = substr(rest, i, 1)
            if (ch == "(") d++
            if (ch == ")") d--
            if (ch == " " && cur == "") continue
            cur = cur ch
            if (ch == "," && d == 0) { tok[++ntok] = cur; cur = "" }
        }
        if (cur != "") tok[++ntok] = cur
        pad = sprintf("%" p "s", "")
        cur = head tok[1]
        for (i = 2; i <= ntok; i++) {
            if (length(cur " " tok[i]) <= width) cur = cur " " tok[i]
            else { print cur; cur = pad tok[i] }
        }
        print cur
    }
    function flush(    i, pad, isdecl, first) {
        # nbuf lines in buf[], their code in all; the statement ended with ";" (term = ";") or "{"
        first = buf[1]
        isdecl = term == ";" && first !~ ("^" macro "([^A-Za-z0-9_]|$)") &&
                 (all ~ /\(/ || all ~ /^extern[^A-Za-z0-9_]/)
        if (isdecl) {
            out[1] = macro " " first
            pad = sprintf("%" (length(macro) + 1) "s", "")
            for (i = 2; i <= nbuf; i++) out[i] = buf[i] ~ /^[ \t]*$/ ? buf[i] : pad buf[i]
            long = 0
            for (i = 1; i <= nbuf; i++) if (length(out[i]) > width) long = 1
            if (long && !hascomment) reflow(out, nbuf)
            else for (i = 1; i <= nbuf; i++) print out[i]
        } else {
            for (i = 1; i <= nbuf; i++) print buf[i]
        }
        nbuf = 0
        all = ""
    }
    BEGIN { depth = 0; incomment = 0; nbuf = 0; pp = 0; width = 100 }
    {
        line = $0
        if (pp) {                       # a continued preprocessor line
            pp = line ~ /\\$/
            print line
            next
        }
        startcomment = incomment
        c = code(line)
        if (nbuf > 0) {                 # inside a statement
            buf[++nbuf] = line
            all = all " " c
            if (c != line) hascomment = 1
            if (c ~ /[;{]/) {
                term = (index(c, "{") > 0 && (index(c, ";") == 0 || index(c, "{") < index(c, ";"))) ? "{" : ";"
                braces(all)
                flush()
            }
            next
        }
        if (!startcomment && line ~ /^#/) {
            pp = line ~ /\\$/
            print line
            next
        }
        if (!startcomment && depth == 0 && line ~ /^[A-Za-z_]/ &&
            c !~ /^(typedef|static)([^A-Za-z0-9_]|$)/ && c !~ /^extern[ \t]*"C"/) {
            buf[nbuf = 1] = line
            all = c
            hascomment = c != line
            if (c ~ /[;{]/) {
                term = (index(c, "{") > 0 && (index(c, ";") == 0 || index(c, "{") < index(c, ";"))) ? "{" : ";"
                braces(all)
                flush()
            }
            next
        }
        braces(c)
        print line
    }
    END {
        if (nbuf > 0) { term = ""; flush() }
    }' "$f" > "$tmp"; then
        rm -f "$tmp"
        echo "$0: awk failed on $f" >&2
        exit 1
    fi
    if cmp -s "$f" "$tmp"; then
        rm -f "$tmp"
    else
        cat "$tmp" > "$f"           # keeps the file's mode
        rm -f "$tmp"
        echo "$0: $f"
    fi
done
