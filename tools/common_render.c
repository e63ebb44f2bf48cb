/* The rendering pieces reissner-render and reissner-sweep share (render_util.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>
#include "render_util.h"
#include "bench_util.h"

int rt_sound_format(const char *path, const char *flag, const char *format, int format_given,
                    int *major, int *subtype, char *err)
{
    if (!strcmp(format, "float")) *subtype = SF_FORMAT_FLOAT;
    else if (!strcmp(format, "pcm24")) *subtype = SF_FORMAT_PCM_24;
    else if (!strcmp(format, "pcm16")) *subtype = SF_FORMAT_PCM_16;
    else {
        snprintf(err, REISSNER_ERRLEN, "--format '%s' is not one of float, pcm24, pcm16", format);
        return -1;
    }
    const char *ext = strrchr(path, '.');
    if (ext && !strcasecmp(ext, ".wav")) *major = SF_FORMAT_WAV;
    else if (ext && !strcasecmp(ext, ".flac")) *major = SF_FORMAT_FLAC;
    else if (ext && (!strcasecmp(ext, ".aiff") || !strcasecmp(ext, ".aif"))) *major = SF_FORMAT_AIFF;
    else {
        snprintf(err, REISSNER_ERRLEN,
                 "%s '%.300s': unknown extension (accepted: .wav .flac .aiff)", flag, path);
        return -1;
    }
    if (*major == SF_FORMAT_FLAC && *subtype == SF_FORMAT_FLOAT) {
        if (format_given) {
            snprintf(err, REISSNER_ERRLEN,
                     "--format float: FLAC stores integers only (use pcm24 or pcm16)");
            return -1;
        }
        *subtype = SF_FORMAT_PCM_24; /* FLAC's default */
    }
    return 0;
}

int rt_read_force(const char *path, const char *key, double fs, double **out, long *frames,
                  char *err)
{
    SF_INFO ii;
    memset(&ii, 0, sizeof ii);
    *out = NULL;
    *frames = 0;
    SNDFILE *in = sf_open(path, SFM_READ, &ii);
    if (!in) {
        snprintf(err, REISSNER_ERRLEN, "%s '%.300s': %s", key, path, sf_strerror(NULL));
        return -1;
    }
    if (fabs(ii.samplerate - fs) > 0) {
        snprintf(err, REISSNER_ERRLEN,
                 "%s '%.300s' has sample rate %d Hz but synth.sample_rate = %g Hz (set "
                 "--set synth.sample_rate=%d or resample the file)",
                 key, path, ii.samplerate, fs, ii.samplerate);
        sf_close(in);
        return -1;
    }
    double *buf = malloc((size_t)ii.frames * (size_t)ii.channels * sizeof *buf + 1);
    double *f = malloc((size_t)ii.frames * sizeof *f + 1);
    if (!buf || !f) {
        free(buf);
        free(f);
        sf_close(in);
        snprintf(err, REISSNER_ERRLEN, "out of memory reading the force signal");
        return -1;
    }
    sf_count_t n = sf_readf_double(in, buf, ii.frames);
    for (sf_count_t t = 0; t < n; t++) f[t] = buf[t * ii.channels];
    free(buf);
    sf_close(in);
    *out = f;
    *frames = (long)n;
    return 0;
}

void rt_force(const reissner_scene *sc, const double *file, long frames, size_t total,
              double *force)
{
    if (sc->excite_kind == REISSNER_EXCITE_SIGNAL) {
        for (size_t i = 0; i < total; i++)
            force[i] = (file && (long)i < frames) ? sc->excite_amplitude * file[i] : 0.0;
        force[total] = force[total + 1] = 0.0;
    } else {
        reissner_scene_excitation(sc, sc->sample_rate, 0, total + 1, force);
    }
}

void rt_channel_comment(const reissner_scene *sc, int per_order, int normalize, char *com,
                        size_t n)
{
    const int nord = per_order ? sc->order : 1, nch = sc->n_outputs * nord;
    size_t cl = (size_t)snprintf(com, n, "reissner channels:");
    for (int o = 0; o < nch && cl + 80 < n; o++) {
        const reissner_output *ou = &sc->outputs[o / nord];
        char nm[64];
        reissner_output_name(ou, nm, sizeof nm);
        const char *u = ou->kind == REISSNER_OUT_SUPPORT ? (ou->index < 3 ? "N" : "N m")
                        : ou->kind == REISSNER_OUT_U && ou->index < 3 ? "rad"
                                                                      : "m";
        const char *d = ou->kind == REISSNER_OUT_SUPPORT ? ""
                        : ou->deriv == 1                 ? "/s"
                        : ou->deriv == 2                 ? "/s^2"
                                                         : "";
        char ord[16] = "";
        if (per_order) snprintf(ord, sizeof ord, "[%d]", o % nord + 1);
        cl += (size_t)snprintf(com + cl, n - cl, "%s %s%s [%s%s%s]", o ? ";" : "", nm, ord,
                               normalize ? "normalised " : "", u, d);
    }
}

