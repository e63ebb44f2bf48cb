/* reissner~ — message parsing without Pd (reissner_msg.h). */
#include "reissner_msg.h"
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const rmsg_selectors =
    "strike set preset order cutoff excite listen reset info";

static reissner_status rmsg_fail(char *err, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, REISSNER_ERRLEN, fmt, ap);
        va_end(ap);
    }
    return REISSNER_EINVAL;
}

void rmsg_format_float(double f, char *buf, size_t n)
{
    if (!isfinite(f)) { /* Pd floats can be inf/nan; the scene parser refuses them by name */
        snprintf(buf, n, "%s", f != f ? "nan" : f > 0 ? "inf" : "-inf");
        return;
    }
    for (int p = 6; p <= 9; p++) {
        snprintf(buf, n, "%.*g", p, f);
        if ((float)strtod(buf, NULL) == (float)f) return;
    }
}

/* An atom as text (for messages and scene values). */
static void atom_text(const rmsg_atom *a, char *buf, size_t n)
{
    if (a->is_float) rmsg_format_float(a->f, buf, n);
    else snprintf(buf, n, "%s", a->s ? a->s : "");
}

static void lower(const char *in, char *out, size_t n)
{
    size_t i = 0;
    for (; in[i] && i + 1 < n; i++) out[i] = (char)tolower((unsigned char)in[i]);
    out[i] = 0;
}

/* A message taking exactly one float: its text into a->value[0] under `key`. */
static reissner_status one_float(const char *sel, const char *key, const char *what,
                                 const char *accepted, int argc, const rmsg_atom *argv,
                                 rmsg_action *a, char *err)
{
    char t[64];
    if (argc != 1 || !argv[0].is_float) {
        if (argc >= 1) atom_text(&argv[0], t, sizeof t);
        return rmsg_fail(err, "%s: %s%s%s%s needs one number, %s (accepted: %s)", sel, what,
                    argc ? " '" : "", argc ? t : "", argc ? "'" : "",
                    argc == 0 ? "got nothing" : argc > 1 ? "got more than one atom"
                                                         : "got a symbol",
                    accepted);
    }
    a->kind = RMSG_SET;
    a->npairs = 1;
    snprintf(a->key[0], RMSG_KEYLEN, "%s", key);
    rmsg_format_float(argv[0].f, a->value[0], RMSG_VALLEN);
    return REISSNER_OK;
}

