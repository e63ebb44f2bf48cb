/* reissner-sweep — render a parameter grid: one sound per row of a manifest, the unit of work that
 * GNU parallel and Slurm job arrays run (--shard I/N), resumable, with a scene file and a JSON
 * record next to every sound and a JSON Lines index (--collect).
 *
 *   reissner-sweep [SCENE.ini | --preset NAME] [--set K=V ...] (-m MANIFEST.csv | --grid K=SPEC ...)
 *                  -o DIR [--shard I/N | --row I] [--format F] [--quiet]
 *   reissner-sweep ... --list [--pending]      one row a line: INDEX TAB OUTPUT TAB K=V ...
 *   reissner-sweep ... --collect [--index FILE]
 *   reissner-sweep --grid K=SPEC ... --write-manifest FILE|-
 *
 * The manifest is CSV (RFC 4180 quoting): a header of column names, `output` (the sound's file
 * name in DIR) and scene keys, then one row per sound; an empty cell keeps the base scene's
 * value.  Every row is built and validated before anything is rendered.  A row's outputs are
 * NAME, STEM.ini (reissner_scene_write) and STEM.json (the record, one line, written last: the
 * row is complete when it says "ok", the scene file equals the row's scene and the sound has its
 * frames), each written to a temporary name in DIR and renamed.  The rows of a job whose scenes
 * differ in light keys only (reissner_scene_heavy_difference) run on one plan: the plan of the
 * first such row of the manifest, retuned (reissner_synth_retune), so a row renders the same
 * samples whatever the sharding; its STEM.ini pins that plan's measured choices (the feeding set
 * and the source interval, pin_plan), so that reissner-render STEM.ini plans them too. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "reissner/reference.h"
#include "reissner/reissner.h"
#include "bench_util.h"
#include "render_util.h"

#define PROG "reissner-sweep"
#define MAX_GRID 16
#define MAX_ROWS 1000000

/* snprintf for messages and names: truncated to fit, never past n bytes (a wrapper, so that the
 * compiler's truncation warnings do not ask for a bound on every path and key quoted) */
#ifdef __GNUC__
__attribute__((format(printf, 3, 4)))
#endif
static void bprintf(char *buf, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, n, fmt, ap);
    va_end(ap);
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: reissner-sweep [SCENE.ini | --preset NAME] [--set K=V ...]\n"
            "                      (-m MANIFEST.csv | --grid K=SPEC ...) -o DIR\n"
            "                      [--shard I/N | --row I] [--format float|pcm24|pcm16] [--quiet]\n"
            "       reissner-sweep ... --list [--pending]\n"
            "       reissner-sweep ... -o DIR --collect [--index FILE]\n"
            "       reissner-sweep --grid K=SPEC ... --write-manifest FILE|-\n"
            "  SCENE.ini, --preset NAME, --set K=V   the base scene (as reissner-render)\n"
            "  -m FILE         the manifest: CSV, a header naming the columns `output` (file\n"
            "                  name of the sound in DIR, .wav/.flac/.aiff) and scene keys\n"
            "                  (`preset` too), one row per sound; an empty cell keeps the base\n"
            "  --grid K=SPEC   instead of a manifest: key K takes the values SPEC, a list\n"
            "                  v1,v2,... or a range a:b:n (n values from a to b); several\n"
            "                  --grid give every combination (the first varies slowest),\n"
            "                  rows named row-0000.wav, row-0001.wav, ...\n"
            "  -o DIR          output directory (created): NAME, STEM.ini, STEM.json per row\n"
            "  --shard I/N     render the rows whose index (from 0) is I mod N: 0 <= I < N\n"
            "  --row I         render row I only\n"
            "  --format F      sample format (as reissner-render; FLAC: pcm24 by default)\n"
            "  --quiet         print nothing but errors and the summary line\n"
            "  --list          print the rows (of the shard), one a line, tab-separated: the\n"
            "                  index, the output and K=V per override (for parallel --colsep)\n"
            "  --pending       with --list: only the rows whose outputs are not complete\n"
            "  --collect       write the index: every row's record, one JSON line each, in\n"
            "                  manifest order (missing rows as status \"missing\")\n"
            "  --index FILE    the index's path (default DIR/index.jsonl)\n"
            "  --write-manifest FILE   write the --grid rows as a CSV manifest (- : stdout)\n"
            "Exit status: 0 every row complete, 1 a row failed (or, for --collect, failed or\n"
            "missing), 2 bad arguments or manifest (nothing rendered).\n");
}

/* ---------------------------------------------------------------------------------------------
 * Everything main allocates, freed on every exit path (the sanitizers' leak check stays quiet). */
typedef struct {
    int line;    /* line of the manifest where the row starts (0 for grid rows) */
    char **cell; /* one per column, "" when empty */
} mrow;

static struct {
    int ncol, nrow, out_col, preset_col;
    char **col;
    mrow *rows;
    reissner_scene *scenes; /* validated scene per row */
    double *parse_s;        /* seconds to build and validate each row's scene */
    int *rep;               /* the first row of the manifest whose plan the row runs on */
    char *text;             /* the manifest file */
    int *order;             /* the job's rows in the order they run */
    char **stale;           /* temporary files in DIR at the start */
    int nstale;
    reissner_model *model;
    int model_rep;
    reissner_synth *syn;
    reissner_reference *ref;
    double *data, *force, *force_file;
    float *interleaved;
    char *scene_text;
} G = {.model_rep = -1};

static void free_row_buffers(void)
{
    free(G.data), free(G.force), free(G.force_file), free(G.interleaved);
    G.data = G.force = G.force_file = NULL, G.interleaved = NULL;
    reissner_synth_free(G.syn), G.syn = NULL;
    reissner_reference_free(G.ref), G.ref = NULL;
}

static void cleanup(void)
{
    free_row_buffers();
    reissner_model_free(G.model), G.model = NULL;
    for (int r = 0; r < G.nrow; r++) {
        for (int c = 0; c < G.ncol && G.rows[r].cell; c++) free(G.rows[r].cell[c]);
        free(G.rows[r].cell);
    }
    for (int c = 0; c < G.ncol; c++) free(G.col[c]);
    for (int i = 0; i < G.nstale; i++) free(G.stale[i]);
    free(G.col), free(G.rows), free(G.scenes), free(G.parse_s), free(G.rep), free(G.text);
    free(G.order), free(G.stale), free(G.scene_text);
    memset(&G, 0, sizeof G);
}

static int fail(const char *msg)
{
    fprintf(stderr, PROG ": %s\n", msg);
    cleanup();
    return 2;
}

static char *dupstr(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (!d) return NULL;
    memcpy(d, s, n);
    d[n] = 0;
    return d;
}

/* ---------------------------------------------------------------------------------------------
 * Keys: the scene table's names, with `preset` as scene.preset. */
static int key_index(const char *k)
{
    char nm[48];
    if (!strcmp(k, "preset")) k = "scene.preset";
    for (int i = 0; i < reissner_scene_key_count(); i++)
        if (!strcmp(reissner_scene_key_name(i, nm, sizeof nm), k)) return i;
    return -1;
}

static void unknown_key(const char *where, const char *k, char *err)
{
    bprintf(err, REISSNER_ERRLEN,
             "%s: '%.100s' is not a scene key (accepted: `output` and the keys of "
             "reissner_scene_write, section.key, e.g. excite.amplitude; see README.md, Scenes)",
             where, k);
}

/* ---------------------------------------------------------------------------------------------
 * CSV (RFC 4180): fields separated by commas, records by LF or CRLF; a field in double quotes may
 * hold commas, quotes (doubled) and line breaks; spaces around an unquoted field are dropped;
 * blank lines are skipped; a UTF-8 byte-order mark is skipped. */
typedef struct {
    const char *p, *name;
    int line;
} csv_in;

/* One record into *fields (malloc'd strings, *n of them); 0 at the end of the input, 1 for a
 * record, -1 on a syntax error (message in err). *line receives the line where it starts. */
