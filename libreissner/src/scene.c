/* libreissner — scenes: presets, the key setter, INI scene files, validation and the writer
 * (MATH §7; keys, ranges and presets are documented in docs/SCENES.md).
 *
 * Everything is driven by one key table (keys[] below): the setter, the file loader, the
 * validation of a scene filled in by hand, the writer and the error messages all read their
 * ranges and names from it, so they cannot disagree.
 *
 * Files are read with inih through a line reader of our own (ini_parse_stream), which
 *   - counts lines, so that errors raised in the handler carry "FILE:LINE:" (the Debian build of
 *     inih is compiled with INI_HANDLER_LINENO = 0, and that cannot be changed from here);
 *   - reports syntax errors and unknown [section] headers on their own line, with the text;
 *   - strips leading whitespace, so an indented line is never taken for one of inih's multi-line
 *     continuations (which would silently append to the previous key);
 *   - hands values that do not fit in inih's 200-byte line buffer to the handler through a side
 *     channel (long listen lists written at full precision, long paths), and rejects lines > 4 KiB.
 * A load works on a copy of the scene and commits it only on success. */
#include <locale.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <ini.h>
#include "internal.h"
#include "strategy.h"
#include "reissner/scene.h"

/* The Volterra order of the presets: 1 (orders 2 and 3 are opt-in; their cost:
 * docs/PERFORMANCE.md). */
#define REISSNER_DEFAULT_ORDER 1

/* ---------------------------------------------------------------------------------------------
 * Small string helpers (C99, ASCII, locale independent)
 * ------------------------------------------------------------------------------------------- */

static int is_ws(int c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}


static char *lskip(char *p)
{
    while (*p && is_ws((unsigned char)*p)) p++;
    return p;
}

static void rstrip(char *p)
{
    size_t n = strlen(p);
    while (n > 0 && is_ws((unsigned char)p[n - 1])) p[--n] = '\0';
}

/* Copy at most n-1 bytes and terminate (snprintf "%s" without the truncation warnings). */

/* Levenshtein distance, case-insensitive; large for long strings. */
static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i, j;
    int row[65], prev;
    if (la > 64 || lb > 64) return 1000;
    for (j = 0; j <= lb; j++) row[j] = (int)j;
    for (i = 1; i <= la; i++) {
        prev = row[0];
        row[0] = (int)i;
        for (j = 1; j <= lb; j++) {
            int cost = rs_lower((unsigned char)a[i - 1]) != rs_lower((unsigned char)b[j - 1]);
            int best = prev + cost;
            if (row[j] + 1 < best) best = row[j] + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            prev = row[j];
            row[j] = best;
        }
    }
    return row[lb];
}

/* Is `d` (an edit distance to a word of length len) close enough to suggest it? */
static int close_enough(int d, size_t len) { return d <= 2 || (size_t)d * 3 <= len; }

/* The C locale's number syntax regardless of the process locale: the decimal point is always
 * '.', in what we read and in what we write. */
static char locale_point(void)
{
    const struct lconv *lc = localeconv();
    const char *dp = lc ? lc->decimal_point : NULL;
    return (dp && dp[0] && !dp[1]) ? dp[0] : '.';
}

static double c_strtod(const char *t, size_t *used)
{
    char d = locale_point(), buf[128], *e;
    double v;
    size_t i;
    if (d == '.') {
        v = strtod(t, &e);
        *used = (size_t)(e - t);
        return v;
    }
    for (i = 0; t[i] && i < sizeof buf - 1; i++) {
        if (t[i] == d) break; /* the locale's point is not ours: the number ends there */
        buf[i] = t[i] == '.' ? d : t[i];
    }
    buf[i] = '\0';
    v = strtod(buf, &e);
    *used = (size_t)(e - buf);
    return v;
}

/* "%.*g" with precision prec, always with '.' as the decimal point. */
static void fmt_num(char *buf, size_t n, int prec, double v)
{
    char d = locale_point(), *q;
    snprintf(buf, n, "%.*g", prec, v);
    if (d != '.' && (q = strchr(buf, d)) != NULL) *q = '.';
}

/* The shortest of %.15g, %.16g, %.17g that reads back to exactly v (%.17g always does), so that
 * written files are exact and still readable (0.65, not 0.65000000000000002). */
static void fmt_exact(char *buf, size_t n, double v)
{
    int prec;
    for (prec = 15; prec <= 17; prec++) {
        size_t used = 0;
        fmt_num(buf, n, prec, v);
        if (c_strtod(buf, &used) == v && buf[used] == '\0') return;
    }
}

/* Parse a whole string as one finite number.  Returns 0, or -1 with a reason in why. */
static int parse_number(const char *t, double *v, char *why, size_t wn)
{
    size_t used = 0;
    double x;
    if (!*t) {
        snprintf(why, wn, "is empty, expected a number");
        return -1;
    }
    x = c_strtod(t, &used);
    if (used == 0) {
        snprintf(why, wn, "is not a number");
        return -1;
    }
    if (t[used] != '\0') {
        snprintf(why, wn, "is not a number: unexpected '%.24s' after '%.*s'%s", t + used,
                 (int)(used < 40 ? used : 40), t,
                 (t[used] == '#' || strchr(t + used, '#')) ? "; inline comments start with ';'"
                                                           : "");
        return -1;
    }
    if (!isfinite(x)) {
        snprintf(why, wn, "is not a finite number");
        return -1;
    }
    *v = x;
    return 0;
}

/* Split a list "a, b c,d" on commas and/or whitespace. */
#define TOKMAX 64
#define LISTMAX (REISSNER_MAX_OUTPUTS + 1)
typedef struct {
    int n;
    char t[LISTMAX][TOKMAX];
} toklist;

static int split_list(const char *s, toklist *L, int max, char *why, size_t wn)
{
    const char *p = s;
    L->n = 0;
    while (*p && is_ws((unsigned char)*p)) p++;
    if (!*p) {
        snprintf(why, wn, "is empty");
        return -1;
    }
    for (;;) {
        const char *b = p;
        size_t len;
        while (*p && *p != ',' && !is_ws((unsigned char)*p)) p++;
        len = (size_t)(p - b);
        if (len == 0) {
            snprintf(why, wn, "has an empty item");
            return -1;
        }
        if (L->n >= max || L->n >= LISTMAX) {
            snprintf(why, wn, "has more than %d items", max);
            return -1;
        }
        if (len >= TOKMAX) {
            snprintf(why, wn, "has an item longer than %d characters", TOKMAX - 1);
            return -1;
        }
        memcpy(L->t[L->n], b, len);
        L->t[L->n][len] = '\0';
        L->n++;
        while (*p && is_ws((unsigned char)*p)) p++;
        if (*p == ',') {
            p++;
            while (*p && is_ws((unsigned char)*p)) p++;
            if (!*p) {
                snprintf(why, wn, "ends with a comma");
                return -1;
            }
        }
        if (!*p) return 0;
    }
}

/* ---------------------------------------------------------------------------------------------
 * The key table
 * ------------------------------------------------------------------------------------------- */

enum { S_SCENE, S_STRING, S_LOSS, S_EXCITE, S_LISTEN, S_SYNTH, S_REFERENCE, S_COUNT };
static const char *const section_names[S_COUNT] = {"scene",  "string", "loss",     "excite",
                                                   "listen", "synth",  "reference"};

enum {
    K_PRESET,
    K_LENGTH, K_RADIUS, K_AREA, K_INERTIA, K_POLAR, K_DENSITY, K_YOUNG, K_SHEAR, K_POISSON,
    K_SHEAR_COEF, K_TENSION, K_YIELD, K_TWIST,
    K_SIGMA0, K_SIGMA1, K_T60_LOW, K_F_LOW, K_T60_HIGH, K_F_HIGH,
    K_EX_KIND, K_EX_TYPE, K_EX_FRAME, K_EX_POSITION, K_EX_DIRECTION, K_EX_AMPLITUDE,
    K_EX_DURATION, K_EX_WIDTH, K_EX_TIME, K_EX_HOLD, K_EX_FILE,
    K_LI_POSITION, K_LI_QUANTITY,
    K_SY_ORDER, K_SY_CUTOFF, K_SY_MODES, K_SY_RATE, K_SY_DURATION, K_SY_OVERSAMPLE, K_SY_INTERVAL, K_SY_HOLD,
    K_SY_ENGINE, K_SY_STRATEGY, K_SY_FAMILIES, K_SY_QUASISTATIC, K_SY_TOLERANCE, K_SY_FEED,
    K_SY_SERIES,
    K_RF_ORDER, K_RF_CAP, K_RF_SUBSTEPS, K_RF_INTEGRATOR, K_RF_TOLERANCE,
    K_COUNT
};

typedef enum { T_REAL, T_INT, T_ENUM, T_DIR, T_FILE, T_LPOS, T_LQTY, T_PRESET } ktype;

#define F_ZERO 1u  /* 0 is accepted besides [lo, hi] (a special meaning, see note) */
#define F_LOPEN 2u /* lo itself excluded */
#define F_HOPEN 4u /* hi itself excluded */

/* Light keys change what a planned model runs with, not the plan (reissner_synth_retune takes
 * them); heavy keys are read by planning (model.c, modal.c: the beam, the mode set, the
 * families, the runtime) and need a new model (reissner_scene_heavy_difference). */
#define W_HEAVY REISSNER_KEY_HEAVY /* a change needs a new plan */
#define W_LIGHT REISSNER_KEY_LIGHT /* a change is taken by reissner_synth_retune */
#define W_POINT REISSNER_KEY_LIGHT_POINT /* light for a point load (excite.width = 0), else heavy */

typedef struct {
    int id, sec;
    const char *name;
    ktype type;
    size_t off; /* T_REAL: double, T_INT: int, at this offset in reissner_scene */
    double lo, hi;
    unsigned flags;
    const char *const *names; /* T_ENUM: value names, index = value, NULL-terminated */
    const char *unit;
    const char *note; /* meaning of special values, or NULL */
    reissner_key_weight weight; /* whether a running synth takes a change without a new plan */
} keydef;