reissner_status rmsg_parse(const char *sel, int argc, const rmsg_atom *argv, rmsg_action *a,
                           char *err)
{
    char t[128];
    if (!a) return rmsg_fail(err, "internal: NULL action");
    memset(a, 0, sizeof *a);
    if (!sel || !*sel) return rmsg_fail(err, "empty message (accepted: %s)", rmsg_selectors);
    if (argc < 0 || (argc > 0 && !argv) || argc > RMSG_MAXATOMS)
        return rmsg_fail(err, "%s: %d atoms (accepted: at most %d)", sel, argc, RMSG_MAXATOMS);
    for (int i = 0; i < argc; i++)
        if (!argv[i].is_float && !argv[i].s) return rmsg_fail(err, "%s: atom %d is empty", sel, i + 1);

    if (!strcmp(sel, "strike")) {
        a->kind = RMSG_STRIKE;
        if (argc > 2) return rmsg_fail(err, "strike: %d arguments (accepted: strike [amplitude N "
                                       "[duration s]])", argc);
        if (argc >= 1) {
            atom_text(&argv[0], t, sizeof t);
            if (!argv[0].is_float)
                return rmsg_fail(err, "strike: amplitude '%s' is not a number (accepted: -1e+06 to "
                                 "1e+06 N, or N*m for a torque)", t);
            if (!(argv[0].f >= -1e6 && argv[0].f <= 1e6))
                return rmsg_fail(err, "strike: amplitude %s is out of range (accepted: -1e+06 to "
                                 "1e+06 N, or N*m for a torque)", t);
            a->has_amp = 1;
            a->amp = argv[0].f;
        }
        if (argc == 2) {
            atom_text(&argv[1], t, sizeof t);
            if (!argv[1].is_float)
                return rmsg_fail(err, "strike: duration '%s' is not a number (accepted: (0, 10] s)",
                            t);
            if (!(argv[1].f > 0 && argv[1].f <= 10))
                return rmsg_fail(err, "strike: duration %s s is out of range (accepted: (0, 10] s)",
                            t);
            a->has_dur = 1;
            a->dur = argv[1].f;
        }
        return REISSNER_OK;
    }
    if (!strcmp(sel, "set")) {
        if (argc < 2)
            return rmsg_fail(err, "set: %s (accepted: set section.key value..., e.g. set "
                             "string.tension 72)",
                        argc == 0 ? "no key and no value" : "no value");
        if (argv[0].is_float) {
            atom_text(&argv[0], t, sizeof t);
            return rmsg_fail(err, "set: the key '%s' is a number (accepted: a symbol section.key, "
                             "e.g. string.tension)", t);
        }
        if (strlen(argv[0].s) >= RMSG_KEYLEN)
            return rmsg_fail(err, "set: key '%.60s...' is too long (accepted: section.key, at most "
                             "%d characters)", argv[0].s, RMSG_KEYLEN - 1);
        a->kind = RMSG_SET;
        a->npairs = 1;
        snprintf(a->key[0], RMSG_KEYLEN, "%s", argv[0].s);
        size_t len = 0;
        for (int i = 1; i < argc; i++) {
            atom_text(&argv[i], t, sizeof t);
            size_t l = strlen(t);
            if (len + l + 2 > RMSG_VALLEN)
                return rmsg_fail(err, "set %s: value too long (accepted: at most %d characters)",
                            a->key[0], RMSG_VALLEN - 1);
            if (i > 1) a->value[0][len++] = ' ';
            memcpy(a->value[0] + len, t, l + 1);
            len += l;
        }
        return REISSNER_OK;
    }
    if (!strcmp(sel, "preset")) {
        if (argc != 1 || argv[0].is_float) {
            if (argc >= 1) atom_text(&argv[0], t, sizeof t);
            return rmsg_fail(err, "preset: %s%s%s (accepted: one preset name: steel-e2 steel-e4 "
                             "piano-c4 nylon-g3 steel-bar rubber-bar)",
                        argc == 0 ? "no name" : argc > 1 ? "more than one name" : "'",
                        argc == 1 ? t : "", argc == 1 ? "' is a number" : "");
        }
        reissner_scene tmp;
        char e2[REISSNER_ERRLEN];
        if (reissner_scene_preset(&tmp, argv[0].s, e2)) return rmsg_fail(err, "preset: %s", e2);
        a->kind = RMSG_PRESET;
        snprintf(a->preset, sizeof a->preset, "%s", argv[0].s);
        return REISSNER_OK;
    }
    if (!strcmp(sel, "order"))
        return one_float(sel, "synth.order", "the Volterra order", "integer 1 to 3", argc, argv,
                         a, err);
    if (!strcmp(sel, "cutoff"))
        return one_float(sel, "synth.cutoff", "the cutoff",
                         "0 (default: min(20 kHz, 0.45 fs)), or 1 Hz to 1e+06 Hz, below fs/2",
                         argc, argv, a, err);
    if (!strcmp(sel, "excite"))
        return one_float(sel, "excite.position", "the position",
                         "a fraction of the length in (0, 1)", argc, argv, a, err);
    if (!strcmp(sel, "listen")) {
        if (argc < 1 || !argv[0].is_float) {
            if (argc >= 1) atom_text(&argv[0], t, sizeof t);
            return rmsg_fail(err, "listen: position %s%s%s (accepted: listen X [quantity ...], X a "
                             "fraction of the length in 0 to 1)",
                        argc ? "'" : "missing", argc ? t : "", argc ? "' is not a number" : "");
        }
        if (argc - 1 > REISSNER_MAX_OUTPUTS)
            return rmsg_fail(err, "listen: %d quantities (accepted: 1 to %d)", argc - 1,
                        REISSNER_MAX_OUTPUTS);
        a->kind = RMSG_SET;
        int p = 0;
        if (argc > 1) { /* the quantities first, then the position (pairs them) */
            size_t len = 0;
            snprintf(a->key[p], RMSG_KEYLEN, "listen.quantity");
            for (int i = 1; i < argc; i++) {
                atom_text(&argv[i], t, sizeof t);
                if (argv[i].is_float)
                    return rmsg_fail(err, "listen: quantity %d '%s' is a number (accepted: a1 a2 a3 "
                                     "b1 b2 b3 x1 x2 x3 [.vel|.acc], support.f1 f2 f3 m1 m2 m3)",
                                i, t);
                size_t l = strlen(t);
                if (len + l + 2 > RMSG_VALLEN)
                    return rmsg_fail(err, "listen: quantities too long (accepted: at most %d "
                                     "characters)", RMSG_VALLEN - 1);
                if (i > 1) a->value[p][len++] = ' ';
                memcpy(a->value[p] + len, t, l + 1);
                len += l;
            }
            p++;
        }
        snprintf(a->key[p], RMSG_KEYLEN, "listen.position");
        rmsg_format_float(argv[0].f, a->value[p], RMSG_VALLEN);
        a->npairs = p + 1;
        return REISSNER_OK;
    }
    if (!strcmp(sel, "reset") || !strcmp(sel, "info")) {
        if (argc) return rmsg_fail(err, "%s: takes no arguments, got %d", sel, argc);
        a->kind = sel[0] == 'r' ? RMSG_RESET : RMSG_INFO;
        return REISSNER_OK;
    }
    return rmsg_fail(err, "unknown message '%.64s' (accepted: %s)", sel, rmsg_selectors);
}

