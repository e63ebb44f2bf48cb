/* libreissner — carrying the order-1 state between two plans by projection (transfer.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "internal.h"
#include "reissner/transfer.h"

struct reissner_mode_index {
    const reissner_model *m;
    const reissner_modal *mb;
    int kmax[REISSNER_NFAM];   /* largest k present per family, -1 = none */
    int off[REISSNER_NFAM];    /* start of the family's rows in tab */
    int *tab;                  /* per (family, k): two mode indices (-1 = none) */
    double *eta, *etadot;      /* scratch, mb->n each */
};

reissner_status reissner_mode_index_create(const reissner_model *m, reissner_mode_index **out,
                                           char *err)
{
    if (!m || !out) return rs_error(err, REISSNER_EINVAL, "mode index: NULL argument");
    *out = NULL;
    reissner_mode_index *ix = calloc(1, sizeof *ix);
    if (!ix) return rs_error(err, REISSNER_ENOMEM, "mode index: out of memory");
    ix->m = m;
    ix->mb = reissner_model_modal(m);
    const int n = ix->mb->n;
    for (int f = 0; f < REISSNER_NFAM; f++) ix->kmax[f] = -1;
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &ix->mb->modes[j];
        if (md->k > ix->kmax[md->family]) ix->kmax[md->family] = md->k;
    }
    int rows = 0;
    for (int f = 0; f < REISSNER_NFAM; f++) {
        ix->off[f] = rows;
        rows += ix->kmax[f] + 1;
    }
    size_t nn = (size_t)(n > 0 ? n : 1);
    ix->tab = malloc((size_t)(rows > 0 ? rows : 1) * 2 * sizeof *ix->tab);
    ix->eta = calloc(nn, sizeof *ix->eta);
    ix->etadot = calloc(nn, sizeof *ix->etadot);
    if (!ix->tab || !ix->eta || !ix->etadot) {
        reissner_mode_index_free(ix);
        return rs_error(err, REISSNER_ENOMEM, "mode index: out of memory (%d modes)", n);
    }
    for (int r = 0; r < 2 * rows; r++) ix->tab[r] = -1;
    for (int j = 0; j < n; j++) {
        const reissner_mode *md = &ix->mb->modes[j];
        int *row = &ix->tab[2 * (ix->off[md->family] + md->k)];
        if (row[0] < 0) row[0] = j;
        else if (row[1] < 0) row[1] = j;
        else {
            reissner_mode_index_free(ix);
            return rs_error(err, REISSNER_EINVAL,
                            "mode index: more than two modes of family %s at k = %d",
                            reissner_family_name(md->family), md->k);
        }
    }
    *out = ix;
    return REISSNER_OK;
}

void reissner_mode_index_free(reissner_mode_index *ix)
{
    if (!ix) return;
    free(ix->tab);
    free(ix->eta);
    free(ix->etadot);
    free(ix);
}

static const int *index_row(const reissner_mode_index *ix, reissner_family f, int k)
{
    if ((int)f < 0 || (int)f >= REISSNER_NFAM || k < 0 || k > ix->kmax[f]) return NULL;
    return &ix->tab[2 * (ix->off[f] + k)];
}

int reissner_mode_index_find(const reissner_mode_index *ix, reissner_family f, reissner_branch b,
                             int k)
{
    if (!ix) return -1;
    const int *row = index_row(ix, f, k);
    if (!row) return -1;
    for (int r = 0; r < 2; r++)
        if (row[r] >= 0 && ix->mb->modes[row[r]].branch == b) return row[r];
    return -1;
}

/* ∫0^1 trig(kπs)² ds of component c of a model under `twist` (0 when the parities differ). */
static double weight(reissner_twist td, reissner_twist ts, int c, int k)
{
    int cd = reissner_component_is_cos(td, c), cs = reissner_component_is_cos(ts, c);
    if (cd != cs) return 0.0;
    if (k > 0) return 0.5;
    return cd ? 1.0 : 0.0;
}

reissner_status reissner_synth_transfer_indexed(reissner_synth *dst, reissner_mode_index *dix,
                                                const reissner_synth *src,
                                                reissner_mode_index *six,
                                                reissner_transfer_info *info)
{
    if (!dst || !dix || !src || !six || dix == six) return REISSNER_EINVAL;
    const reissner_modal *dm = dix->mb, *sm = six->mb;
    reissner_transfer_info inf = {0, 0, 0.0, 0.0};
    if (reissner_synth_get_state(src, 1, six->eta, six->etadot) != REISSNER_OK)
        return REISSNER_EINVAL;
    for (int j = 0; j < sm->n; j++) {
        const reissner_mode *md = &sm->modes[j];
        if (!md->dynamic) continue;
        double e = md->omega * md->omega * six->eta[j] * six->eta[j] +
                   six->etadot[j] * six->etadot[j];
        if (!isfinite(e)) return REISSNER_ENUM;
        inf.e_src += e;
        const int *row = index_row(dix, md->family, md->k);
        int has = 0;
        for (int r = 0; row && r < 2; r++) has |= row[r] >= 0 && dm->modes[row[r]].dynamic;
        if (!has) inf.dropped++, inf.e_dropped += e;
    }
    const double Ld = dm->beam.L;
    const double *Jd = dm->beam.J;
    for (int i = 0; i < dm->n; i++) {
        const reissner_mode *mi = &dm->modes[i];
        double x = 0.0, v = 0.0;
        int got = 0;
        const int *row = mi->dynamic ? index_row(six, mi->family, mi->k) : NULL;
        for (int r = 0; row && r < 2; r++) {
            int j = row[r];
            if (j < 0 || !sm->modes[j].dynamic) continue;
            const reissner_mode *mj = &sm->modes[j];
            double P = 0.0;
            for (int c = 0; c < 6; c++)
                P += mi->coef[c] * Jd[c] * mj->coef[c] *
                     weight(dm->beam.twist, sm->beam.twist, c, mi->k);
            P *= Ld;
            x += P * six->eta[j];
            v += P * six->etadot[j];
            got = 1;
        }
        dix->eta[i] = x;
        dix->etadot[i] = v;
        inf.carried += got;
    }
    reissner_status st = reissner_synth_set_state(dst, 1, dix->eta, dix->etadot);
    if (st) return st == REISSNER_EINVAL ? REISSNER_ENUM : st;
    if (info) *info = inf;
    return REISSNER_OK;
}

reissner_status reissner_synth_transfer(reissner_synth *dst, const reissner_model *dm,
                                        const reissner_synth *src, const reissner_model *sm,
                                        reissner_transfer_info *info, char *err)
{
    reissner_mode_index *a = NULL, *b = NULL;
    reissner_status st;
    if (!dst || !dm || !src || !sm)
        return rs_error(err, REISSNER_EINVAL, "transfer: NULL argument");
    if ((st = reissner_mode_index_create(dm, &a, err)) ||
        (st = reissner_mode_index_create(sm, &b, err))) {
        reissner_mode_index_free(a);
        return st;
    }
    st = reissner_synth_transfer_indexed(dst, a, src, b, info);
    if (st) rs_error(err, st, "transfer: the source state is not finite or the arguments are bad");
    reissner_mode_index_free(a);
    reissner_mode_index_free(b);
    return st;
}