static const char *const nm_twist[] = {"fixed", "free", NULL};
static const char *const nm_kind[] = {"strike", "signal", NULL};
static const char *const nm_type[] = {"force", "torque", NULL};
static const char *const nm_frame[] = {"dead", "follower", NULL};
static const char *const nm_hold[] = {"zoh", "foh", NULL};
static const char *const nm_shold[] = {"zoh", "foh", "cubic", NULL};
static const char *const nm_engine[] = {"volterra", "reference", NULL};
static const char *const nm_strategy[] = {"auto", "quadrature", "fft", "tensor", NULL};
static const char *const nm_families[] = {"auto", "all", NULL};
static const char *const nm_onoff[] = {"on", "off", NULL};
static const char *const nm_integrator[] = {"collocation", "stiff", NULL};
static const char *const nm_series[] = {"truncated", "renormalised", NULL};

#define OFF(f) offsetof(reissner_scene, f)
#define AREA_MIN (RS_PI * REISSNER_RADIUS_MIN * REISSNER_RADIUS_MIN)
#define AREA_MAX (RS_PI * REISSNER_RADIUS_MAX * REISSNER_RADIUS_MAX)
#define T60_MIN 1e-6
#define T60_MAX 1e9
#define FREQ_MIN 1e-3
#define FREQ_MAX 1e7

/* Order = write order = documentation order.  Entry i has id i.
 * The weights (the last field) follow what planning reads: string.yield only bounds the tension
 * in validation (beam.c), which retune repeats; the loss sets σ_j and the resonators, which retune
 * redesigns; excite.kind/amplitude/duration/time/file and synth.duration shape the input the
 * caller feeds, not the model; reference.order and reference.substeps are read by the reference
 * solver only (reference.c), but reference.cap also caps the synth's mode set of the families
 * reached at orders >= 2 (reissner_modeset_rule in model.c): heavy. */
static const keydef keys[K_COUNT] = {
    {K_PRESET, S_SCENE, "preset", T_PRESET, 0, 0, 0, 0, NULL, "", NULL, W_LIGHT},

    {K_LENGTH, S_STRING, "length", T_REAL, OFF(beam.length), REISSNER_LENGTH_MIN,
     REISSNER_LENGTH_MAX, 0, NULL, "m", NULL, W_HEAVY},
    {K_RADIUS, S_STRING, "radius", T_REAL, OFF(beam.radius), REISSNER_RADIUS_MIN,
     REISSNER_RADIUS_MAX, F_ZERO, NULL, "m", "0 = non-circular section from area, inertia, polar",
     W_HEAVY},
    {K_AREA, S_STRING, "area", T_REAL, OFF(beam.area), AREA_MIN, AREA_MAX, F_ZERO, NULL, "m^2",
     "0 = unused; only with radius = 0", W_HEAVY},
    {K_INERTIA, S_STRING, "inertia", T_REAL, OFF(beam.inertia), 1e-30, 1.0, F_ZERO, NULL, "m^4",
     "0 = unused; only with radius = 0", W_HEAVY},
    {K_POLAR, S_STRING, "polar", T_REAL, OFF(beam.polar), 1e-30, 1.0, F_ZERO, NULL, "m^4",
     "0 = unused; only with radius = 0", W_HEAVY},
    {K_DENSITY, S_STRING, "density", T_REAL, OFF(beam.density), REISSNER_DENSITY_MIN,
     REISSNER_DENSITY_MAX, 0, NULL, "kg/m^3", NULL, W_HEAVY},
    {K_YOUNG, S_STRING, "young", T_REAL, OFF(beam.young), REISSNER_MODULUS_MIN,
     REISSNER_MODULUS_MAX, 0, NULL, "Pa", NULL, W_HEAVY},
    {K_SHEAR, S_STRING, "shear", T_REAL, OFF(beam.shear), REISSNER_MODULUS_MIN,
     REISSNER_MODULUS_MAX, F_ZERO, NULL, "Pa", "0 = derive from poisson", W_HEAVY},
    {K_POISSON, S_STRING, "poisson", T_REAL, OFF(beam.poisson), -1.0, 0.5, F_LOPEN, NULL, "",
     "used when shear = 0", W_HEAVY},
    {K_SHEAR_COEF, S_STRING, "shear_coef", T_REAL, OFF(beam.shear_coef), 0.1, 1.0, 0, NULL, "",
     NULL, W_HEAVY},
    {K_TENSION, S_STRING, "tension", T_REAL, OFF(beam.tension), 0.0, 1e9, 0, NULL, "N",
     "also limited by yield * area and a pre-strain of 0.2", W_HEAVY},
    {K_YIELD, S_STRING, "yield", T_REAL, OFF(beam.yield), 1.0, 1e13, F_ZERO, NULL, "Pa",
     "0 = unchecked", W_LIGHT},
    {K_TWIST, S_STRING, "twist", T_ENUM, 0, 0, 0, 0, nm_twist, "", NULL, W_HEAVY},

    {K_SIGMA0, S_LOSS, "sigma0", T_REAL, OFF(beam.sigma0), 0.0, 1e9, 0, NULL, "1/s", NULL, W_LIGHT},
    {K_SIGMA1, S_LOSS, "sigma1", T_REAL, OFF(beam.sigma1), 0.0, 1.0, 0, NULL, "s", NULL, W_LIGHT},
    {K_T60_LOW, S_LOSS, "t60_low", T_REAL, OFF(t60_low), T60_MIN, T60_MAX, 0, NULL, "s", NULL,
     W_LIGHT},
    {K_F_LOW, S_LOSS, "f_low", T_REAL, OFF(f_low), FREQ_MIN, FREQ_MAX, 0, NULL, "Hz", NULL,
     W_LIGHT},
    {K_T60_HIGH, S_LOSS, "t60_high", T_REAL, OFF(t60_high), T60_MIN, T60_MAX, 0, NULL, "s",
     NULL, W_LIGHT},
    {K_F_HIGH, S_LOSS, "f_high", T_REAL, OFF(f_high), FREQ_MIN, FREQ_MAX, 0, NULL, "Hz", NULL,
     W_LIGHT},

    {K_EX_KIND, S_EXCITE, "kind", T_ENUM, 0, 0, 0, 0, nm_kind, "", NULL, W_LIGHT},
    {K_EX_TYPE, S_EXCITE, "type", T_ENUM, 0, 0, 0, 0, nm_type, "", NULL, W_HEAVY},
    {K_EX_FRAME, S_EXCITE, "frame", T_ENUM, 0, 0, 0, 0, nm_frame, "", NULL, W_HEAVY},
    {K_EX_POSITION, S_EXCITE, "position", T_REAL, OFF(excite_position), 0.0, 1.0,
     F_LOPEN | F_HOPEN, NULL, "", "fraction of the length", W_POINT},
    {K_EX_DIRECTION, S_EXCITE, "direction", T_DIR, 0, 0, 0, 0, NULL, "", NULL, W_HEAVY},
    {K_EX_AMPLITUDE, S_EXCITE, "amplitude", T_REAL, OFF(excite_amplitude), -1e6, 1e6, 0, NULL,
     "", "N peak for a strike, gain for a signal", W_LIGHT},
    {K_EX_DURATION, S_EXCITE, "duration", T_REAL, OFF(excite_duration), 0.0, 10.0, F_LOPEN, NULL,
     "s", NULL, W_LIGHT},
    {K_EX_WIDTH, S_EXCITE, "width", T_REAL, OFF(excite_width), 0.0, 1.0, F_HOPEN, NULL, "",
     "fraction of the length, 0 = point", W_HEAVY},
    {K_EX_TIME, S_EXCITE, "time", T_REAL, OFF(excite_time), 0.0, 3600.0, 0, NULL, "s", NULL,
     W_LIGHT},
    {K_EX_HOLD, S_EXCITE, "hold", T_ENUM, 0, 0, 0, 0, nm_hold, "", NULL, W_HEAVY},
    {K_EX_FILE, S_EXCITE, "file", T_FILE, 0, 0, 0, 0, NULL, "", NULL, W_LIGHT},

    {K_LI_POSITION, S_LISTEN, "position", T_LPOS, 0, 0.0, 1.0, 0, NULL, "", NULL, W_LIGHT},
    {K_LI_QUANTITY, S_LISTEN, "quantity", T_LQTY, 0, 0, 0, 0, NULL, "", NULL, W_HEAVY},

    {K_SY_ORDER, S_SYNTH, "order", T_INT, OFF(order), 1, 3, 0, NULL, "", NULL, W_HEAVY},
    {K_SY_CUTOFF, S_SYNTH, "cutoff", T_REAL, OFF(cutoff), 1.0, 1e6, F_ZERO, NULL, "Hz",
     "0 = default min(20 kHz, 0.45 fs)", W_HEAVY},
    {K_SY_MODES, S_SYNTH, "modes", T_INT, OFF(modes), 0, 100000, 0, NULL, "", "0 = no cap",
     W_HEAVY},
    {K_SY_RATE, S_SYNTH, "sample_rate", T_REAL, OFF(sample_rate), 1000.0, 1e6, 0, NULL, "Hz",
     NULL, W_HEAVY},
    {K_SY_DURATION, S_SYNTH, "duration", T_REAL, OFF(duration), 0.0, 3600.0, F_LOPEN, NULL, "s",
     NULL, W_LIGHT},
    {K_SY_OVERSAMPLE, S_SYNTH, "oversample", T_INT, OFF(oversample), 0, 16, 0, NULL, "",
     "0 = auto", W_HEAVY},
    {K_SY_INTERVAL, S_SYNTH, "source_interval", T_INT, OFF(source_interval), 0, 16, 0, NULL, "",
     "0 = auto (measured against every step, within synth.tolerance); above 1 needs synth.hold = "
     "cubic", W_HEAVY},
    {K_SY_HOLD, S_SYNTH, "hold", T_ENUM, 0, 0, 0, 0, nm_shold, "", NULL, W_HEAVY},
    {K_SY_ENGINE, S_SYNTH, "engine", T_ENUM, 0, 0, 0, 0, nm_engine, "", NULL, W_HEAVY},
    {K_SY_STRATEGY, S_SYNTH, "strategy", T_ENUM, 0, 0, 0, 0, nm_strategy, "", NULL, W_HEAVY},
    {K_SY_FAMILIES, S_SYNTH, "families", T_ENUM, 0, 0, 0, 0, nm_families, "", NULL, W_HEAVY},
    {K_SY_QUASISTATIC, S_SYNTH, "quasistatic", T_ENUM, 0, 0, 0, 0, nm_onoff, "",
     "off drops the quasi-static modes (tests only)", W_HEAVY},
    {K_SY_TOLERANCE, S_SYNTH, "tolerance", T_REAL, OFF(tolerance), -200.0, -10.0, F_ZERO, NULL,
     "dB", "error budget of the modes feeding orders >= 2, re the output; 0 = every mode feeds",
     W_HEAVY},
    {K_SY_FEED, S_SYNTH, "feed", T_INT, OFF(feed), 0, 100000, 0, NULL, "",
     "0 = auto (the fewest within synth.tolerance); K: the input families' modes k <= K feed "
     "orders >= 2, not measured", W_HEAVY},
    {K_SY_SERIES, S_SYNTH, "series", T_ENUM, 0, 0, 0, 0, nm_series, "",
     "renormalised: resonators that glide (MATH 10); every order (orders 2, 3 on the gliding state)", W_HEAVY},

    {K_RF_ORDER, S_REFERENCE, "order", T_INT, OFF(ref_order), 1, 5, 0, NULL, "", NULL, W_LIGHT},
    {K_RF_CAP, S_REFERENCE, "cap", T_INT, OFF(ref_cap), 0, 100000, 0, NULL, "", "0 = default",
     W_HEAVY},
    {K_RF_SUBSTEPS, S_REFERENCE, "substeps", T_INT, OFF(ref_substeps), 0, 1000, 0, NULL, "",
     "0 = auto", W_LIGHT},
    {K_RF_INTEGRATOR, S_REFERENCE, "integrator", T_ENUM, 0, 0, 0, 0, nm_integrator, "", NULL,
     W_LIGHT},
    {K_RF_TOLERANCE, S_REFERENCE, "tolerance", T_REAL, OFF(ref_tolerance), 1e-15, 1e-6, 0, NULL,
     "", "the stiff integrator's fixed-point tolerance, relative to the linear terms", W_LIGHT},
};

