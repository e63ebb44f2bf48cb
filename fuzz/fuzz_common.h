/* Shared checks of the scene fuzzers (fuzz_scene.c, fuzz_set.c); also compiled by gcc into the
 * Check suite (tests/test_fuzzregress.c).  Needs _POSIX_C_SOURCE >= 200809L (open_memstream). */
#ifndef REISSNER_FUZZ_COMMON_H
#define REISSNER_FUZZ_COMMON_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "reissner/reissner.h"

/* A failing call leaves a non-empty message, NUL-terminated within REISSNER_ERRLEN. */
static void fz_check_err(reissner_status st, const char *err)
{
    if (st == REISSNER_OK) return;
    size_t n = 0;
    while (n < REISSNER_ERRLEN && err[n]) n++;
    if (n == REISSNER_ERRLEN || n == 0) {
        fprintf(stderr, "fuzz: status %d with a message that is %s\n", (int)st,
                n ? "not NUL-terminated" : "empty");
        abort();
    }
}

/* The scene as text (reissner_scene_write); the caller frees it. */
static char *fz_write(const reissner_scene *s)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) abort();
    reissner_scene_write(s, f);
    fclose(f);
    return buf;
}

/* Validate a copy of s; if valid: write, reload onto the default scene, validate and write again
 * (the texts must agree), then plan a small model (order 1, at most 6 modes per family) and run
 * it for 64 samples: the outputs must be finite. */
static void fz_validated_scene(const reissner_scene *s)
{
    char err[REISSNER_ERRLEN];
    reissner_scene v = *s;
    memset(err, 'x', sizeof err);
    reissner_status st = reissner_scene_validate(&v, err);
    fz_check_err(st, err);
    if (st != REISSNER_OK) return;
    char *t1 = fz_write(&v);
    reissner_scene r;
    reissner_scene_default(&r);
    st = reissner_scene_load_string(&r, t1, "written.ini", err);
    if (st == REISSNER_OK) st = reissner_scene_validate(&r, err);
    if (st != REISSNER_OK) {
        fprintf(stderr, "fuzz: a written scene does not read back: %s\n--- text:\n%s", err, t1);
        abort();
    }
    char *t2 = fz_write(&r);
    if (strcmp(t1, t2) != 0) {
        fprintf(stderr, "fuzz: write(load(write(s))) != write(s)\n--- first:\n%s--- second:\n%s",
                t1, t2);
        abort();
    }
    free(t1);
    free(t2);
    /* a small plan: order 1, few modes (planning cost grows with the mode count) */
    v.order = 1;
    v.oversample = 0;
    v.engine = REISSNER_ENGINE_VOLTERRA;
    if (v.modes == 0 || v.modes > 6) v.modes = 6;
    if (v.ref_cap == 0 || v.ref_cap > 12) v.ref_cap = 12;
    reissner_model *m = NULL;
    reissner_synth *sy = NULL;
    memset(err, 'x', sizeof err);
    st = reissner_model_create(&v, &m, err);
    fz_check_err(st, err);
    if (st == REISSNER_OK) {
        st = reissner_synth_create(m, &sy, err);
        fz_check_err(st, err);
    }
    if (st == REISSNER_OK) {
        double in[64], buf[REISSNER_MAX_OUTPUTS][64], *out[REISSNER_MAX_OUTPUTS];
        for (int o = 0; o < REISSNER_MAX_OUTPUTS; o++) out[o] = buf[o];
        reissner_scene_excitation(reissner_model_scene(m), reissner_model_sample_rate(m), 0, 64,
                                  in);
        reissner_synth_process(sy, in, out, 64);
        for (int o = 0; o < reissner_model_n_outputs(m); o++)
            for (int i = 0; i < 64; i++)
                if (!(buf[o][i] - buf[o][i] == 0)) {
                    fprintf(stderr, "fuzz: non-finite output %g (channel %d, sample %d)\n",
                            buf[o][i], o, i);
                    abort();
                }
    }
    reissner_synth_free(sy);
    reissner_model_free(m);
}
#endif