static int csv_record(csv_in *in, char ***fields, int *n, int *line, char *err)
{
    *fields = NULL;
    *n = 0;
    while (*in->p == '\n' || (in->p[0] == '\r' && in->p[1] == '\n')) { /* blank lines */
        in->p += *in->p == '\r' ? 2 : 1;
        in->line++;
    }
    if (!*in->p) return 0;
    *line = in->line;
    int cap = 0;
    for (;;) {
        const char *p = in->p;
        char *val;
        while (*p == ' ' || *p == '\t') p++;
        if (*p == '"') {
            const int qline = in->line;
            size_t len = 0, vcap = 64;
            val = malloc(vcap);
            if (!val) goto oom;
            for (p++;; p++) {
                if (!*p) {
                    free(val);
                    bprintf(err, REISSNER_ERRLEN,
                             "%s: line %d: a quoted field is not closed (a \" is missing)",
                             in->name, qline);
                    goto bad;
                }
                if (*p == '"') {
                    if (p[1] != '"') break;
                    p++;
                }
                if (*p == '\n') in->line++;
                if (len + 2 > vcap) {
                    char *nv = realloc(val, vcap *= 2);
                    if (!nv) {
                        free(val);
                        goto oom;
                    }
                    val = nv;
                }
                val[len++] = *p;
            }
            val[len] = 0;
            p++;
            while (*p == ' ' || *p == '\t') p++;
            if (*p && *p != ',' && *p != '\n' && !(p[0] == '\r' && p[1] == '\n')) {
                free(val);
                bprintf(err, REISSNER_ERRLEN,
                         "%s: line %d: text after a closing quote (a field is either quoted "
                         "whole or not at all; a quote inside one is doubled: \"\")",
                         in->name, in->line);
                goto bad;
            }
        } else {
            const char *s = p;
            while (*p && *p != ',' && *p != '\n' && !(p[0] == '\r' && p[1] == '\n')) {
                if (*p == '"') {
                    bprintf(err, REISSNER_ERRLEN,
                             "%s: line %d: a quote inside an unquoted field (quote the whole "
                             "field and double the quote: \"a \"\"b\"\"\")",
                             in->name, in->line);
                    goto bad;
                }
                p++;
            }
            const char *e = p;
            while (e > s && (e[-1] == ' ' || e[-1] == '\t')) e--;
            val = dupstr(s, (size_t)(e - s));
            if (!val) goto oom;
        }
        if (*n == cap) {
            cap = cap ? 2 * cap : 8;
            char **nf = realloc(*fields, (size_t)cap * sizeof *nf);
            if (!nf) {
                free(val);
                goto oom;
            }
            *fields = nf;
        }
        (*fields)[(*n)++] = val;
        if (*p == ',') {
            in->p = p + 1;
            continue;
        }
        if (*p == '\r') p++;
        if (*p == '\n') p++, in->line++;
        in->p = p;
        return 1;
    }
oom:
    bprintf(err, REISSNER_ERRLEN, "out of memory reading %s", in->name);
bad:
    for (int i = 0; i < *n; i++) free((*fields)[i]);
    free(*fields);
    *fields = NULL;
    *n = 0;
    return -1;
}