static double *real_field(reissner_scene *s, const keydef *k)
{
    return (double *)(void *)((char *)s + k->off);
}
static double real_get(const reissner_scene *s, const keydef *k)
{
    return *(const double *)(const void *)((const char *)s + k->off);
}
static int *int_field(reissner_scene *s, const keydef *k)
{
    return (int *)(void *)((char *)s + k->off);
}
static int int_get(const reissner_scene *s, const keydef *k)
{
    return *(const int *)(const void *)((const char *)s + k->off);
}

static int enum_get(const reissner_scene *s, int id)
{
    switch (id) {
    case K_TWIST: return (int)s->beam.twist;
    case K_EX_KIND: return (int)s->excite_kind;
    case K_EX_TYPE: return (int)s->load_type;
    case K_EX_FRAME: return (int)s->load_frame;
    case K_EX_HOLD: return (int)s->excite_hold;
    case K_SY_HOLD: return (int)s->synth_hold;
    case K_SY_ENGINE: return (int)s->engine;
    case K_SY_STRATEGY: return (int)s->strategy;
    case K_SY_FAMILIES: return s->all_families;
    case K_SY_QUASISTATIC: return s->no_quasistatic;
    case K_RF_INTEGRATOR: return (int)s->ref_integrator;
    case K_SY_SERIES: return (int)s->series;
    }
    return -1;
}

static void enum_set(reissner_scene *s, int id, int v)
{
    switch (id) {
    case K_TWIST: s->beam.twist = (reissner_twist)v; break;
    case K_EX_KIND: s->excite_kind = (reissner_excite_kind)v; break;
    case K_EX_TYPE: s->load_type = (reissner_load_type)v; break;
    case K_EX_FRAME: s->load_frame = (reissner_load_frame)v; break;
    case K_EX_HOLD: s->excite_hold = (reissner_hold)v; break;
    case K_SY_HOLD: s->synth_hold = (reissner_hold)v; break;
    case K_SY_ENGINE: s->engine = (reissner_engine)v; break;
    case K_SY_STRATEGY: s->strategy = (reissner_strategy)v; break;
    case K_SY_FAMILIES: s->all_families = v; break;
    case K_SY_QUASISTATIC: s->no_quasistatic = v; break;
    case K_RF_INTEGRATOR: s->ref_integrator = (reissner_ref_integrator)v; break;
    case K_SY_SERIES: s->series = (reissner_series)v; break;
    }
}

static int enum_count(const keydef *k)
{
    int n = 0;
    while (k->names[n]) n++;
    return n;
}

static int find_section(const char *name)
{
    int i;
    for (i = 0; i < S_COUNT; i++)
        if (rs_eq_nocase(name, section_names[i])) return i;
    return -1;
}

static const keydef *find_key(int sec, const char *name)
{
    int i;
    for (i = 0; i < K_COUNT; i++)
        if (keys[i].sec == sec && rs_eq_nocase(name, keys[i].name)) return &keys[i];
    return NULL;
}

static void key_name(const keydef *k, char *buf, size_t n)
{
    snprintf(buf, n, "%s.%s", section_names[k->sec], k->name);
}

/* ---------------------------------------------------------------------------------------------
 * Presets
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    const char *name;
    double length, radius, density, young, shear, poisson, tension, yield;
    double t60_low, f_low, t60_high, f_high;
    double amplitude, position;
} preset_def;

/* Sources of the figures: docs/SCENES.md. */
static const preset_def presets[] = {
    /* name, length, radius, density, young, shear, poisson, tension, yield,
     * t60_low, f_low, t60_high, f_high, amplitude, position */
    {"steel-e2", 0.65, 0.5e-3, 7850, 2e11, 8e10, 0, 70, 2.0e9, 6, 82, 1, 2000, 0.3, 1.0 / 7},
    {"steel-e4", 0.65, 0.127e-3, 7850, 2e11, 8e10, 0, 73, 2.0e9, 6, 82, 1, 2000, 0.1, 1.0 / 7},
    {"piano-c4", 0.62, 0.5e-3, 7850, 2.0e11, 8e10, 0, 650, 2.0e9, 10, 262, 2, 4000, 2, 1.0 / 8},
    {"nylon-g3", 0.65, 0.51e-3, 1140, 4.0e9, 0, 0.4, 60, 3e8, 3, 196, 0.5, 2000, 0.3, 1.0 / 7},
    {"steel-bar", 0.5, 5e-3, 7850, 2e11, 8e10, 0, 0, 2.5e8, 4, 80, 1, 3000, 20, 0.3},
    {"rubber-bar", 0.2, 20e-3, 1100, 1e7, 3.4e6, 0, 0, 1.5e7, 2, 40, 0.5, 1000, 5, 0.3},
};
#define N_PRESETS ((int)(sizeof presets / sizeof presets[0]))

static const char *const preset_name_list[] = {"steel-e2", "steel-e4",  "piano-c4", "nylon-g3",
                                               "steel-bar", "rubber-bar", NULL};

const char *const *reissner_preset_names(void) { return preset_name_list; }

static void fill_preset(reissner_scene *s, const preset_def *p)
{
    memset(s, 0, sizeof *s);
    rs_copy_str(s->preset, sizeof s->preset, p->name);

    reissner_beam_params_default(&s->beam);
    s->beam.length = p->length;
    s->beam.radius = p->radius;
    s->beam.area = s->beam.inertia = s->beam.polar = 0.0;
    s->beam.density = p->density;
    s->beam.young = p->young;
    s->beam.shear = p->shear;
    s->beam.poisson = p->poisson;
    s->beam.shear_coef = 1.0;
    s->beam.tension = p->tension;
    s->beam.yield = p->yield;
    s->beam.twist = REISSNER_TWIST_FREE;

    s->loss_mode = REISSNER_LOSS_T60;
    s->t60_low = p->t60_low;
    s->f_low = p->f_low;
    s->t60_high = p->t60_high;
    s->f_high = p->f_high;
    reissner_loss_from_t60(s->t60_low, s->f_low, s->t60_high, s->f_high, &s->beam.sigma0,
                           &s->beam.sigma1, NULL);

    s->excite_kind = REISSNER_EXCITE_STRIKE;
    s->load_type = REISSNER_LOAD_FORCE;
    s->load_frame = REISSNER_LOAD_DEAD;
    s->excite_position = p->position;
    s->excite_direction[0] = 0.0;
    s->excite_direction[1] = 1.0;
    s->excite_direction[2] = 0.0;
    s->excite_amplitude = p->amplitude;
    s->excite_duration = 1e-3;
    s->excite_width = 0.0;
    s->excite_time = 0.0;
    s->excite_hold = REISSNER_HOLD_ZOH;
    s->excite_file[0] = '\0';

    s->n_outputs = 2;
    s->outputs[0].kind = REISSNER_OUT_SUPPORT;
    s->outputs[0].index = 1; /* f2 */
    s->outputs[0].deriv = 0;
    s->outputs[0].position = 0.0;
    s->outputs[1].kind = REISSNER_OUT_SUPPORT;
    s->outputs[1].index = 0; /* f1 */
    s->outputs[1].deriv = 0;
    s->outputs[1].position = 0.0;
    s->n_listen_positions = 0;

    s->order = REISSNER_DEFAULT_ORDER;
    s->cutoff = 0.0;
    s->modes = 0;
    s->sample_rate = 48000.0;
    s->duration = 3.0;
    s->oversample = 0;
    s->synth_hold = REISSNER_HOLD_CUBIC;
    s->engine = REISSNER_ENGINE_VOLTERRA;
    s->strategy = REISSNER_STRATEGY_AUTO;
    s->all_families = 0;
    s->no_quasistatic = 0;
    s->tolerance = -60.0;
    s->series = REISSNER_SERIES_TRUNCATED;

    s->ref_order = 3;
    s->ref_cap = 0;
    s->ref_substeps = 0;
    s->ref_integrator = REISSNER_REF_STIFF;
    s->ref_tolerance = 1e-9;
}