int rt_process(reissner_synth *syn, reissner_reference *ref, int per_order, const double *force,
               size_t total, int nch, double *data, double *first_fault, int progress,
               const char *prog)
{
    enum { BLOCK = 256 };
    double inbuf[BLOCK], outbuf[REISSNER_MAX_OUTPUTS][BLOCK];
    double *outp[REISSNER_MAX_OUTPUTS];
    for (int o = 0; o < nch; o++) outp[o] = outbuf[o];
    const double fs = ref ? reissner_reference_sample_rate(ref)
                          : reissner_model_sample_rate(reissner_synth_model(syn));
    double t1 = bu_now(), last = t1;
    int shown = 0, rc = 0;
    const int stderr_tty = isatty(STDERR_FILENO);
    *first_fault = -1;
    for (size_t pos = 0; pos < total; pos += BLOCK) {
        size_t n = total - pos < BLOCK ? total - pos : BLOCK;
        memcpy(inbuf, force + pos, n * sizeof *inbuf);
        reissner_status pst = ref         ? reissner_reference_process(ref, inbuf, outp, n)
                              : per_order ? reissner_synth_process_orders(syn, inbuf, outp, n)
                                          : reissner_synth_process(syn, inbuf, outp, n);
        if (pst != REISSNER_OK) {
            if (ref && *first_fault < 0)
                fprintf(stderr, "%s: warning: the reference solver did not converge "
                                "or went non-finite near t = %.4f s (the count follows)\n",
                        prog, pos / fs);
            if (*first_fault < 0) {
                /* a non-finite input sample is located exactly; a fault of the state or the
                 * outputs (or an unconverged reference step) only to its block */
                *first_fault = (double)pos;
                for (size_t i = 0; i < n; i++)
                    if (!isfinite(inbuf[i])) {
                        *first_fault = (double)(pos + i);
                        break;
                    }
            }
            rc = 1;
        }
        for (size_t i = 0; i < n; i++)
            for (int o = 0; o < nch; o++) data[(pos + i) * nch + o] = outbuf[o][i];
        double tn = bu_now();
        /* the progress bar only on a terminal: never carriage returns in a log or a pipe */
        if (progress && stderr_tty && tn - t1 > 1.0 && (tn - last > 0.1 || pos + n >= total)) {
            double fr = (double)(pos + n) / total;
            int w = (int)(fr * 40);
            fprintf(stderr, "\r[%.*s%*s] %3.0f%%", w, "========================================",
                    40 - w, "", 100 * fr);
            last = tn;
            shown = 1;
        }
    }
    if (shown) fprintf(stderr, "\n");
    return rc;
}

void rt_warn_status(const reissner_synth *syn, const reissner_scene *sc, double first_fault,
                    const char *prog)
{
    reissner_synth_status ss;
    reissner_synth_get_status(syn, &ss);
    if (ss.kc_ratio_max > 1.0 && sc->series == REISSNER_SERIES_TRUNCATED) {
        fprintf(stderr,
                "%s: warning: the input leaves the Volterra series' domain: the "
                "Kirchhoff-Carrier pitch-glide ratio reached %.3g (> 1)%s; use "
                "synth.series = renormalised (at synth.order = 1 or 2: the resonators glide), "
                "lower excite.amplitude, add loss, or check against synth.engine = "
                "reference\n",
                prog, ss.kc_ratio_max, isinf(ss.kc_ratio_max) ? " (an undamped mode)" : "");
    }
    if (ss.renorm_rho_max > REISSNER_RENORM_RHO_LIMIT && sc->series == REISSNER_SERIES_RENORMALISED)
        fprintf(stderr,
                "%s: warning: the renormalised series' remaining-error indicator rho_rn reached "
                "%.3g (> %g, " REISSNER_RENORM_RHO_MEANING "): the fast, non-resonant part of "
                "the cubic coupling that the gliding resonators leave out is no longer small; "
                "strike softer (rho_rn grows as the force squared: excite.amplitude x %.2g "
                "brings it to the limit), or for the exact sound use synth.engine = reference "
                "(slow)\n",
                prog, ss.renorm_rho_max, REISSNER_RENORM_RHO_LIMIT,
                sqrt(REISSNER_RENORM_RHO_LIMIT / ss.renorm_rho_max));
    if (ss.renorm_clamps)
        fprintf(stderr,
                "%s: warning: the renormalised series clamped %lu frequency "
                "updates to the stable range (a shift of up to %.0f cents): the strike is "
                "beyond what the gliding resonators can hold; lower excite.amplitude\n",
                prog, ss.renorm_clamps, ss.renorm_cents_max);
    if (ss.feed_warnings)
        fprintf(stderr,
                "%s: warning: the input put %.1f dB of the order-1 slope energy "
                "outside the modes that feed orders >= 2 (the plan allows %.1f dB for "
                "synth.tolerance = %g dB, %lu blocks above): the products miss more than the "
                "tolerance; lower synth.tolerance (0: every mode feeds) or plan for the strike "
                "you play (excite.duration)\n",
                prog, 10 * log10(ss.feed_share_max), 10 * log10(ss.feed_budget), sc->tolerance,
                ss.feed_warnings);
    if (ss.spin_warnings)
        fprintf(stderr,
                "%s: warning: the torque turns the whole string (string.twist = "
                "free: the rigid spin, no restoring force) by up to %.3g rad%s; the "
                "Volterra orders >= 2 expand in this rotation; use string.twist = fixed or a "
                "smaller torque\n",
                prog, ss.spin_max, sc->beam.sigma0 == 0 ? " and growing (loss.sigma0 = 0)" : "");
    if (ss.faults)
        fprintf(stderr,
                "%s: error: %lu non-finite values were met (first near t = "
                "%.4f s); the synth was reset to silence each time\n",
                prog, ss.faults, first_fault / sc->sample_rate);
}