int rmsg_key_is_light(const char *key)
{
    static const char *const light[] = {"excite.amplitude", "excite.duration", "excite.time",
                                        "excite.kind",      "excite.file",     "synth.duration",
                                        NULL};
    char k[RMSG_KEYLEN];
    lower(key, k, sizeof k);
    for (int i = 0; light[i]; i++)
        if (!strcmp(k, light[i])) return 1;
    return 0;
}

reissner_status rmsg_apply(const rmsg_action *a, reissner_scene *scene, int *replan, char *err)
{
    if (replan) *replan = 0;
    if (!a || !scene) return rmsg_fail(err, "internal: NULL argument");
    if (a->kind == RMSG_PRESET) {
        reissner_scene tmp;
        if (reissner_scene_preset(&tmp, a->preset, err)) return REISSNER_EINVAL;
        *scene = tmp;
        if (replan) *replan = 1;
        return REISSNER_OK;
    }
    if (a->kind != RMSG_SET) return REISSNER_OK;
    reissner_scene tmp = *scene;
    int heavy = 0;
    for (int i = 0; i < a->npairs && i < RMSG_MAXPAIRS; i++) {
        char k[RMSG_KEYLEN], v[64];
        lower(a->key[i], k, sizeof k);
        lower(a->value[i], v, sizeof v);
        if (!strcmp(k, "synth.sample_rate"))
            return rmsg_fail(err, "set synth.sample_rate %s: reissner~ runs at Pd's sample rate (%g Hz "
                             "now; accepted: no value, change Pd's rate instead)",
                        a->value[i], scene->sample_rate);
        if (!strcmp(k, "synth.engine") &&
            !strncmp(v, "reference", 9))
            return rmsg_fail(err, "set synth.engine %s: the exact reference solver is far from real "
                             "time (accepted in reissner~: volterra; render the reference with "
                             "reissner-render)", a->value[i]);
        if (reissner_scene_set(&tmp, a->key[i], a->value[i], err)) return REISSNER_EINVAL;
        if (!rmsg_key_is_light(a->key[i])) heavy = 1;
    }
    *scene = tmp;
    if (replan) *replan = heavy;
    return REISSNER_OK;
}

int rmsg_tokenize(char *line, const char **sel, rmsg_atom *atoms, int max)
{
    int n = -1;
    *sel = NULL;
    char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
        if (!*p) break;
        char *tok = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') p++;
        if (*p) *p++ = 0;
        size_t l = strlen(tok);
        if (l && tok[l - 1] == ';') tok[--l] = 0;
        if (!l) continue;
        if (n < 0) {
            *sel = tok;
            n = 0;
            continue;
        }
        if (n >= max) return -1;
        char *end;
        double d = strtod(tok, &end);
        /* Pd reads decimal numbers only (no hex, no inf/nan words) */
        int num = *end == 0 && end != tok && !strpbrk(tok, "xXnNiI");
        atoms[n].is_float = num;
        atoms[n].f = num ? (double)(float)d : 0.0;
        atoms[n].s = num ? NULL : tok;
        n++;
    }
    return *sel ? n : -1;
}