void reissner_scene_default(reissner_scene *s)
{
    if (s) fill_preset(s, &presets[0]);
}

static void preset_list_text(char *buf, size_t n)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < N_PRESETS && used + 1 < n; i++) {
        int w = snprintf(buf + used, n - used, "%s%s", i ? ", " : "", presets[i].name);
        if (w < 0) break;
        used += (size_t)w;
    }
}

reissner_status reissner_scene_preset(reissner_scene *s, const char *name, char *err)
{
    char list[256];
    int i;
    if (!s || !name) return rs_error(err, REISSNER_EINVAL, "scene.preset: NULL argument");
    for (i = 0; i < N_PRESETS; i++)
        if (rs_eq_nocase(name, presets[i].name)) {
            fill_preset(s, &presets[i]);
            return REISSNER_OK;
        }
    preset_list_text(list, sizeof list);
    return rs_error(err, REISSNER_EINVAL, "preset = '%.64s' is not a known preset (accepted: %s)",
                    name, list);
}

static int known_preset(const char *name)
{
    int i;
    if (!memchr(name, '\0', REISSNER_NAMELEN)) return 0;
    for (i = 0; i < N_PRESETS; i++)
        if (!strcmp(name, presets[i].name)) return 1;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Ranges and messages
 * ------------------------------------------------------------------------------------------- */

static void range_text(const keydef *k, char *buf, size_t n)
{
    char lo[32], hi[32], b[160];
    const char *unit = k->unit[0] ? k->unit : NULL;
    int i;
    switch (k->type) {
    case T_ENUM: {
        size_t used = 0;
        buf[0] = '\0';
        for (i = 0; k->names[i] && used + 1 < n; i++) {
            int w = snprintf(buf + used, n - used, "%s%s", i ? ", " : "one of ", k->names[i]);
            if (w < 0) break;
            used += (size_t)w;
        }
        return;
    }
    case T_INT:
        snprintf(buf, n, "an integer from %d to %d%s%s", (int)k->lo, (int)k->hi,
                 k->note ? ", " : "", k->note ? k->note : "");
        return;
    case T_REAL:
        fmt_num(lo, sizeof lo, 6, k->lo);
        fmt_num(hi, sizeof hi, 6, k->hi);
        if ((k->flags & F_LOPEN) && (k->flags & F_HOPEN))
            snprintf(b, sizeof b, "strictly between %s and %s", lo, hi);
        else if (k->flags & F_LOPEN)
            snprintf(b, sizeof b, "greater than %s and at most %s", lo, hi);
        else if (k->flags & F_HOPEN)
            snprintf(b, sizeof b, "at least %s and less than %s", lo, hi);
        else
            snprintf(b, sizeof b, "%s to %s", lo, hi);
        snprintf(buf, n, "%s%s%s%s%s%s", (k->flags & F_ZERO) ? "0 or " : "", b,
                 unit ? " " : "", unit ? unit : "", k->note ? ", " : "", k->note ? k->note : "");
        return;
    case T_DIR:
        snprintf(buf, n, "three finite numbers 'x y z' or 'x, y, z', not all zero");
        return;
    case T_FILE:
        snprintf(buf, n, "a path of at most %d bytes without control characters, optionally in "
                 "double quotes", (int)sizeof(((reissner_scene *)0)->excite_file) - 1);
        return;
    case T_LPOS:
        snprintf(buf, n, "1 to %d fractions of the length in [0, 1], separated by commas or "
                 "spaces", REISSNER_MAX_OUTPUTS);
        return;
    case T_LQTY:
        snprintf(buf, n, "1 to %d names separated by commas or spaces: " REISSNER_OUTPUT_NAMES,
                 REISSNER_MAX_OUTPUTS);
        return;
    case T_PRESET: preset_list_text(buf, n); return;
    }
    buf[0] = '\0';
}

static int in_range(const keydef *k, double v)
{
    if (!isfinite(v)) return 0;
    if ((k->flags & F_ZERO) && v == 0.0) return 1;
    if ((k->flags & F_LOPEN) ? !(v > k->lo) : !(v >= k->lo)) return 0;
    if ((k->flags & F_HOPEN) ? !(v < k->hi) : !(v <= k->hi)) return 0;
    return 1;
}

/* ---------------------------------------------------------------------------------------------
 * Loss mode and listen pairing
 * ------------------------------------------------------------------------------------------- */

static int is_sigma_key(int id) { return id == K_SIGMA0 || id == K_SIGMA1; }
static int is_t60_key(int id)
{
    return id == K_T60_LOW || id == K_F_LOW || id == K_T60_HIGH || id == K_F_HIGH;
}

/* σ0, σ1 from the T60 pair if it is valid (else leave them). */
static void derive_sigma(reissner_scene *s)
{
    double s0, s1;
    if (reissner_loss_from_t60(s->t60_low, s->f_low, s->t60_high, s->f_high, &s0, &s1, NULL) ==
        REISSNER_OK) {
        s->beam.sigma0 = s0;
        s->beam.sigma1 = s1;
    }
}

/* T60 at f from the current σ0, σ1 (leave *t60 alone if that is not a valid T60). */
static void t60_from_sigma(const reissner_scene *s, double f, double *t60)
{
    double w = 2.0 * RS_PI * f, sg = s->beam.sigma0 + s->beam.sigma1 * w * w, t;
    if (!(sg > 0) || !isfinite(sg)) return;
    t = 3.0 * RS_LN10 / sg;
    if (t >= T60_MIN && t <= T60_MAX) *t60 = t;
}

/* Pair the pending position list with the outputs.  0: done (or nothing pending), -1: the
 * counts do not match. */
static int listen_apply(reissner_scene *s)
{
    int i, n = s->n_listen_positions;
    if (n == 0) return 0;
    if (n != 1 && n != s->n_outputs) return -1;
    for (i = 0; i < s->n_outputs && i < REISSNER_MAX_OUTPUTS; i++)
        s->outputs[i].position = s->listen_positions[n == 1 ? 0 : i];
    return 0;
}

static int listen_settle(reissner_scene *s)
{
    if (listen_apply(s)) return -1;
    s->n_listen_positions = 0;
    memset(s->listen_positions, 0, sizeof s->listen_positions);
    return 0;
}

static reissner_status listen_mismatch(const reissner_scene *s, char *err)
{
    char list[160] = "";
    size_t len = 0;
    for (int i = 0; i < s->n_listen_positions && i < REISSNER_MAX_OUTPUTS && len < 120; i++) {
        int w = snprintf(list + len, sizeof list - len, "%s%g", i ? ", " : "",
                         s->listen_positions[i]);
        if (w > 0) len += (size_t)w;
    }
    char give[48];
    if (s->n_outputs == 1) snprintf(give, sizeof give, "1 value");
    else snprintf(give, sizeof give, "1 or %d values", s->n_outputs);
    return rs_error(err, REISSNER_EINVAL,
                    "listen.position has %d value%s (%s) but listen.quantity has %d entr%s "
                    "(accepted: one position per quantity, or a single position for all: give "
                    "listen.position with %s)",
                    s->n_listen_positions, s->n_listen_positions == 1 ? "" : "s", list,
                    s->n_outputs, s->n_outputs == 1 ? "y" : "ies", give);
}

/* ---------------------------------------------------------------------------------------------
 * The setter
 * ------------------------------------------------------------------------------------------- */

static reissner_status set_key(reissner_scene *s, const keydef *k, const char *text, char *err)
{
    char kn[48], acc[400], why[160];
    toklist L;
    double v;
    int i;
    char unq[256];
    key_name(k, kn, sizeof kn);
    range_text(k, acc, sizeof acc);
    if (k->type != T_FILE) { /* "70": the outer double quotes of any value are removed */
        size_t len = strlen(text);
        if (len >= 2 && len < sizeof unq && text[0] == '"' && text[len - 1] == '"') {
            memcpy(unq, text + 1, len - 2);
            unq[len - 2] = '\0';
            text = unq;
        }
    }
    switch (k->type) {
    case T_PRESET: return reissner_scene_preset(s, text, err);

    case T_REAL:
    case T_INT:
        if (parse_number(text, &v, why, sizeof why))
            return rs_error(err, REISSNER_EINVAL, "%s = '%.64s' %s (accepted: %s)", kn, text, why,
                            acc);
        if (k->type == T_INT && v != floor(v))
            return rs_error(err, REISSNER_EINVAL, "%s = %.64s is not an integer (accepted: %s)",
                            kn, text, acc);
        if (!in_range(k, v))
            return rs_error(err, REISSNER_EINVAL, "%s = %.64s is out of range (accepted: %s)",
                            kn, text, acc);
        if (k->type == T_INT) {
            *int_field(s, k) = (int)v;
            return REISSNER_OK;
        }
        if (is_sigma_key(k->id)) {
            /* switch to σ mode; the other σ keeps its physical value */
            if (s->loss_mode == REISSNER_LOSS_T60) derive_sigma(s);
            s->loss_mode = REISSNER_LOSS_SIGMA;
            *real_field(s, k) = v;
        } else if (is_t60_key(k->id)) {
            int was_sigma = s->loss_mode == REISSNER_LOSS_SIGMA;
            *real_field(s, k) = v;
            if (was_sigma) {
                /* switch to T60 mode; the other T60 keeps its physical value (at its frequency) */
                if (k->id != K_T60_LOW) t60_from_sigma(s, s->f_low, &s->t60_low);
                if (k->id != K_T60_HIGH) t60_from_sigma(s, s->f_high, &s->t60_high);
            }
            s->loss_mode = REISSNER_LOSS_T60;
            derive_sigma(s);
        } else {
            *real_field(s, k) = v;
        }
        return REISSNER_OK;

    case T_ENUM:
        for (i = 0; k->names[i]; i++)
            if (rs_eq_nocase(text, k->names[i])) {
                enum_set(s, k->id, i);
                return REISSNER_OK;
            }
        return rs_error(err, REISSNER_EINVAL, "%s = '%.64s' is not accepted (accepted: %s)", kn,
                        text, acc);

    case T_DIR: {
        double d[3];
        int bad = split_list(text, &L, 4, why, sizeof why);
        if (bad || L.n != 3) {
            if (!bad) snprintf(why, sizeof why, "has %d item%s", L.n, L.n == 1 ? "" : "s");
            return rs_error(err, REISSNER_EINVAL, "%s = '%.64s' %s (accepted: %s)", kn, text, why,
                            acc);
        }
        for (i = 0; i < 3; i++)
            if (parse_number(L.t[i], &d[i], why, sizeof why))
                return rs_error(err, REISSNER_EINVAL,
                                "%s = '%.64s': component %d '%s' %s (accepted: %s)", kn, text,
                                i + 1, L.t[i], why, acc);
        if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0)
            return rs_error(err, REISSNER_EINVAL,
                            "%s = '%.64s' is the zero vector (accepted: %s)", kn, text, acc);
        for (i = 0; i < 3; i++) s->excite_direction[i] = d[i];
        return REISSNER_OK;
    }

    case T_FILE: {
        size_t len = strlen(text);
        const char *p = text;
        if (len >= 2 && text[0] == '"' && text[len - 1] == '"') {
            p = text + 1;
            len -= 2;
        }
        if (len >= sizeof s->excite_file)
            return rs_error(err, REISSNER_EINVAL, "%s = '%.48s...' is %u bytes long (accepted: %s)",
                            kn, p, (unsigned)len, acc);
        for (i = 0; (size_t)i < len; i++)
            if ((unsigned char)p[i] < 32 || p[i] == 127)
                return rs_error(err, REISSNER_EINVAL,
                                "%s = '%.64s' contains a control character (accepted: %s)", kn,
                                text, acc);
        memcpy(s->excite_file, p, len);
        s->excite_file[len] = '\0';
        return REISSNER_OK;
    }

    case T_LPOS: {
        double pos[REISSNER_MAX_OUTPUTS];
        if (split_list(text, &L, REISSNER_MAX_OUTPUTS, why, sizeof why))
            return rs_error(err, REISSNER_EINVAL, "%s = '%.64s' %s (accepted: %s)", kn, text, why,
                            acc);
        for (i = 0; i < L.n; i++) {
            if (parse_number(L.t[i], &pos[i], why, sizeof why))
                return rs_error(err, REISSNER_EINVAL, "%s: item %d '%s' %s (accepted: %s)", kn,
                                i + 1, L.t[i], why, acc);
            if (!(pos[i] >= 0.0 && pos[i] <= 1.0))
                return rs_error(err, REISSNER_EINVAL,
                                "%s: item %d = %s is out of range (accepted: %s)", kn, i + 1,
                                L.t[i], acc);
        }
        s->n_listen_positions = L.n;
        memset(s->listen_positions, 0, sizeof s->listen_positions);
        for (i = 0; i < L.n; i++) s->listen_positions[i] = pos[i];
        listen_apply(s); /* if the counts already match; else pending until validation */
        return REISSNER_OK;
    }

    case T_LQTY: {
        reissner_output o[REISSNER_MAX_OUTPUTS];
        char m[REISSNER_ERRLEN];
        int old = s->n_outputs;
        if (split_list(text, &L, REISSNER_MAX_OUTPUTS, why, sizeof why))
            return rs_error(err, REISSNER_EINVAL, "%s = '%.64s' %s (accepted: %s)", kn, text, why,
                            acc);
        for (i = 0; i < L.n; i++) {
            o[i].position = 0.0;
            if (reissner_output_parse(L.t[i], &o[i], m))
                return rs_error(err, REISSNER_EINVAL, "%s: item %d: %s", kn, i + 1, m);
            o[i].position = (i < old && i < REISSNER_MAX_OUTPUTS) ? s->outputs[i].position : 0.0;
        }
        if (s->n_listen_positions == 0 && L.n != old && old >= 1 && old <= REISSNER_MAX_OUTPUTS) {
            /* A new count with no position given: unambiguous when every current position is
             * the same, or when every new quantity is a support force (its position is not
             * read) — then that one position serves all.  Otherwise the current positions
             * become the pending list, and a count mismatch is reported by load/validate (with
             * the values to give) unless listen.position is set as well. */
            int same = 1, support = 1;
            for (i = 1; i < old; i++) same &= s->outputs[i].position == s->outputs[0].position;
            for (i = 0; i < L.n; i++) support &= o[i].kind == REISSNER_OUT_SUPPORT;
            if (same || support) {
                s->n_listen_positions = 1;
                s->listen_positions[0] = s->outputs[0].position;
            } else {
                s->n_listen_positions = old;
                for (i = 0; i < old; i++) s->listen_positions[i] = s->outputs[i].position;
            }
        }
        for (i = 0; i < L.n; i++) s->outputs[i] = o[i];
        for (; i < REISSNER_MAX_OUTPUTS; i++) memset(&s->outputs[i], 0, sizeof s->outputs[i]);
        s->n_outputs = L.n;
        listen_apply(s);
        return REISSNER_OK;
    }
    }
    return rs_error(err, REISSNER_EINVAL, "%s: internal error (unknown key type)", kn);
}