static int read_file(const char *path, char **out, char *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        bprintf(err, REISSNER_ERRLEN, "-m '%.300s': %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 4096, n = 0;
    char *t = malloc(cap);
    while (t) {
        n += fread(t + n, 1, cap - n - 1, f);
        if (n < cap - 1) break;
        char *nt = realloc(t, cap *= 2);
        if (!nt) free(t);
        t = nt;
    }
    int bad = ferror(f);
    fclose(f);
    if (!t || bad) {
        free(t);
        bprintf(err, REISSNER_ERRLEN, "-m '%.300s': %s", path,
                 t ? "read error" : "out of memory");
        return -1;
    }
    t[n] = 0;
    if (strlen(t) != n) {
        free(t);
        bprintf(err, REISSNER_ERRLEN, "-m '%.300s': a NUL byte (not a text file)", path);
        return -1;
    }
    *out = t;
    return 0;
}

/* The header: `output` once, scene keys (each once), `preset` at most once. */
static int check_header(const char *name, char *err)
{
    G.out_col = G.preset_col = -1;
    for (int c = 0; c < G.ncol; c++) {
        const char *k = G.col[c];
        char where[400];
        bprintf(where, sizeof where, "%s: line 1 (header), column %d", name, c + 1);
        for (int d = 0; d < c; d++)
            if (!strcmp(G.col[d], k) ||
                (key_index(k) >= 0 && key_index(k) == key_index(G.col[d]))) {
                bprintf(err, REISSNER_ERRLEN, "%s: '%.100s' is given twice (also column %d)",
                         where, k, d + 1);
                return -1;
            }
        if (!strcmp(k, "output")) G.out_col = c;
        else if (key_index(k) == 0) G.preset_col = c;
        else if (key_index(k) < 0) {
            unknown_key(where, k, err);
            return -1;
        }
    }
    if (G.out_col < 0) {
        bprintf(err, REISSNER_ERRLEN,
                 "%s: line 1 (header): no column `output` (the file name of each row's sound; "
                 "the header has %d columns)",
                 name, G.ncol);
        return -1;
    }
    return 0;
}

static int load_manifest(const char *path, char *err)
{
    if (read_file(path, &G.text, err)) return -1;
    csv_in in = {G.text, path, 1};
    if (!strncmp(in.p, "\xEF\xBB\xBF", 3)) in.p += 3;
    int line, n, st = csv_record(&in, &G.col, &G.ncol, &line, err);
    if (st < 0) return -1;
    if (st == 0) {
        bprintf(err, REISSNER_ERRLEN, "%s: empty (expected a header line, then one row per "
                 "sound)", path);
        return -1;
    }
    if (check_header(path, err)) return -1;
    int cap = 0;
    char **f;
    while ((st = csv_record(&in, &f, &n, &line, err)) == 1) {
        const int r = G.nrow;
        if (n != G.ncol) {
            if (n < G.ncol)
                bprintf(err, REISSNER_ERRLEN,
                         "%s: row %d (line %d): %d fields, the header has %d (missing column "
                         "'%.100s')",
                         path, r, line, n, G.ncol, G.col[n]);
            else
                bprintf(err, REISSNER_ERRLEN,
                         "%s: row %d (line %d): %d fields, the header has %d (a comma in a "
                         "value must be quoted: \"0,1,0.5\")",
                         path, r, line, n, G.ncol);
            for (int i = 0; i < n; i++) free(f[i]);
            free(f);
            return -1;
        }
        if (r >= MAX_ROWS) {
            for (int i = 0; i < n; i++) free(f[i]);
            free(f);
            bprintf(err, REISSNER_ERRLEN, "%s: more than %d rows", path, MAX_ROWS);
            return -1;
        }
        if (r == cap) {
            cap = cap ? 2 * cap : 64;
            mrow *nr = realloc(G.rows, (size_t)cap * sizeof *nr);
            if (!nr) {
                for (int i = 0; i < n; i++) free(f[i]);
                free(f);
                bprintf(err, REISSNER_ERRLEN, "out of memory reading %s", path);
                return -1;
            }
            G.rows = nr;
        }
        G.rows[r].line = line;
        G.rows[r].cell = f;
        G.nrow++;
    }
    if (st < 0) return -1;
    if (!G.nrow) {
        bprintf(err, REISSNER_ERRLEN, "%s: no rows after the header", path);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * --grid K=SPEC: lists v1,v2,... and ranges a:b:n. */
typedef struct {
    char key[64];
    int n;
    char **v;
} gaxis;

static int grid_axis(const char *spec, gaxis *ax, char *err)
{
    const char *eq = strchr(spec, '=');
    memset(ax, 0, sizeof *ax);
    if (!eq || eq == spec || (size_t)(eq - spec) >= sizeof ax->key) {
        bprintf(err, REISSNER_ERRLEN,
                 "--grid '%.200s': expected section.key=v1,v2,... or section.key=a:b:n", spec);
        return -1;
    }
    memcpy(ax->key, spec, (size_t)(eq - spec));
    const char *s = eq + 1;
    if (key_index(ax->key) < 0 || !strcmp(ax->key, "output")) {
        char where[300];
        bprintf(where, sizeof where, "--grid '%.200s'", spec);
        unknown_key(where, ax->key, err);
        return -1;
    }
    const char *c1 = strchr(s, ':');
    if (c1) {
        char *e;
        double a = strtod(s, &e);
        if (e != c1) goto badrange;
        const char *c2 = strchr(c1 + 1, ':');
        if (!c2) goto badrange;
        double b = strtod(c1 + 1, &e);
        if (e != c2) goto badrange;
        long n = strtol(c2 + 1, &e, 10);
        if (*e || e == c2 + 1 || !isfinite(a) || !isfinite(b)) goto badrange;
        if (n < 1 || n > 100000 || (n == 1 && a != b)) {
            bprintf(err, REISSNER_ERRLEN,
                     "--grid %s: n = %ld in '%.100s' is out of range (accepted: 2 .. 100000 "
                     "values from a to b, or 1 when a = b)",
                     ax->key, n, s);
            return -1;
        }
        ax->v = calloc((size_t)n, sizeof *ax->v);
        if (!ax->v) goto oom;
        for (long i = 0; i < n; i++) {
            char buf[40];
            double x = n == 1 ? a : i == n - 1 ? b : a + (b - a) * (double)i / (double)(n - 1);
            bprintf(buf, sizeof buf, "%.15g", x);
            if (!(ax->v[ax->n++] = dupstr(buf, strlen(buf)))) goto oom;
        }
        return 0;
    badrange:
        bprintf(err, REISSNER_ERRLEN,
                 "--grid %s: '%.100s' is not a range a:b:n (two numbers and a whole count, "
                 "e.g. 0.1:0.5:5)",
                 ax->key, s);
        return -1;
    }
    int cap = 1;
    for (const char *p = s; *p; p++) cap += *p == ',';
    ax->v = calloc((size_t)cap, sizeof *ax->v);
    if (!ax->v) goto oom;
    for (const char *p = s;;) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (!len) {
            bprintf(err, REISSNER_ERRLEN,
                     "--grid %s: an empty value in '%.100s' (a list v1,v2,...: within a value, "
                     "separate vector components by spaces: 0 1 0.5)",
                     ax->key, s);
            return -1;
        }
        if (!(ax->v[ax->n++] = dupstr(p, len))) goto oom;
        if (!e) break;
        p = e + 1;
    }
    return 0;
oom:
    bprintf(err, REISSNER_ERRLEN, "out of memory expanding --grid %s", ax->key);
    return -1;
}

static void grid_free(gaxis *ax, int n)
{
    for (int a = 0; a < n; a++) {
        for (int i = 0; i < ax[a].n; i++) free(ax[a].v[i]);
        free(ax[a].v);
    }
}

/* The rows of the grid: every combination, the first axis slowest. */
static int grid_rows(gaxis *ax, int na, char *err)
{
    long total = 1;
    for (int a = 0; a < na; a++) {
        total *= ax[a].n;
        if (total > MAX_ROWS) {
            bprintf(err, REISSNER_ERRLEN, "--grid: more than %d combinations", MAX_ROWS);
            return -1;
        }
    }
    for (int a = 0; a < na; a++)
        for (int b = 0; b < a; b++)
            if (key_index(ax[a].key) == key_index(ax[b].key)) {
                bprintf(err, REISSNER_ERRLEN, "--grid %s is given twice", ax[a].key);
                return -1;
            }
    G.ncol = na + 1;
    G.col = calloc((size_t)G.ncol, sizeof *G.col);
    G.rows = calloc((size_t)total, sizeof *G.rows);
    if (!G.col || !G.rows) goto oom;
    if (!(G.col[0] = dupstr("output", 6))) goto oom;
    for (int a = 0; a < na; a++)
        if (!(G.col[a + 1] = dupstr(ax[a].key, strlen(ax[a].key)))) goto oom;
    G.out_col = 0;
    G.preset_col = -1;
    for (int a = 0; a < na; a++)
        if (key_index(ax[a].key) == 0) G.preset_col = a + 1;
    const int digits = total > 10000 ? (int)floor(log10((double)total - 1)) + 1 : 4;
    for (long r = 0; r < total; r++) {
        G.rows[r].cell = calloc((size_t)G.ncol, sizeof(char *));
        G.nrow++;
        if (!G.rows[r].cell) goto oom;
        char nm[32];
        bprintf(nm, sizeof nm, "row-%0*ld.wav", digits, r);
        if (!(G.rows[r].cell[0] = dupstr(nm, strlen(nm)))) goto oom;
        long q = r;
        for (int a = na - 1; a >= 0; a--) {
            const char *v = ax[a].v[q % ax[a].n];
            q /= ax[a].n;
            if (!(G.rows[r].cell[a + 1] = dupstr(v, strlen(v)))) goto oom;
        }
    }
    return 0;
oom:
    bprintf(err, REISSNER_ERRLEN, "out of memory expanding --grid");
    return -1;
}

/* A CSV field, quoted when it must be. */
static void csv_field(FILE *f, const char *v)
{
    if (!strpbrk(v, ",\"\r\n") && v[0] != ' ' && (!*v || v[strlen(v) - 1] != ' ')) {
        fputs(v, f);
        return;
    }
    fputc('"', f);
    for (; *v; v++) {
        if (*v == '"') fputc('"', f);
        fputc(*v, f);
    }
    fputc('"', f);
}

/* ---------------------------------------------------------------------------------------------
 * The rows' scenes, names and plans, all checked before anything is rendered. */
typedef struct {
    const char *scenefile, *preset;
    const char **sets; /* "K=V" */
    int nsets;
    const char *format;
    int format_given;
} base_t;

static const char *src_name; /* the manifest's path, or "--grid" */

static void row_where(int r, char *buf, size_t n)
{
    if (G.rows[r].line) bprintf(buf, n, "%s: row %d (line %d)", src_name, r, G.rows[r].line);
    else bprintf(buf, n, "%s: row %d", src_name, r);
}

static int apply_set(reissner_scene *s, const char *kv, char *err)
{
    const char *eq = strchr(kv, '=');
    char key[128], e2[REISSNER_ERRLEN];
    if (!eq || eq == kv || (size_t)(eq - kv) >= sizeof key) {
        bprintf(err, REISSNER_ERRLEN, "--set '%.200s': expected section.key=value", kv);
        return -1;
    }
    memcpy(key, kv, (size_t)(eq - kv));
    key[eq - kv] = 0;
    if (reissner_scene_set(s, key, eq + 1, e2)) {
        bprintf(err, REISSNER_ERRLEN, "--set: %s", e2);
        return -1;
    }
    return 0;
}

/* The base scene with the row's preset (NULL: the base's own start). */
static int base_scene(const base_t *b, const char *row_preset, reissner_scene *s, char *err)
{
    reissner_scene_default(s);
    if (row_preset) {
        if (reissner_scene_preset(s, row_preset, err)) return -1;
    } else if (b->preset) {
        if (reissner_scene_preset(s, b->preset, err)) return -1;
    } else if (b->scenefile) {
        if (reissner_scene_load_file(s, b->scenefile, err)) return -1;
    }
    for (int i = 0; i < b->nsets; i++)
        if (apply_set(s, b->sets[i], err)) return -1;
    return 0;
}

static int valid_name(const char *nm)
{
    if (!*nm || nm[0] == '.' || strlen(nm) > 200) return 0;
    for (const unsigned char *p = (const unsigned char *)nm; *p; p++)
        if (*p < 0x20 || *p == 0x7f || *p == '/' || *p == '\\') return 0;
    return 1;
}

/* The stem of a name (without its extension) into buf. */
static void stem(const char *nm, char *buf, size_t n)
{
    const char *dot = strrchr(nm, '.');
    bprintf(buf, n, "%.*s", dot ? (int)(dot - nm) : (int)strlen(nm), nm);
}

static int cmp_str_idx(const void *a, const void *b)
{
    const char *const *x = a, *const *y = b;
    return strcmp(*x, *y);
}

/* Every row: a valid output name, unique stems, every override accepted, the scene valid; then
 * the plan each row runs on.  scenes: build the scenes too (not for --collect). */
static int check_rows(const base_t *b, int scenes, char *err)
{
    char where[400], e2[REISSNER_ERRLEN];
    /* the names, and their stems unique (sorted copies, then the first duplicate in row order) */
    for (int r = 0; r < G.nrow; r++) {
        const char *nm = G.rows[r].cell[G.out_col];
        int major, subtype;
        row_where(r, where, sizeof where);
        if (!valid_name(nm)) {
            bprintf(err, REISSNER_ERRLEN,
                     "%s: output '%.200s' is not a file name in the output directory (accepted: "
                     "1 to 200 characters, not starting with '.', no '/', '\\' or control "
                     "characters)",
                     where, nm);
            return -1;
        }
        char flag[440];
        bprintf(flag, sizeof flag, "%s: output", where);
        if (rt_sound_format(nm, flag, b->format, b->format_given, &major, &subtype, e2)) {
            bprintf(err, REISSNER_ERRLEN, "%s", e2);
            return -1;
        }
    }
    {
        char **keys = malloc((size_t)G.nrow * sizeof *keys);
        if (!keys) return bprintf(err, REISSNER_ERRLEN, "out of memory"), -1;
        int bad = -1;
        for (int r = 0; r < G.nrow; r++) {
            char st[256];
            stem(G.rows[r].cell[G.out_col], st, sizeof st);
            /* "stem\n<row>" sorts by stem, then (zero-padded) row */
            keys[r] = malloc(strlen(st) + 16);
            if (keys[r]) sprintf(keys[r], "%s\n%09d", st, r);
            else bad = -2;
        }
        if (bad == -1) {
            qsort(keys, (size_t)G.nrow, sizeof *keys, cmp_str_idx);
            int first = -1, other = -1;
            for (int i = 1; i < G.nrow; i++) {
                size_t l1 = strchr(keys[i - 1], '\n') - keys[i - 1];
                size_t l2 = strchr(keys[i], '\n') - keys[i];
                if (l1 == l2 && !strncmp(keys[i - 1], keys[i], l1)) {
                    int r2 = atoi(keys[i] + l2 + 1), r1 = atoi(keys[i - 1] + l1 + 1);
                    if (first < 0 || r2 < first) first = r2, other = r1;
                }
            }
            if (first >= 0) {
                row_where(first, where, sizeof where);
                bprintf(err, REISSNER_ERRLEN,
                         "%s: output '%.200s' is already given by row %d ('%.200s'; the scene "
                         "and record files, STEM.ini and STEM.json, would be shared)",
                         where, G.rows[first].cell[G.out_col], other,
                         G.rows[other].cell[G.out_col]);
                bad = 1;
            }
        }
        for (int r = 0; r < G.nrow; r++) free(keys[r]);
        free(keys);
        if (bad == -2) return bprintf(err, REISSNER_ERRLEN, "out of memory"), -1;
        if (bad == 1) return -1;
    }
    /* the values: no tab or line break (--list prints them tab-separated) */
    for (int r = 0; r < G.nrow; r++)
        for (int c = 0; c < G.ncol; c++)
            if (strpbrk(G.rows[r].cell[c], "\t\r\n")) {
                row_where(r, where, sizeof where);
                bprintf(err, REISSNER_ERRLEN,
                         "%s: column %s: the value holds a tab or a line break (not accepted)",
                         where, G.col[c]);
                return -1;
            }
    if (!scenes) return 0;
    G.scenes = malloc((size_t)G.nrow * sizeof *G.scenes);
    G.parse_s = calloc((size_t)G.nrow, sizeof *G.parse_s);
    G.rep = malloc((size_t)G.nrow * sizeof *G.rep);
    if (!G.scenes || !G.parse_s || !G.rep) return bprintf(err, REISSNER_ERRLEN, "out of memory"), -1;
    reissner_scene base;
    if (b->scenefile && G.preset_col >= 0) {
        bprintf(err, REISSNER_ERRLEN,
                 "%s: a `%s` column with a base scene file ('%.200s'): the rows' presets would "
                 "replace it (give --preset, or set the keys in the manifest)",
                 src_name, G.col[G.preset_col], b->scenefile);
        return -1;
    }
    if (base_scene(b, NULL, &base, err)) return -1;
    for (int r = 0; r < G.nrow; r++) {
        double t0 = bu_now();
        reissner_scene *s = &G.scenes[r];
        row_where(r, where, sizeof where);
        const char *rp = G.preset_col >= 0 && *G.rows[r].cell[G.preset_col]
                             ? G.rows[r].cell[G.preset_col]
                             : NULL;
        if (rp) {
            if (base_scene(b, rp, s, e2)) {
                bprintf(err, REISSNER_ERRLEN, "%s: column %s: %s", where, G.col[G.preset_col],
                         e2);
                return -1;
            }
        } else {
            *s = base;
        }
        for (int c = 0; c < G.ncol; c++) {
            const char *v = G.rows[r].cell[c];
            if (c == G.out_col || c == G.preset_col || !*v) continue;
            if (reissner_scene_set(s, G.col[c], v, e2)) {
                bprintf(err, REISSNER_ERRLEN, "%s: column %s: %s", where, G.col[c], e2);
                return -1;
            }
        }
        if (reissner_scene_validate(s, e2)) {
            bprintf(err, REISSNER_ERRLEN, "%s: %s", where, e2);
            return -1;
        }
        if (s->sample_rate != floor(s->sample_rate)) {
            bprintf(err, REISSNER_ERRLEN,
                     "%s: synth.sample_rate = %.10g Hz is not a whole number of Hz (accepted: "
                     "an integer from 1000 to 1e6 Hz, the rate the file stores)",
                     where, s->sample_rate);
            return -1;
        }
        if (s->excite_kind == REISSNER_EXCITE_SIGNAL &&
            (!s->excite_file[0] || access(s->excite_file, R_OK))) {
            bprintf(err, REISSNER_ERRLEN,
                     "%s: excite.kind = signal needs a readable force file in excite.file "
                     "(relative to the current directory), not '%.200s'%s%s",
                     where, s->excite_file, s->excite_file[0] ? ": " : "",
                     s->excite_file[0] ? strerror(errno) : "");
            return -1;
        }
        G.parse_s[r] = bu_now() - t0;
    }
    /* the plans: each row runs on the plan of the first row of the manifest that differs from it
     * in light keys only (the reference solver has no retune: its rows plan alone) */
    int *reps = malloc((size_t)G.nrow * sizeof *reps), nreps = 0;
    if (!reps) return bprintf(err, REISSNER_ERRLEN, "out of memory"), -1;
    for (int r = 0; r < G.nrow; r++) {
        G.rep[r] = r;
        if (G.scenes[r].engine == REISSNER_ENGINE_REFERENCE) continue;
        for (int i = 0; i < nreps; i++)
            if (reissner_scene_heavy_difference(&G.scenes[reps[i]], &G.scenes[r]) < 0) {
                G.rep[r] = reps[i];
                break;
            }
        if (G.rep[r] == r) reps[nreps++] = r;
    }
    free(reps);
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Output files. */
static const char *outdir;

static void path_of(char *buf, size_t n, const char *name, const char *suffix)
{
    bprintf(buf, n, "%s/%s%s", outdir, name, suffix);
}

/* The temporary name of a row's file: DIR/.FILE.PID.tmp */
static void tmp_of(char *buf, size_t n, const char *file)
{
    bprintf(buf, n, "%s/.%s.%ld.tmp", outdir, file, (long)getpid());
}

/* 1 if `entry` (a name in DIR) is a temporary file of `file`: .FILE.DIGITS.tmp */
static int is_tmp_of(const char *entry, const char *file)
{
    size_t l = strlen(file);
    if (entry[0] != '.' || strncmp(entry + 1, file, l) || entry[l + 1] != '.') return 0;
    const char *p = entry + l + 2;
    if (*p < '0' || *p > '9') return 0;
    while (*p >= '0' && *p <= '9') p++;
    return !strcmp(p, ".tmp");
}

/* The temporary files in DIR when the job starts (a killed job's). */
static int scan_stale(void)
{
    DIR *d = opendir(outdir);
    if (!d) return -1;
    struct dirent *e;
    int cap = 0;
    while ((e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (e->d_name[0] != '.' || l < 5 || strcmp(e->d_name + l - 4, ".tmp")) continue;
        if (G.nstale == cap) {
            cap = cap ? 2 * cap : 16;
            char **ns = realloc(G.stale, (size_t)cap * sizeof *ns);
            if (!ns) break;
            G.stale = ns;
        }
        if (!(G.stale[G.nstale] = dupstr(e->d_name, l))) break;
        G.nstale++;
    }
    closedir(d);
    return 0;
}

/* Remove what a killed job left of these files of a row. */
static void remove_stale(const char *const *files, int nf)
{
    char p[1024];
    for (int i = 0; i < G.nstale; i++)
        for (int f = 0; f < nf; f++)
            if (G.stale[i][0] && is_tmp_of(G.stale[i], files[f])) {
                bprintf(p, sizeof p, "%s/%s", outdir, G.stale[i]);
                remove(p);
                G.stale[i][0] = 0;
            }
}

/* The scene as reissner_scene_write gives it (malloc'd). */
static char *scene_string(const reissner_scene *s)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    if (!f) return NULL;
    reissner_scene_write(s, f);
    fclose(f);
    return buf;
}

static int file_equals(const char *path, const char *text)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    size_t n = strlen(text), i = 0;
    int c, same = 1;
    while ((c = fgetc(f)) != EOF)
        if (i >= n || (char)c != text[i++]) {
            same = 0;
            break;
        }
    fclose(f);
    return same && i == n;
}

/* The row's scene with the plan's measured choices pinned, the scene file written next to its
 * sound: a row runs on the plan of row G.rep[r], retuned, and at orders >= 2 a fresh plan of the
 * row's own scene could measure another feeding set or source interval (MATH §6, D12), so that
 * reissner-render STEM.ini would not reproduce it.  On the Volterra engine at orders >= 2:
 * synth.feed = kfeed when it was 0 (auto) and synth.tolerance != 0, synth.source_interval = D
 * when it was 0 (auto) with synth.hold = cubic.  0 if a key pinned gets a value below 1 (a scene
 * file without the pins). */
static int pin_plan(const reissner_scene *s, int kfeed, int D, reissner_scene *out)
{
    int ok = 1;
    *out = *s;
    if (s->engine != REISSNER_ENGINE_VOLTERRA || s->order < 2) return 1;
    if (s->feed == 0 && s->tolerance != 0) out->feed = kfeed, ok &= kfeed >= 1;
    if (s->source_interval == 0 && s->synth_hold == REISSNER_HOLD_CUBIC)
        out->source_interval = D, ok &= D >= 1;
    return ok;
}

/* A row is complete when its record says ok, its scene file is its scene with the choices of
 * the plan it ran on pinned (pin_plan, the choices as the record gives them) and its sound has
 * the scene's frames and channels. */
static int row_complete(int r)
{
    const char *nm = G.rows[r].cell[G.out_col];
    char st[256], p[1024];
    stem(nm, st, sizeof st);
    path_of(p, sizeof p, st, ".json");
    FILE *f = fopen(p, "rb");
    if (!f) return 0;
    char *rec = NULL;
    size_t cap = 0;
    const ssize_t n = getline(&rec, &cap, f);
    fclose(f);
    int kf = 0, D = 0;
    const char *pl = n > 0 ? strstr(rec, "\"plan\":{\"kfeed\":") : NULL, *q;
    if (pl && sscanf(pl + strlen("\"plan\":{\"kfeed\":"), "%d", &kf) == 1 &&
        (q = strstr(pl, "\"source_interval\":")))
        D = atoi(q + strlen("\"source_interval\":"));
    const int ok = n > 0 && strstr(rec, "\"status\":\"ok\"");
    free(rec);
    reissner_scene pinned;
    if (!ok || !pin_plan(&G.scenes[r], kf, D, &pinned)) return 0;
    char *text = scene_string(&pinned);
    path_of(p, sizeof p, st, ".ini");
    int same = text && file_equals(p, text);
    free(text);
    if (!same) return 0;
    path_of(p, sizeof p, nm, "");
    SF_INFO info;
    memset(&info, 0, sizeof info);
    SNDFILE *sf = sf_open(p, SFM_READ, &info);
    if (!sf) return 0;
    sf_close(sf);
    const reissner_scene *s = &G.scenes[r];
    return info.frames == (sf_count_t)llround(s->duration * s->sample_rate) &&
           info.channels == s->n_outputs;
}

/* ---------------------------------------------------------------------------------------------
 * JSON (one line per record): strings escaped, non-finite numbers as null. */
static void jstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') fprintf(f, "\\%c", *p);
        else if (*p == '\n') fputs("\\n", f);
        else if (*p == '\t') fputs("\\t", f);
        else if (*p < 0x20 || *p == 0x7f) fprintf(f, "\\u%04x", *p);
        else fputc(*p, f);
    }
    fputc('"', f);
}