/* "did you mean X? " for an unknown key `name` in section sec (-1: none), or "". */
static void suggest_key(int sec, const char *name, char *buf, size_t n)
{
    int i, best = -1, bd = 1000;
    buf[0] = '\0';
    /* the same key in another section */
    for (i = 0; i < K_COUNT; i++)
        if (keys[i].sec != sec && rs_eq_nocase(name, keys[i].name)) {
            snprintf(buf, n, "did you mean %s.%s? ", section_names[keys[i].sec], keys[i].name);
            return;
        }
    for (i = 0; i < K_COUNT; i++) {
        int d = edit_distance(name, keys[i].name);
        if (keys[i].sec != sec) d += 1; /* prefer the section the user is in */
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    if (best >= 0 && close_enough(bd, strlen(name)))
        snprintf(buf, n, "did you mean %s.%s? ", section_names[keys[best].sec], keys[best].name);
}

static void suggest_section(const char *name, char *buf, size_t n)
{
    int i, best = -1, bd = 1000;
    buf[0] = '\0';
    for (i = 0; i < S_COUNT; i++) {
        int d = edit_distance(name, section_names[i]);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    if (best >= 0 && close_enough(bd, strlen(name)))
        snprintf(buf, n, "did you mean [%s]? ", section_names[best]);
}

static void section_keys_text(int sec, char *buf, size_t n)
{
    size_t used = 0;
    int i, first = 1;
    buf[0] = '\0';
    for (i = 0; i < K_COUNT && used + 1 < n; i++)
        if (keys[i].sec == sec) {
            int w = snprintf(buf + used, n - used, "%s%s", first ? "" : " ", keys[i].name);
            if (w < 0) break;
            used += (size_t)w;
            first = 0;
        }
}

static void sections_text(char *buf, size_t n)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < S_COUNT && used + 1 < n; i++) {
        int w = snprintf(buf + used, n - used, "%s[%s]", i ? " " : "", section_names[i]);
        if (w < 0) break;
        used += (size_t)w;
    }
}

static reissner_status unknown_key(int sec, const char *name, char *err)
{
    char hint[96], list[200];
    suggest_key(sec, name, hint, sizeof hint);
    section_keys_text(sec, list, sizeof list);
    if (sec == S_SCENE && !rs_eq_nocase(name, "preset"))
        return rs_error(err, REISSNER_EINVAL,
                        "scene.%.48s is not a key (%s[scene] only holds preset)", name, hint);
    if (rs_eq_nocase(name, "preset"))
        return rs_error(err, REISSNER_EINVAL,
                        "%s.preset is not a key: preset goes before any section or in [scene], "
                        "before any other key",
                        section_names[sec]);
    return rs_error(err, REISSNER_EINVAL, "%s.%.48s is not a key (%skeys of [%s]: %s)",
                    section_names[sec], name, hint, section_names[sec], list);
}

static reissner_status unknown_section(const char *name, char *err)
{
    char hint[64], list[128];
    suggest_section(name, hint, sizeof hint);
    sections_text(list, sizeof list);
    return rs_error(err, REISSNER_EINVAL, "unknown section [%.48s] (%saccepted: %s)", name, hint,
                    list);
}

reissner_status reissner_scene_set(reissner_scene *s, const char *key, const char *value,
                                   char *err)
{
    char sec[64];
    const char *dot, *name;
    const keydef *k;
    int si;
    reissner_scene t;
    reissner_status st;
    if (!s || !key || !value) return rs_error(err, REISSNER_EINVAL, "scene set: NULL argument");
    dot = strchr(key, '.');
    if (!dot) {
        char hint[96];
        if (rs_eq_nocase(key, "preset")) return reissner_scene_preset(s, value, err);
        suggest_key(-1, key, hint, sizeof hint);
        return rs_error(err, REISSNER_EINVAL,
                        "unknown key '%.48s' (%skeys are written section.key)", key, hint);
    }
    if ((size_t)(dot - key) >= sizeof sec)
        return rs_error(err, REISSNER_EINVAL, "unknown key '%.48s...'", key);
    memcpy(sec, key, (size_t)(dot - key));
    sec[dot - key] = '\0';
    name = dot + 1;
    si = find_section(sec);
    if (si < 0) {
        char m[REISSNER_ERRLEN];
        unknown_section(sec, m);
        return rs_error(err, REISSNER_EINVAL, "unknown key '%.64s': %s", key, m);
    }
    k = find_key(si, name);
    if (!k) return unknown_key(si, name, err);
    t = *s; /* all or nothing */
    st = set_key(&t, k, value, err);
    if (st == REISSNER_OK) *s = t;
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Loading files
 * ------------------------------------------------------------------------------------------- */

#define RAWMAX 4096

typedef struct {
    const char *name; /* for messages */
    FILE *fp;         /* either a file ... */
    const char *str;  /* ... or a string */
    size_t pos;
    int line;
    char raw[RAWMAX + 1];
    const char *long_value; /* the value of the current line, when it did not fit inih's buffer */
    int long_line;
    reissner_scene *scene;
    int seen[K_COUNT];  /* line where each key was set, 0 = not yet */
    int first_key_line; /* line of the first key other than preset */
    int first_key_id;
    int last_listen_line, last_loss_line;
    int failed, err_line;
    reissner_status st;
    char err[REISSNER_ERRLEN];
} loadctx;

/* dst = "NAME:LINE: msg" (truncated to n). */
static void prefix_msg(char *dst, size_t n, const char *name, int line, const char *msg)
{
    size_t used;
    int w = snprintf(dst, n, "%.200s:%d: ", name, line);
    used = w < 0 ? 0 : (size_t)w;
    if (used < n) rs_copy_str(dst + used, n - used, msg);
}

static void ctx_fail(loadctx *c, int line, reissner_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void ctx_fail(loadctx *c, int line, reissner_status st, const char *fmt, ...)
{
    char m[REISSNER_ERRLEN];
    va_list ap;
    if (c->failed) return;
    va_start(ap, fmt);
    vsnprintf(m, sizeof m, fmt, ap);
    va_end(ap);
    prefix_msg(c->err, sizeof c->err, c->name, line, m);
    c->failed = 1;
    c->err_line = line;
    c->st = st;
}

/* Next raw line into c->raw.  1: a line, 0: end, -1: too long, -2: read error, -3: NUL byte. */
static int next_line(loadctx *c)
{
    size_t n = 0;
    int got = 0, toolong = 0, nul = 0, ch;
    for (;;) {
        if (c->fp) {
            ch = fgetc(c->fp);
            if (ch == EOF) {
                if (ferror(c->fp)) return -2;
                break;
            }
        } else {
            ch = (unsigned char)c->str[c->pos];
            if (!ch) break;
            c->pos++;
        }
        got = 1;
        if (ch == '\n') break;
        if (ch == 0) nul = 1;
        if (n < RAWMAX)
            c->raw[n++] = (char)ch;
        else
            toolong = 1;
    }
    c->raw[n] = '\0';
    if (!got) return 0;
    if (nul) return -3;
    return toolong ? -1 : 1;
}

/* inih's find_chars_or_comment: the first of `chars`, or an inline ';' after whitespace. */
static char *find_cc(char *s, const char *chars)
{
    int was_space = 0;
    while (*s && (!chars || !strchr(chars, *s)) && !(was_space && *s == ';')) {
        was_space = is_ws((unsigned char)*s);
        s++;
    }
    return s;
}

static char *ctx_reader(char *buf, int num, void *stream)
{
    loadctx *c = stream;
    char *p, *e, *key, *val;
    int r, line;
    if (c->failed) return NULL;
    r = next_line(c);
    if (r == 0) return NULL;
    line = ++c->line;
    if (r == -1) {
        ctx_fail(c, line, REISSNER_EPARSE, "line is longer than %d characters", RAWMAX);
        return NULL;
    }
    if (r == -2) {
        ctx_fail(c, line, REISSNER_EIO, "read error: %s", strerror(errno));
        return NULL;
    }
    if (r == -3) {
        ctx_fail(c, line, REISSNER_EPARSE, "syntax error: NUL byte (not a text file?)");
        return NULL;
    }
    if (num < 64) {
        ctx_fail(c, line, REISSNER_EPARSE, "internal error: inih line buffer of %d bytes", num);
        return NULL;
    }
    p = c->raw;
    if (line == 1 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
        (unsigned char)p[2] == 0xBF)
        p += 3;
    p = lskip(p);
    rstrip(p);
    if (!*p || *p == ';' || *p == '#') {
        rs_copy_str(buf, (size_t)num, "\n");
        return buf;
    }
    if (*p == '[') {
        char *name;
        int sec;
        e = find_cc(p + 1, "]");
        if (*e != ']') {
            ctx_fail(c, line, REISSNER_EPARSE,
                     "syntax error: unterminated section header '%.64s' (expected [section])", p);
            return NULL;
        }
        *e = '\0';
        val = lskip(e + 1);
        if (*val && *val != ';' && *val != '#') {
            ctx_fail(c, line, REISSNER_EPARSE,
                     "syntax error: unexpected '%.48s' after the section header [%.48s]", val,
                     p + 1);
            return NULL;
        }
        name = lskip(p + 1);
        rstrip(name);
        sec = find_section(name);
        if (sec < 0) {
            char m[REISSNER_ERRLEN];
            unknown_section(name, m);
            ctx_fail(c, line, REISSNER_EINVAL, "%s", m);
            return NULL;
        }
        snprintf(buf, (size_t)num, "[%s]\n", section_names[sec]);
        return buf;
    }
    e = find_cc(p, "=:");
    if (*e != '=' && *e != ':') {
        ctx_fail(c, line, REISSNER_EPARSE,
                 "syntax error: expected 'key = value' or '[section]', got '%.64s'", p);
        return NULL;
    }
    *e = '\0';
    key = p;
    rstrip(key);
    if (!*key) {
        ctx_fail(c, line, REISSNER_EPARSE, "syntax error: missing key before '='");
        return NULL;
    }
    val = lskip(e + 1);
    if (*val == '"') {
        /* a quoted value runs to the last quote; only a comment may follow it */
        char *q = strrchr(val + 1, '"'), *rest;
        if (!q) {
            ctx_fail(c, line, REISSNER_EPARSE, "syntax error: %s = %.64s: unterminated quote",
                     key, val);
            return NULL;
        }
        rest = lskip(q + 1);
        if (*rest && *rest != ';') {
            ctx_fail(c, line, REISSNER_EPARSE,
                     "syntax error: %s = %.64s: unexpected '%.32s' after the closing quote", key,
                     val, rest);
            return NULL;
        }
        q[1] = '\0';
    } else {
        e = find_cc(val, NULL);
        *e = '\0';
        rstrip(val);
    }
    c->long_value = NULL;
    c->long_line = 0;
    if (strlen(key) + strlen(val) + 3 <= (size_t)num && !strchr(val, '"')) {
        size_t kl = strlen(key), vl = strlen(val);
        memcpy(buf, key, kl);
        buf[kl] = '=';
        memcpy(buf + kl + 1, val, vl);
        buf[kl + 1 + vl] = '\n';
        buf[kl + 2 + vl] = '\0';
    } else {
        if (strlen(key) + 3 > (size_t)num) {
            ctx_fail(c, line, REISSNER_EPARSE, "syntax error: key '%.48s...' is too long", key);
            return NULL;
        }
        c->long_value = val;
        c->long_line = line;
        snprintf(buf, (size_t)num, "%s=\n", key);
    }
    return buf;
}

static int ctx_handler(void *user, const char *section, const char *name, const char *value)
{
    loadctx *c = user;
    const keydef *k = NULL;
    char m[REISSNER_ERRLEN], kn[48];
    int line = c->line, sec;
    reissner_status st;
    if (c->failed) return 0;
    if (c->long_value && c->long_line == line) value = c->long_value;
    sec = section[0] ? find_section(section) : -1;
    if (section[0] && sec < 0) {
        unknown_section(section, m);
        ctx_fail(c, line, REISSNER_EINVAL, "%s", m);
        return 0;
    }
    if (sec < 0) {
        if (!rs_eq_nocase(name, "preset")) {
            char hint[96];
            suggest_key(-1, name, hint, sizeof hint);
            ctx_fail(c, line, REISSNER_EINVAL,
                     "key '%.48s' outside any section (%sonly preset may come before the "
                     "first [section])",
                     name, hint);
            return 0;
        }
        k = &keys[K_PRESET];
    } else {
        k = find_key(sec, name);
        if (!k) {
            unknown_key(sec, name, m);
            ctx_fail(c, line, REISSNER_EINVAL, "%s", m);
            return 0;
        }
    }
    key_name(k, kn, sizeof kn);
    if (k->id == K_PRESET && c->first_key_line) {
        ctx_fail(c, line, REISSNER_EINVAL,
                 "preset = %.64s must come before any other key (line %d sets %s.%s); it "
                 "replaces the whole scene",
                 value, c->first_key_line, section_names[keys[c->first_key_id].sec],
                 keys[c->first_key_id].name);
        return 0;
    }
    if (c->seen[k->id]) {
        ctx_fail(c, line, REISSNER_EINVAL, "%s is set twice (first on line %d)",
                 k->id == K_PRESET ? "preset" : kn, c->seen[k->id]);
        return 0;
    }
    st = set_key(c->scene, k, value, m);
    if (st != REISSNER_OK) {
        ctx_fail(c, line, st, "%s", m);
        return 0;
    }
    c->seen[k->id] = line;
    if (k->id != K_PRESET && !c->first_key_line) {
        c->first_key_line = line;
        c->first_key_id = k->id;
    }
    if (k->sec == S_LISTEN) c->last_listen_line = line;
    if (k->sec == S_LOSS) c->last_loss_line = line;
    return 1;
}

static reissner_status load_ctx(reissner_scene *s, loadctx *c, char *err)
{
    reissner_scene tmp = *s;
    char m[REISSNER_ERRLEN];
    int r;
    c->scene = &tmp;
    r = ini_parse_stream(ctx_reader, c, ctx_handler, c);
    if (c->failed && (r <= 0 || r >= c->err_line)) {
        if (err) rs_copy_str(err, REISSNER_ERRLEN, c->err);
        return c->st;
    }
    if (r > 0) return rs_error(err, REISSNER_EPARSE, "%s:%d: syntax error", c->name, r);
    if (r < 0) return rs_error(err, REISSNER_ENOMEM, "%s: out of memory", c->name);
    /* cross-key consistency of what this file set, with the line of its last key */
    if (listen_settle(&tmp) && c->last_listen_line) {
        listen_mismatch(&tmp, m);
        return rs_error(err, REISSNER_EINVAL, "%s:%d: %s%s", c->name, c->last_listen_line, m,
                        c->seen[K_LI_POSITION] ? ""
                                               : "; this file sets no listen.position: those "
                                                 "values come from the scene it was loaded on");
    }
    if (tmp.loss_mode == REISSNER_LOSS_T60 && c->last_loss_line) {
        if (reissner_loss_from_t60(tmp.t60_low, tmp.f_low, tmp.t60_high, tmp.f_high,
                                   &tmp.beam.sigma0, &tmp.beam.sigma1, m))
            return rs_error(err, REISSNER_EINVAL, "%s:%d: %s", c->name, c->last_loss_line, m);
    }
    *s = tmp;
    return REISSNER_OK;
}

reissner_status reissner_scene_load_string(reissner_scene *s, const char *text, const char *name,
                                           char *err)
{
    loadctx *c;
    reissner_status st;
    if (!s || !text) return rs_error(err, REISSNER_EINVAL, "scene load: NULL argument");
    c = calloc(1, sizeof *c);
    if (!c) return rs_error(err, REISSNER_ENOMEM, "scene load: out of memory");
    c->name = name ? name : "<string>";
    c->str = text;
    st = load_ctx(s, c, err);
    free(c);
    return st;
}

reissner_status reissner_scene_load_file(reissner_scene *s, const char *path, char *err)
{
    loadctx *c;
    reissner_status st;
    FILE *fp;
    if (!s || !path) return rs_error(err, REISSNER_EINVAL, "scene load: NULL argument");
    fp = fopen(path, "r");
    if (!fp) return rs_error(err, REISSNER_EIO, "%s: cannot open: %s", path, strerror(errno));
    c = calloc(1, sizeof *c);
    if (!c) {
        fclose(fp);
        return rs_error(err, REISSNER_ENOMEM, "scene load: out of memory");
    }
    c->name = path;
    c->fp = fp;
    st = load_ctx(s, c, err);
    free(c);
    fclose(fp);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Validation
 * ------------------------------------------------------------------------------------------- */

static reissner_status check_fields(const reissner_scene *s, char *err)
{
    char kn[48], acc[400], v[40];
    int i, j;
    for (i = 0; i < K_COUNT; i++) {
        const keydef *k = &keys[i];
        key_name(k, kn, sizeof kn);
        switch (k->type) {
        case T_REAL:
            if (!in_range(k, real_get(s, k))) {
                range_text(k, acc, sizeof acc);
                fmt_num(v, sizeof v, 6, real_get(s, k));
                return rs_error(err, REISSNER_EINVAL, "%s = %s is out of range (accepted: %s)",
                                kn, v, acc);
            }
            break;
        case T_INT: {
            int x = int_get(s, k);
            if (x < (int)k->lo || x > (int)k->hi) {
                range_text(k, acc, sizeof acc);
                return rs_error(err, REISSNER_EINVAL, "%s = %d is out of range (accepted: %s)",
                                kn, x, acc);
            }
            break;
        }
        case T_ENUM: {
            int x = enum_get(s, k->id);
            if (x < 0 || x >= enum_count(k)) {
                range_text(k, acc, sizeof acc);
                return rs_error(err, REISSNER_EINVAL, "%s = %d is not accepted (accepted: %s)",
                                kn, x, acc);
            }
            break;
        }
        case T_DIR: {
            const double *d = s->excite_direction;
            if (!(isfinite(d[0]) && isfinite(d[1]) && isfinite(d[2])) ||
                (d[0] == 0 && d[1] == 0 && d[2] == 0)) {
                range_text(k, acc, sizeof acc);
                return rs_error(err, REISSNER_EINVAL,
                                "%s = (%g, %g, %g) is not accepted (accepted: %s)", kn, d[0],
                                d[1], d[2], acc);
            }
            break;
        }
        case T_FILE: {
            const char *f = s->excite_file;
            if (!memchr(f, '\0', sizeof s->excite_file))
                return rs_error(err, REISSNER_EINVAL, "%s is not NUL-terminated", kn);
            for (j = 0; f[j]; j++)
                if ((unsigned char)f[j] < 32 || f[j] == 127)
                    return rs_error(err, REISSNER_EINVAL, "%s contains a control character",
                                    kn);
            break;
        }
        case T_LPOS:
            if (s->n_listen_positions < 0 || s->n_listen_positions > REISSNER_MAX_OUTPUTS)
                return rs_error(err, REISSNER_EINVAL,
                                "%s: %d pending positions (accepted: 0 to %d)", kn,
                                s->n_listen_positions, REISSNER_MAX_OUTPUTS);
            for (j = 0; j < s->n_listen_positions; j++)
                if (!(s->listen_positions[j] >= 0.0 && s->listen_positions[j] <= 1.0))
                    return rs_error(err, REISSNER_EINVAL,
                                    "%s: item %d = %g is out of range (accepted: 0 to 1)", kn,
                                    j + 1, s->listen_positions[j]);
            break;
        case T_LQTY:
            if (s->n_outputs < 1 || s->n_outputs > REISSNER_MAX_OUTPUTS)
                return rs_error(err, REISSNER_EINVAL,
                                "%s has %d entries (accepted: 1 to %d outputs)", kn, s->n_outputs,
                                REISSNER_MAX_OUTPUTS);
            for (j = 0; j < s->n_outputs; j++) {
                const reissner_output *o = &s->outputs[j];
                if (!reissner_output_valid(o))
                    return rs_error(err, REISSNER_EINVAL,
                                    "%s: output %d (kind %d, index %d, deriv %d) is not a valid "
                                    "quantity (accepted: " REISSNER_OUTPUT_NAMES ")",
                                    kn, j + 1, (int)o->kind, o->index, o->deriv);
                if (s->n_listen_positions == 0 && !(o->position >= 0.0 && o->position <= 1.0))
                    return rs_error(err, REISSNER_EINVAL,
                                    "listen.position: output %d is at %g (accepted: 0 to 1)",
                                    j + 1, o->position);
            }
            break;
        case T_PRESET:
            if (!memchr(s->preset, '\0', sizeof s->preset))
                return rs_error(err, REISSNER_EINVAL, "scene.preset is not NUL-terminated");
            break;
        }
    }
    return REISSNER_OK;
}

reissner_status reissner_scene_validate(reissner_scene *s, char *err)
{
    reissner_scene t;
    reissner_beam b;
    reissner_status st;
    double n, m;
    int i;
    if (!s) return rs_error(err, REISSNER_EINVAL, "scene validate: NULL argument");
    t = *s;
    if ((st = check_fields(&t, err))) return st;

    if (listen_settle(&t)) return listen_mismatch(&t, err);

    if (t.beam.radius != 0.0) {
        static const int ids[3] = {K_AREA, K_INERTIA, K_POLAR};
        const double vals[3] = {t.beam.area, t.beam.inertia, t.beam.polar};
        for (i = 0; i < 3; i++)
            if (vals[i] != 0.0)
                return rs_error(err, REISSNER_EINVAL,
                                "string.%s = %g is given with string.radius = %g m (accepted: "
                                "string.%s = 0 for a circular section, or radius = 0 to give "
                                "area, inertia and polar)",
                                keys[ids[i]].name, vals[i], t.beam.radius, keys[ids[i]].name);
    }

    if (t.loss_mode == REISSNER_LOSS_T60) {
        if ((st = reissner_loss_from_t60(t.t60_low, t.f_low, t.t60_high, t.f_high,
                                         &t.beam.sigma0, &t.beam.sigma1, err)))
            return st;
    } else if (t.loss_mode != REISSNER_LOSS_SIGMA) {
        return rs_error(err, REISSNER_EINVAL, "loss mode %d is neither sigma nor t60",
                        (int)t.loss_mode);
    }

    if ((st = reissner_beam_init(&b, &t.beam, err))) return st;

    if (t.excite_width > 0.0) {
        double lo = t.excite_position - 0.5 * t.excite_width;
        double hi = t.excite_position + 0.5 * t.excite_width;
        if (!(lo > 0.0 && hi < 1.0)) {
            double wmax = 2.0 * fmin(t.excite_position, 1.0 - t.excite_position);
            return rs_error(err, REISSNER_EINVAL,
                            "excite.width = %g at excite.position = %g reaches past the ends "
                            "(accepted: position +- width/2 inside (0, 1), i.e. width < %g)",
                            t.excite_width, t.excite_position, wmax);
        }
    }

    if ((st = rs_strategy_check_bc(&t, err))) return st;
    if (t.source_interval > 1 && t.synth_hold != REISSNER_HOLD_CUBIC)
        return rs_error(err, REISSNER_EINVAL,
                        "synth.source_interval = %d needs synth.hold = cubic (synth.hold = %s "
                        "evaluates the sources at every internal step: accepted there 0 or 1)",
                        t.source_interval, nm_shold[t.synth_hold]);

    /* normalise the direction (scaled first, so that huge or tiny components do not overflow).
     * A direction already of unit length to rounding is kept as it is, so that validation is
     * idempotent: renormalising a normalised vector can move its last digit (found by fuzzing:
     * write → load → validate changed `direction`). */
    m = fmax(fabs(t.excite_direction[0]), fmax(fabs(t.excite_direction[1]),
                                                fabs(t.excite_direction[2])));
    n = t.excite_direction[0] * t.excite_direction[0] +
        t.excite_direction[1] * t.excite_direction[1] +
        t.excite_direction[2] * t.excite_direction[2];
    if (!(m >= 0.5 && m <= 1.0 && fabs(n - 1.0) <= 8 * DBL_EPSILON)) {
        for (i = 0; i < 3; i++) t.excite_direction[i] /= m;
        n = sqrt(t.excite_direction[0] * t.excite_direction[0] +
                 t.excite_direction[1] * t.excite_direction[1] +
                 t.excite_direction[2] * t.excite_direction[2]);
        if (n != 1.0)
            for (i = 0; i < 3; i++) t.excite_direction[i] /= n;
    }

    *s = t;
    return REISSNER_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Writing
 * ------------------------------------------------------------------------------------------- */

static int file_needs_quotes(const char *f)
{
    size_t n = strlen(f);
    if (n == 0) return 0;
    return is_ws((unsigned char)f[0]) || is_ws((unsigned char)f[n - 1]) || f[0] == '"' ||
           f[0] == ';' || f[0] == '#' || strchr(f, ';') != NULL;
}

static void value_text(const reissner_scene *s, const keydef *k, char *buf, size_t n)
{
    char a[40], b[40], c[40];
    size_t used = 0;
    int i, x;
    buf[0] = '\0';
    switch (k->type) {
    case T_PRESET: rs_copy_str(buf, n, s->preset); return;
    case T_REAL: fmt_exact(buf, n, real_get(s, k)); return;
    case T_INT: snprintf(buf, n, "%d", int_get(s, k)); return;
    case T_ENUM:
        x = enum_get(s, k->id);
        if (x >= 0 && x < enum_count(k))
            rs_copy_str(buf, n, k->names[x]);
        else
            snprintf(buf, n, "?%d", x);
        return;
    case T_DIR:
        fmt_exact(a, sizeof a, s->excite_direction[0]);
        fmt_exact(b, sizeof b, s->excite_direction[1]);
        fmt_exact(c, sizeof c, s->excite_direction[2]);
        snprintf(buf, n, "%s %s %s", a, b, c);
        return;
    case T_FILE:
        if (!memchr(s->excite_file, '\0', sizeof s->excite_file)) return;
        if (file_needs_quotes(s->excite_file))
            snprintf(buf, n, "\"%s\"", s->excite_file);
        else
            rs_copy_str(buf, n, s->excite_file);
        return;
    case T_LPOS:
    case T_LQTY:
        for (i = 0; i < s->n_outputs && i < REISSNER_MAX_OUTPUTS && used + 1 < n; i++) {
            int w;
            if (k->type == T_LPOS)
                fmt_exact(a, sizeof a, s->outputs[i].position);
            else
                reissner_output_name(&s->outputs[i], a, sizeof a);
            w = snprintf(buf + used, n - used, "%s%s", i ? ", " : "", a);
            if (w < 0) break;
            used += (size_t)w;
        }
        return;
    }
}

static void write_key(const reissner_scene *s, const keydef *k, FILE *f, int commented)
{
    char v[2048];
    value_text(s, k, v, sizeof v);
    fprintf(f, "%s%s = %s", commented ? "; " : "", k->name, v);
    if (k->unit[0]) fprintf(f, " ; %s", k->unit);
    fputc('\n', f);
}

void reissner_scene_write(const reissner_scene *s, FILE *f)
{
    int sec, i;
    if (!s || !f) return;
    fputs("; libreissner scene: every key at full precision (reissner_scene_write)\n", f);
    if (known_preset(s->preset))
        fprintf(f, "preset = %s\n", s->preset);
    else
        fputs("; (not started from a known preset)\n", f);
    for (sec = S_STRING; sec < S_COUNT; sec++) {
        fprintf(f, "\n[%s]\n", section_names[sec]);
        if (sec == S_LOSS) {
            if (s->loss_mode == REISSNER_LOSS_SIGMA) {
                fputs("; sigma0/sigma1 are authoritative (they come last); the T60 pair is "
                      "inactive\n",
                      f);
                for (i = K_T60_LOW; i <= K_F_HIGH; i++) write_key(s, &keys[i], f, 0);
                for (i = K_SIGMA0; i <= K_SIGMA1; i++) write_key(s, &keys[i], f, 0);
            } else {
                fputs("; the T60 pair is authoritative; sigma0/sigma1 derived from it:\n", f);
                for (i = K_SIGMA0; i <= K_SIGMA1; i++) write_key(s, &keys[i], f, 1);
                for (i = K_T60_LOW; i <= K_F_HIGH; i++) write_key(s, &keys[i], f, 0);
            }
            continue;
        }
        for (i = 0; i < K_COUNT; i++)
            if (keys[i].sec == sec) write_key(s, &keys[i], f, 0);
    }
}

/* ---------------------------------------------------------------------------------------------
 * Light and heavy keys
 * ------------------------------------------------------------------------------------------- */

int reissner_scene_key_count(void) { return K_COUNT; }

const char *reissner_scene_key_name(int i, char *buf, size_t n)
{
    if (!buf || n == 0) return buf;
    if (i < 0 || i >= K_COUNT)
        buf[0] = '\0';
    else
        key_name(&keys[i], buf, n);
    return buf;
}

reissner_key_weight reissner_scene_key_weight(int i)
{
    return i >= 0 && i < K_COUNT ? keys[i].weight : REISSNER_KEY_HEAVY;
}

static int count_outputs(int n)
{
    return n < 0 ? 0 : n > REISSNER_MAX_OUTPUTS ? REISSNER_MAX_OUTPUTS : n;
}

/* 1 if key k has different values in a and b (every field the key's setter writes). */
static int key_differs(const reissner_scene *a, const reissner_scene *b, const keydef *k)
{
    int i, n;
    switch (k->type) {
    case T_PRESET: return strncmp(a->preset, b->preset, sizeof a->preset) != 0;
    case T_REAL: return real_get(a, k) != real_get(b, k);
    case T_INT: return int_get(a, k) != int_get(b, k);
    case T_ENUM: return enum_get(a, k->id) != enum_get(b, k->id);
    case T_DIR:
        for (i = 0; i < 3; i++)
            if (a->excite_direction[i] != b->excite_direction[i]) return 1;
        return 0;
    case T_FILE: return strncmp(a->excite_file, b->excite_file, sizeof a->excite_file) != 0;
    case T_LPOS:
        if (a->n_outputs != b->n_outputs || a->n_listen_positions != b->n_listen_positions)
            return 1;
        n = count_outputs(a->n_outputs);
        for (i = 0; i < n; i++)
            if (a->outputs[i].position != b->outputs[i].position) return 1;
        n = count_outputs(a->n_listen_positions);
        for (i = 0; i < n; i++)
            if (a->listen_positions[i] != b->listen_positions[i]) return 1;
        return 0;
    case T_LQTY:
        if (a->n_outputs != b->n_outputs) return 1;
        n = count_outputs(a->n_outputs);
        for (i = 0; i < n; i++)
            if (a->outputs[i].kind != b->outputs[i].kind ||
                a->outputs[i].index != b->outputs[i].index ||
                a->outputs[i].deriv != b->outputs[i].deriv)
                return 1;
        return 0;
    }
    return 1;
}

static int key_light(const reissner_scene *a, const reissner_scene *b, const keydef *k)
{
    return k->weight == W_LIGHT ||
           (k->weight == W_POINT && a->excite_width == 0.0 && b->excite_width == 0.0);
}

int reissner_scene_heavy_difference(const reissner_scene *a, const reissner_scene *b)
{
    int i;
    if (!a || !b) return -1;
    for (i = 0; i < K_COUNT; i++)
        if (!key_light(a, b, &keys[i]) && key_differs(a, b, &keys[i])) return i;
    return -1;
}

const char *reissner_scene_light_keys_text(char *buf, size_t n)
{
    size_t used = 0;
    int sec, i;
    if (!buf || n == 0) return buf;
    buf[0] = '\0';
    for (sec = 0; sec < S_COUNT; sec++) {
        int all = 1, any = 0, nk = 0; /* every key of the section light (section.*), any */
        for (i = 0; i < K_COUNT; i++)
            if (keys[i].sec == sec) {
                nk++;
                if (keys[i].weight != W_LIGHT) all = 0;
                if (keys[i].weight != W_HEAVY) any = 1;
            }
        if (!any) continue;
        if (nk < 2) all = 0; /* a section of one key: its name */
        used += (size_t)snprintf(buf + used, n - used, "%s%s.", used ? ", " : "",
                                 section_names[sec]);
        if (used >= n) break;
        if (all) {
            used += (size_t)snprintf(buf + used, n - used, "*");
        } else {
            int first = 1;
            for (i = 0; i < K_COUNT && used < n; i++) {
                if (keys[i].sec != sec || keys[i].weight == W_HEAVY) continue;
                used += (size_t)snprintf(buf + used, n - used, "%s%s%s", first ? "" : "/",
                                         keys[i].name,
                                         keys[i].weight == W_POINT ? " (of a point load)" : "");
                first = 0;
            }
        }
        if (used >= n) break;
    }
    return buf;
}

double reissner_strike_force(double t, double amplitude, double duration)
{
    if (!(t >= 0.0 && t <= duration) || !(duration > 0)) return 0.0;
    return amplitude * 0.5 * (1.0 - cos(2.0 * RS_PI * t / duration));
}

void reissner_scene_excitation(const reissner_scene *s, double fs, size_t start, size_t n,
                               double *buf)
{
    if (!buf) return;
    if (!s || !(fs > 0)) { /* nothing to render: silence */
        for (size_t i = 0; i < n; i++) buf[i] = 0.0;
        return;
    }
    for (size_t i = 0; i < n; i++) {
        double t = (double)(start + i) / fs - s->excite_time;
        buf[i] = s->excite_kind == REISSNER_EXCITE_STRIKE
                     ? reissner_strike_force(t, s->excite_amplitude, s->excite_duration)
                     : 0.0;
    }
}

double reissner_scene_effective_cutoff(const reissner_scene *s)
{
    return s->cutoff > 0 ? s->cutoff : fmin(20000.0, 0.45 * s->sample_rate);
}