static void jnum(FILE *f, double x)
{
    if (isfinite(x)) fprintf(f, "%.10g", x);
    else fputs("null", f);
}

static void jkey(FILE *f, const char *k)
{
    jstr(f, k);
    fputc(':', f);
}

typedef struct {
    const char *error; /* NULL: ok */
    int rendered;      /* the run got to the end */
    double plan_s, synth_s, render_s, cpu_s, write_s;
    int shared;
    double peak[REISSNER_MAX_OUTPUTS];
    size_t clipped;
    double first_fault;
} row_result;

static const char *shard_text;

static void write_record(FILE *f, int r, const base_t *b, const row_result *res)
{
    const reissner_scene *s = &G.scenes[r];
    const char *nm = G.rows[r].cell[G.out_col];
    char st[256];
    stem(nm, st, sizeof st);
    strcat(st, ".ini");
    fputc('{', f);
    jkey(f, "row"), fprintf(f, "%d,", r);
    jkey(f, "output"), jstr(f, nm), fputc(',', f);
    jkey(f, "scene"), jstr(f, st), fputc(',', f);
    jkey(f, "status"), jstr(f, res->error ? "failed" : "ok"), fputc(',', f);
    if (res->error) jkey(f, "error"), jstr(f, res->error), fputc(',', f);
    jkey(f, "overrides"), fputc('{', f);
    int first = 1;
    for (int c = 0; c < G.ncol; c++) {
        if (c == G.out_col || !*G.rows[r].cell[c]) continue;
        if (!first) fputc(',', f);
        first = 0;
        jkey(f, G.col[c]), jstr(f, G.rows[r].cell[c]);
    }
    fputs("},", f);
    jkey(f, "base"), fputc('{', f);
    jkey(f, "preset"), b->preset ? jstr(f, b->preset) : (void)fputs("null", f), fputc(',', f);
    jkey(f, "scene_file"), b->scenefile ? jstr(f, b->scenefile) : (void)fputs("null", f);
    fputc(',', f), jkey(f, "set"), fputc('[', f);
    for (int i = 0; i < b->nsets; i++) {
        if (i) fputc(',', f);
        jstr(f, b->sets[i]);
    }
    fputs("]},", f);
    jkey(f, "engine"), jstr(f, s->engine == REISSNER_ENGINE_REFERENCE ? "reference" : "volterra");
    fputc(',', f), jkey(f, "order"), fprintf(f, "%d,", s->order);
    jkey(f, "sample_rate"), jnum(f, s->sample_rate), fputc(',', f);
    jkey(f, "duration"), jnum(f, s->duration), fputc(',', f);
    jkey(f, "frames"), fprintf(f, "%lld,", (long long)llround(s->duration * s->sample_rate));
    jkey(f, "channels"), fprintf(f, "%d", s->n_outputs);
    const reissner_modal *mb = G.ref ? reissner_reference_modal(G.ref)
                               : G.syn ? reissner_model_modal(reissner_synth_model(G.syn))
                                       : NULL;
    if (mb) {
        fputc(',', f), jkey(f, "modes"), fputc('{', f);
        jkey(f, "total"), fprintf(f, "%d,", mb->n);
        jkey(f, "dynamic"), fprintf(f, "%d,", mb->n_dynamic);
        jkey(f, "quasistatic"), fprintf(f, "%d,", mb->n - mb->n_dynamic);
        jkey(f, "families"), fputc('{', f);
        int fi = 0;
        for (int fam = 0; fam < REISSNER_NFAM; fam++) {
            if (mb->set.kmax[fam] < 0) continue;
            int cnt = 0, dyn = 0;
            for (int j = 0; j < mb->n; j++)
                if ((int)mb->modes[j].family == fam) cnt++, dyn += mb->modes[j].dynamic;
            if (fi++) fputc(',', f);
            jkey(f, reissner_family_name((reissner_family)fam)), fputc('{', f);
            jkey(f, "modes"), fprintf(f, "%d,", cnt);
            jkey(f, "dynamic"), fprintf(f, "%d,", dyn);
            jkey(f, "kmax"), fprintf(f, "%d,", mb->set.kmax[fam]);
            jkey(f, "first_order"), fprintf(f, "%d}", mb->set.first_order[fam]);
        }
        fputs("}}", f);
    }
    /* the plan's choices (its row: cost.plan_row), pinned in STEM.ini */
    if (G.syn && s->order >= 2) {
        const reissner_model *m = reissner_synth_model(G.syn);
        int kf;
        double fe, te;
        const int nf = reissner_model_feeding(m, &kf, NULL, &fe);
        const int D = reissner_model_source_interval(m, &te);
        fputc(',', f), jkey(f, "plan"), fputc('{', f);
        jkey(f, "kfeed"), fprintf(f, "%d,", kf);
        jkey(f, "feeding_modes"), fprintf(f, "%d,", nf);
        jkey(f, "feed_error_db"), jnum(f, fe), fputc(',', f);
        jkey(f, "source_interval"), fprintf(f, "%d,", D);
        jkey(f, "interval_error_db"), jnum(f, te), fputc('}', f);
    }
    if (res->rendered) {
        fputc(',', f), jkey(f, "peak"), fputc('[', f);
        for (int o = 0; o < s->n_outputs; o++) {
            char name[64];
            reissner_output_name(&s->outputs[o], name, sizeof name);
            if (o) fputc(',', f);
            fputc('{', f), jkey(f, "channel"), jstr(f, name), fputc(',', f);
            jkey(f, "peak"), jnum(f, res->peak[o]), fputc(',', f);
            jkey(f, "peak_db"), jnum(f, res->peak[o] > 0 ? 20 * log10(res->peak[o]) : -INFINITY);
            fputc('}', f);
        }
        fputs("],", f);
        jkey(f, "clipped"), fprintf(f, "%zu", res->clipped);
    }
    if (res->rendered && G.syn) {
        reissner_synth_status ss;
        reissner_synth_get_status(G.syn, &ss);
        fputc(',', f), jkey(f, "indicators"), fputc('{', f);
        jkey(f, "kc_ratio_max"), jnum(f, ss.kc_ratio_max), fputc(',', f);
        jkey(f, "kc_warnings"), fprintf(f, "%lu,", ss.kc_warnings);
        jkey(f, "rho31_max"), jnum(f, ss.rho31_max), fputc(',', f);
        jkey(f, "rho31_warnings"), fprintf(f, "%lu,", ss.rho31_warnings);
        jkey(f, "feed_share_max"), jnum(f, ss.feed_share_max), fputc(',', f);
        jkey(f, "feed_budget"), jnum(f, ss.feed_budget), fputc(',', f);
        jkey(f, "feed_warnings"), fprintf(f, "%lu,", ss.feed_warnings);
        jkey(f, "spin_max"), jnum(f, ss.spin_max), fputc(',', f);
        jkey(f, "spin_warnings"), fprintf(f, "%lu,", ss.spin_warnings);
        jkey(f, "renorm_cents_max"), jnum(f, ss.renorm_cents_max), fputc(',', f);
        jkey(f, "renorm_clamps"), fprintf(f, "%lu,", ss.renorm_clamps);
        jkey(f, "renorm_rho_max"), jnum(f, ss.renorm_rho_max), fputc(',', f);
        jkey(f, "renorm_rho_warnings"), fprintf(f, "%lu},", ss.renorm_rho_warnings);
        jkey(f, "faults"), fprintf(f, "%lu", ss.faults);
    }
    if (res->rendered && G.ref) {
        reissner_reference_stats rs;
        reissner_reference_get_stats(G.ref, &rs);
        fputc(',', f), jkey(f, "reference"), fputc('{', f);
        jkey(f, "iterations_per_step"),
            jnum(f, rs.steps ? (double)rs.iterations / rs.steps : 0.0), fputc(',', f);
        jkey(f, "refined"), fprintf(f, "%lu,", rs.refined);
        jkey(f, "unconverged"), fprintf(f, "%lu,", rs.failures);
        jkey(f, "resets"), fprintf(f, "%lu},", rs.resets);
        jkey(f, "faults"), fprintf(f, "%lu", rs.failures + rs.resets);
    }
    const double dur = s->duration;
    fputc(',', f), jkey(f, "cost"), fputc('{', f);
    jkey(f, "parse_s"), jnum(f, G.parse_s[r]), fputc(',', f);
    jkey(f, "plan"), jstr(f, res->shared ? "shared" : "new"), fputc(',', f);
    jkey(f, "plan_row"), fprintf(f, "%d,", G.rep[r]);
    jkey(f, "plan_s"), jnum(f, res->plan_s), fputc(',', f);
    jkey(f, "synth_s"), jnum(f, res->synth_s), fputc(',', f);
    jkey(f, "startup_s"), jnum(f, G.parse_s[r] + res->plan_s + res->synth_s), fputc(',', f);
    jkey(f, "render_s"), jnum(f, res->render_s), fputc(',', f);
    jkey(f, "render_cpu_s"), jnum(f, res->cpu_s), fputc(',', f);
    jkey(f, "write_s"), jnum(f, res->write_s), fputc(',', f);
    jkey(f, "realtime_factor"), jnum(f, res->render_s > 0 ? dur / res->render_s : INFINITY);
    fputs("},", f);
    char host[256] = "", when[32] = "";
    if (gethostname(host, sizeof host - 1)) host[0] = 0;
    host[sizeof host - 1] = 0;
    time_t now = time(NULL);
    struct tm tmv;
    if (gmtime_r(&now, &tmv)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
    jkey(f, "library_version"), jstr(f, reissner_version()), fputc(',', f);
    jkey(f, "tool"), jstr(f, PROG), fputc(',', f);
    jkey(f, "shard"), jstr(f, shard_text), fputc(',', f);
    jkey(f, "host"), jstr(f, host), fputc(',', f);
    jkey(f, "finished"), jstr(f, when);
    fputs("}\n", f);
}

/* Write `text` (or, with text NULL, the record of row r) to DIR/FILE through a temporary. */
static int write_atomic(const char *file, const char *text, int r, const base_t *b,
                        const row_result *res, char *err)
{
    char tmp[1024], fin[1024];
    tmp_of(tmp, sizeof tmp, file);
    path_of(fin, sizeof fin, file, "");
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        bprintf(err, REISSNER_ERRLEN, "%.400s: %s", tmp, strerror(errno));
        return -1;
    }
    if (text) fputs(text, f);
    else write_record(f, r, b, res);
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, fin)) {
        bprintf(err, REISSNER_ERRLEN, "%.400s: %s", bad ? tmp : fin, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * One row: plan (or share), render, write.  0 ok, 1 the row failed (recorded), -1 the record
 * itself could not be written. */
static int run_row(int r, const base_t *b, row_result *res, char *errbuf)
{
    const reissner_scene *s = &G.scenes[r];
    const char *nm = G.rows[r].cell[G.out_col];
    char st[256], ini[300], json[300], tmp[1024], fin[1024], prog[400];
    char e2[REISSNER_ERRLEN];
    stem(nm, st, sizeof st);
    bprintf(ini, sizeof ini, "%s.ini", st);
    bprintf(json, sizeof json, "%s.json", st);
    bprintf(prog, sizeof prog, PROG ": row %d (%s)", r, nm);
    const char *files[3] = {nm, ini, json};
    remove_stale(files, 3);
    memset(res, 0, sizeof *res);
    res->first_fault = -1;
    free_row_buffers();
    SNDFILE *out = NULL;
    const int rep = G.rep[r];
    /* the plan */
    double t0 = bu_now();
    if (s->engine == REISSNER_ENGINE_REFERENCE) {
        if (reissner_reference_create(s, &G.ref, e2)) goto failed;
        res->plan_s = bu_now() - t0;
    } else {
        if (G.model_rep != rep) {
            reissner_model_free(G.model);
            G.model = NULL;
            G.model_rep = -1;
            if (reissner_model_create(&G.scenes[rep], &G.model, e2)) goto failed;
            G.model_rep = rep;
            res->plan_s = bu_now() - t0;
        } else {
            res->shared = 1;
        }
        double t1 = bu_now();
        if (reissner_synth_create(G.model, &G.syn, e2)) goto failed;
        if (r != rep && reissner_synth_retune(G.syn, s, e2)) goto failed;
        res->synth_s = bu_now() - t1;
    }
    /* the sound, to a temporary name */
    const size_t total = (size_t)llround(s->duration * s->sample_rate);
    const int nch = s->n_outputs;
    int major, subtype;
    if (rt_sound_format(nm, "output", b->format, b->format_given, &major, &subtype, e2))
        goto failed;
    SF_INFO info;
    memset(&info, 0, sizeof info);
    info.samplerate = (int)llround(s->sample_rate);
    info.channels = nch;
    info.format = major | subtype;
    if (!sf_format_check(&info)) {
        bprintf(e2, sizeof e2, "output '%s': this container does not take --format %s", nm,
                 b->format);
        goto failed;
    }
    tmp_of(tmp, sizeof tmp, nm);
    out = sf_open(tmp, SFM_WRITE, &info);
    if (!out) {
        bprintf(e2, sizeof e2, "%.400s: %s", tmp, sf_strerror(NULL));
        goto failed;
    }
    {
        static char com[2048];
        rt_channel_comment(s, 0, 0, com, sizeof com);
        sf_set_string(out, SF_STR_COMMENT, com);
        sf_set_string(out, SF_STR_SOFTWARE, "libreissner " PROG);
    }
    long frames = 0;
    if (s->excite_kind == REISSNER_EXCITE_SIGNAL &&
        rt_read_force(s->excite_file, "excite.file", s->sample_rate, &G.force_file, &frames, e2))
        goto failed;
    G.data = malloc(total * (size_t)nch * sizeof *G.data + 1);
    G.interleaved = malloc(total * (size_t)nch * sizeof *G.interleaved + 1);
    G.force = calloc(total + 2, sizeof *G.force);
    if (!G.data || !G.interleaved || !G.force) {
        bprintf(e2, sizeof e2, "out of memory for %zu frames", total);
        goto failed;
    }
    rt_force(s, G.force_file, frames, total, G.force);
    double t2 = bu_now(), c2 = bu_cpu_now();
    int faulted = rt_process(G.syn, G.ref, 0, G.force, total, nch, G.data, &res->first_fault, 0,
                             prog);
    res->render_s = bu_now() - t2;
    res->cpu_s = bu_cpu_now() - c2;
    res->rendered = 1;
    if (G.syn) rt_warn_status(G.syn, s, res->first_fault, prog);
    double t3 = bu_now();
    for (size_t i = 0; i < total * (size_t)nch; i++) {
        double a = fabs(G.data[i]);
        if (a > res->peak[i % nch]) res->peak[i % nch] = a;
        if (subtype != SF_FORMAT_FLOAT && a > 1.0) res->clipped++;
        G.interleaved[i] = (float)G.data[i];
    }
    if (subtype != SF_FORMAT_FLOAT) sf_command(out, SFC_SET_CLIPPING, NULL, SF_TRUE);
    sf_count_t wrote = sf_writef_float(out, G.interleaved, (sf_count_t)total);
    int cerr = sf_close(out);
    out = NULL;
    if (wrote != (sf_count_t)total || cerr) {
        bprintf(e2, sizeof e2, "%.400s: writing failed (%lld of %zu frames): %s", tmp,
                 (long long)wrote, total, sf_error_number(cerr));
        goto failed;
    }
    /* a fault, an unconverged reference or a diverged order 3 is a failed row */
    if (G.syn) {
        reissner_synth_status ss;
        reissner_synth_get_status(G.syn, &ss);
        if (ss.faults) {
            bprintf(e2, sizeof e2, "%lu non-finite values were met (first near t = %.4f s); "
                     "the synth was reset to silence each time", ss.faults,
                     res->first_fault / s->sample_rate);
            goto failed;
        }
        if (s->order >= 3 && ss.rho31_max > REISSNER_RHO31_DIVERGED) {
            const int rn = s->series == REISSNER_SERIES_RENORMALISED;
            bprintf(e2, sizeof e2, "the series diverged: rho31 reached %.3g (> %g; its domain "
                     "ends near %g): use %s, lower excite.amplitude, add loss, or synth.engine = "
                     "reference", ss.rho31_max, REISSNER_RHO31_DIVERGED,
                     rn ? REISSNER_RHO31_RENORM_LIMIT : REISSNER_RHO31_LIMIT,
                     rn ? "synth.order = 1 or 2 (renormalised)"
                        : "synth.series = renormalised (the resonators glide)");
            goto failed;
        }
    } else {
        reissner_reference_stats rs;
        reissner_reference_get_stats(G.ref, &rs);
        if (faulted || rs.failures || rs.resets) {
            bprintf(e2, sizeof e2, "the reference solver left %lu steps unconverged and reset "
                     "%lu times: the output is not the exact solution", rs.failures, rs.resets);
            goto failed;
        }
    }
    path_of(fin, sizeof fin, nm, "");
    if (rename(tmp, fin)) {
        bprintf(e2, sizeof e2, "%.400s: %s", fin, strerror(errno));
        goto failed;
    }
    free(G.scene_text);
    {
        const reissner_model *m = reissner_synth_model(G.syn); /* NULL for the reference */
        int kf = 0;
        reissner_model_feeding(m, &kf, NULL, NULL);
        reissner_scene pinned;
        pin_plan(s, kf, reissner_model_source_interval(m, NULL), &pinned);
        G.scene_text = scene_string(&pinned);
    }
    if (!G.scene_text) {
        bprintf(e2, sizeof e2, "out of memory writing the scene");
        goto failed;
    }
    if (write_atomic(ini, G.scene_text, 0, b, res, e2)) goto failed;
    res->write_s = bu_now() - t3;
    if (write_atomic(json, NULL, r, b, res, e2)) {
        bprintf(errbuf, REISSNER_ERRLEN, "%s", e2);
        return -1;
    }
    return 0;
failed:
    if (out) sf_close(out);
    tmp_of(tmp, sizeof tmp, nm);
    remove(tmp);
    /* what an earlier run left of this row no longer belongs to it */
    path_of(fin, sizeof fin, nm, "");
    remove(fin);
    path_of(fin, sizeof fin, ini, "");
    remove(fin);
    bprintf(errbuf, REISSNER_ERRLEN, "%s", e2);
    res->error = errbuf;
    if (write_atomic(json, NULL, r, b, res, e2)) {
        bprintf(errbuf, REISSNER_ERRLEN, "%s (and the record: %s)", res->error, e2);
        return -1;
    }
    return 1;
}

/* ---------------------------------------------------------------------------------------------
 * --collect: the records, one line each, in manifest order. */
static int collect(const char *index_path, int quiet)
{
    char p[1024], err[REISSNER_ERRLEN], defpath[1024];
    if (!index_path) {
        bprintf(defpath, sizeof defpath, "%s/index.jsonl", outdir);
        index_path = defpath;
    }
    char tmp[1100];
    bprintf(tmp, sizeof tmp, "%s.%ld.tmp", index_path, (long)getpid());
    FILE *out = fopen(tmp, "wb");
    if (!out) {
        bprintf(err, sizeof err, "--index '%.400s': %s", tmp, strerror(errno));
        return fail(err);
    }
    int ok = 0, failed = 0, missing = 0;
    char *line = NULL;
    size_t cap = 0;
    for (int r = 0; r < G.nrow; r++) {
        const char *nm = G.rows[r].cell[G.out_col];
        char st[256];
        stem(nm, st, sizeof st);
        path_of(p, sizeof p, st, ".json");
        FILE *f = fopen(p, "rb");
        ssize_t n = f ? getline(&line, &cap, f) : -1;
        if (f) fclose(f);
        while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = 0;
        int is_ok = n > 0 && strstr(line, "\"status\":\"ok\"");
        path_of(p, sizeof p, nm, "");
        if (n <= 0 || line[0] != '{' || line[n - 1] != '}' || (is_ok && access(p, R_OK))) {
            fprintf(out, "{\"row\":%d,\"output\":", r);
            jstr(out, nm);
            fputs(",\"status\":\"missing\"}\n", out);
            missing++;
            continue;
        }
        fprintf(out, "%s\n", line);
        if (is_ok) ok++;
        else failed++;
    }
    free(line);
    int bad = ferror(out);
    bad |= fclose(out) != 0;
    if (bad || rename(tmp, index_path)) {
        bprintf(err, sizeof err, "--index '%.400s': %s", index_path, strerror(errno));
        remove(tmp);
        return fail(err);
    }
    int strays = 0;
    DIR *d = opendir(outdir);
    struct dirent *e;
    while (d && (e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (e->d_name[0] == '.' && l > 4 && !strcmp(e->d_name + l - 4, ".tmp")) strays++;
    }
    if (d) closedir(d);
    if (!quiet || failed || missing)
        printf("collect: %d rows: %d ok, %d failed, %d missing; wrote %s\n", G.nrow, ok, failed,
               missing, index_path);
    if (strays)
        printf("collect: %d temporary files in %s (of a job killed or still running; a rerun "
               "of their rows removes them)\n",
               strays, outdir);
    cleanup();
    return failed || missing ? 1 : 0;
}

/* ---------------------------------------------------------------------------------------------
 * The order the job runs its rows in: by plan, then by index (each plan made once a job). */
static int cmp_by_plan(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    if (G.rep[x] != G.rep[y]) return G.rep[x] < G.rep[y] ? -1 : 1;
    return (x > y) - (x < y);
}

static int parse_index(const char *flag, const char *v, long *out, char *err)
{
    char *e;
    errno = 0;
    long x = strtol(v, &e, 10);
    if (e == v || *e || errno || x < 0) {
        bprintf(err, REISSNER_ERRLEN, "%s '%.100s': not a whole number >= 0", flag, v);
        return -1;
    }
    *out = x;
    return 0;
}

int main(int argc, char **argv)
{
    char err[REISSNER_ERRLEN];
    base_t b = {0};
    b.format = "float";
    const char *manifest = NULL, *index_path = NULL, *write_manifest = NULL, *shard = NULL,
               *row_opt = NULL;
    int quiet = 0, list = 0, pending = 0, do_collect = 0, ngrid = 0;
    const char *grid[MAX_GRID];
    static const char *sets[256];
    b.sets = sets;
    outdir = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        static const char *const valued[] = {"--preset", "--set", "-m", "--manifest", "--grid",
                                             "-o", "--shard", "--row", "--format", "--index",
                                             "--write-manifest", NULL};
        int takes = 0;
        for (int k = 0; valued[k]; k++) takes |= !strcmp(a, valued[k]);
        if (takes) {
            if (i + 1 >= argc) {
                bprintf(err, sizeof err, "option %s needs a value", a);
                return fail(err);
            }
            const char *v = argv[++i];
            if (!strcmp(a, "--preset")) b.preset = v;
            else if (!strcmp(a, "--set")) {
                if (b.nsets >= 256) return fail("--set: more than 256");
                sets[b.nsets++] = v;
            } else if (!strcmp(a, "-m") || !strcmp(a, "--manifest")) manifest = v;
            else if (!strcmp(a, "--grid")) {
                if (ngrid >= MAX_GRID) return fail("--grid: more than 16 keys");
                grid[ngrid++] = v;
            } else if (!strcmp(a, "-o")) outdir = v;
            else if (!strcmp(a, "--shard")) shard = v;
            else if (!strcmp(a, "--row")) row_opt = v;
            else if (!strcmp(a, "--format")) b.format = v, b.format_given = 1;
            else if (!strcmp(a, "--index")) index_path = v;
            else write_manifest = v;
        } else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--list")) list = 1;
        else if (!strcmp(a, "--pending")) pending = 1;
        else if (!strcmp(a, "--collect")) do_collect = 1;
        else if (a[0] == '-' && a[1]) {
            bprintf(err, sizeof err, "unknown option '%s' (see --help)", a);
            return fail(err);
        } else if (b.scenefile) {
            bprintf(err, sizeof err, "more than one scene file: '%s' and '%s'", b.scenefile, a);
            return fail(err);
        } else {
            b.scenefile = a;
        }
    }
    /* the combinations */
    if (b.scenefile && b.preset) return fail("give either a scene file or --preset, not both");
    if (manifest && ngrid) return fail("give either -m MANIFEST or --grid, not both");
    if (!manifest && !ngrid)
        return fail("no rows: give -m MANIFEST.csv or --grid K=SPEC (see --help)");
    if (write_manifest && !ngrid) return fail("--write-manifest writes the rows of --grid");
    if (write_manifest && (list || do_collect || shard || row_opt || outdir))
        return fail("--write-manifest only writes the manifest: no -o, --shard, --row, --list "
                    "or --collect with it");
    if (list && do_collect) return fail("give either --list or --collect, not both");
    if (pending && !list) return fail("--pending goes with --list");
    if (pending && !outdir) return fail("--list --pending needs -o DIR (where the outputs are)");
    if (!outdir && !list && !write_manifest) return fail("no output directory: give -o DIR");
    if (shard && row_opt) return fail("give either --shard I/N or --row I, not both");
    if (do_collect && (shard || row_opt))
        return fail("--collect reads every row's record: no --shard or --row with it");
    if (index_path && !do_collect) return fail("--index goes with --collect");
    long si = 0, sn = 1, row = -1;
    if (shard) {
        const char *sl = strchr(shard, '/');
        char ibuf[32];
        if (!sl || (size_t)(sl - shard) >= sizeof ibuf) {
            bprintf(err, sizeof err, "--shard '%.100s': expected I/N (0 <= I < N), e.g. 0/8",
                     shard);
            return fail(err);
        }
        memcpy(ibuf, shard, (size_t)(sl - shard));
        ibuf[sl - shard] = 0;
        char fi[160], fn[160];
        bprintf(fi, sizeof fi, "--shard '%.100s': I", shard);
        bprintf(fn, sizeof fn, "--shard '%.100s': N", shard);
        if (parse_index(fi, ibuf, &si, err) || parse_index(fn, sl + 1, &sn, err))
            return fail(err);
        if (sn < 1 || si >= sn) {
            bprintf(err, sizeof err,
                     "--shard '%s': I = %ld is not in 0 .. N - 1 = %ld (accepted: 0 <= I < N, "
                     "N >= 1; a Slurm array runs --array=0-%ld)",
                     shard, si, sn - 1, sn > 1 ? sn - 1 : 0);
            if (sn < 1)
                bprintf(err, sizeof err, "--shard '%s': N = %ld (accepted: N >= 1)", shard, sn);
            return fail(err);
        }
    }
    if (row_opt && parse_index("--row", row_opt, &row, err)) return fail(err);
    static char shard_buf[64];
    if (row >= 0) bprintf(shard_buf, sizeof shard_buf, "row %ld", row);
    else bprintf(shard_buf, sizeof shard_buf, "%ld/%ld", si, sn);
    shard_text = shard_buf;

    /* the rows */
    if (ngrid) {
        gaxis ax[MAX_GRID];
        int na = 0, st = 0;
        for (; na < ngrid && !st; na++) st = grid_axis(grid[na], &ax[na], err);
        if (!st) st = grid_rows(ax, na, err);
        grid_free(ax, na);
        if (st) return fail(err);
        src_name = "--grid";
    } else {
        if (load_manifest(manifest, err)) return fail(err);
        src_name = manifest;
    }
    if (row >= G.nrow) {
        bprintf(err, sizeof err, "--row %ld: the manifest has rows 0 .. %d", row, G.nrow - 1);
        return fail(err);
    }
    if (write_manifest) {
        FILE *f = strcmp(write_manifest, "-") ? fopen(write_manifest, "wb") : stdout;
        if (!f) {
            bprintf(err, sizeof err, "--write-manifest '%.300s': %s", write_manifest,
                     strerror(errno));
            return fail(err);
        }
        for (int r = -1; r < G.nrow; r++)
            for (int c = 0; c < G.ncol; c++) {
                csv_field(f, r < 0 ? G.col[c] : G.rows[r].cell[c]);
                fputc(c + 1 < G.ncol ? ',' : '\n', f);
            }
        int bad = ferror(f);
        if (f != stdout) bad |= fclose(f) != 0;
        else bad |= fflush(f) != 0;
        if (bad) {
            bprintf(err, sizeof err, "--write-manifest '%.300s': write error", write_manifest);
            return fail(err);
        }
        cleanup();
        return 0;
    }
    if (check_rows(&b, !do_collect, err)) return fail(err);
    if (do_collect) return collect(index_path, quiet);

    /* the job's rows */
    G.order = malloc((size_t)G.nrow * sizeof *G.order);
    if (!G.order) return fail("out of memory");
    int nj = 0;
    for (int r = 0; r < G.nrow; r++)
        if (row >= 0 ? r == row : r % sn == si) G.order[nj++] = r;
    if (list) {
        for (int j = 0; j < nj; j++) {
            const int r = G.order[j];
            if (pending && row_complete(r)) continue;
            printf("%d\t%s", r, G.rows[r].cell[G.out_col]);
            for (int c = 0; c < G.ncol; c++)
                if (c != G.out_col && *G.rows[r].cell[c])
                    printf("\t%s=%s", G.col[c], G.rows[r].cell[c]);
            printf("\n");
        }
        cleanup();
        return 0;
    }
    qsort(G.order, (size_t)nj, sizeof *G.order, cmp_by_plan);
    if (mkdir(outdir, 0777) && errno != EEXIST) {
        bprintf(err, sizeof err, "-o '%.300s': %s", outdir, strerror(errno));
        return fail(err);
    }
    if (scan_stale()) {
        bprintf(err, sizeof err, "-o '%.300s': %s", outdir, strerror(errno));
        return fail(err);
    }
    int done = 0, skipped = 0, failed = 0, plans = 0, shared = 0, fatal = 0;
    double parse_sum = 0, plan_sum = 0, synth_sum = 0, render_sum = 0, t_job = bu_now();
    for (int j = 0; j < nj && !fatal; j++) {
        const int r = G.order[j];
        const char *nm = G.rows[r].cell[G.out_col];
        if (row_complete(r)) {
            skipped++;
            if (!quiet) printf("row %d %s: complete, skipped\n", r, nm);
            fflush(stdout);
            continue;
        }
        row_result res;
        char rerr[REISSNER_ERRLEN];
        int st = run_row(r, &b, &res, rerr);
        if (st) {
            failed++;
            fprintf(stderr, PROG ": row %d (%s): %s\n", r, nm, rerr);
            if (st < 0) fatal = 1; /* the output directory refuses the record: stop */
        } else {
            done++;
        }
        parse_sum += G.parse_s[r];
        plans += !res.shared && res.plan_s > 0;
        shared += res.shared;
        plan_sum += res.plan_s;
        synth_sum += res.synth_s;
        render_sum += res.render_s;
        if (!quiet && !st)
            printf("row %d %s: ok, plan %s %.1f ms, start-up %.2f ms, render %.1f ms\n", r, nm,
                   res.plan_s > 0 ? "new" : "shared", 1e3 * res.plan_s,
                   1e3 * (G.parse_s[r] + res.plan_s + res.synth_s), 1e3 * res.render_s);
        fflush(stdout);
    }
    const int ran = done + failed;
    printf("sweep %s: %d rows: %d rendered, %d skipped (complete), %d failed; %d plans for %d "
           "rows (%d shared); start-up per rendered row: parse %.3f ms, plan %.2f ms, synth "
           "%.3f ms; render %.1f ms; %.2f s in all\n",
           shard_text, nj, done, skipped, failed, plans, ran, shared,
           ran ? 1e3 * parse_sum / ran : 0.0, ran ? 1e3 * plan_sum / ran : 0.0,
           ran ? 1e3 * synth_sum / ran : 0.0, ran ? 1e3 * render_sum / ran : 0.0,
           bu_now() - t_job);
    cleanup();
    return failed ? 1 : 0;
}
