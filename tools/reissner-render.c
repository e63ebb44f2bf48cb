/* reissner-render — render a scene to an audio file.
 *
 *   reissner-render [SCENE.ini | --preset NAME] [--set section.key=value ...] -o OUT
 *                   [--input FORCE.wav] [--format float|pcm24|pcm16] [--normalize]
 *                   [--quiet] [--help]
 *
 * Output channels are the scene's [listen] quantities in SI units (N, m, m/s, ...), unless
 * --normalize scales the whole file to a peak of -1 dBFS (the gain is printed). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <sndfile.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "reissner/reference.h"
#include "reissner/reissner.h"
#include "render_util.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Process CPU time (the machine may be shared: wall time alone says little). */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: reissner-render [SCENE.ini | --preset NAME] [--set section.key=value ...]\n"
            "                       -o OUT.{wav,flac,aiff} [--input FORCE.wav]\n"
            "                       [--format float|pcm24|pcm16] [--normalize] [--quiet]\n"
            "                       [--per-order] [--keep-diverged]\n"
            "  SCENE.ini       scene file (starts from the default preset steel-e2)\n"
            "  --preset NAME   start from a preset:");
    for (const char *const *p = reissner_preset_names(); *p; p++) fprintf(f, " %s", *p);
    fprintf(f, "\n"
               "  --set K=V       override one scene key, e.g. --set string.tension=80\n"
               "  -o OUT          output file; the extension chooses WAV, FLAC or AIFF\n"
               "  --input FILE    force signal (first channel, times excite.amplitude); sets\n"
               "                  excite.kind = signal; its sample rate must equal the scene's\n"
               "                  (a scene with kind = signal may name it in excite.file instead)\n"
               "  --format F      float (default; not for FLAC), pcm24 or pcm16\n"
               "  --normalize     scale to a peak of -1 dBFS (default: SI units)\n"
               "  --per-order     one channel per listen quantity and Volterra order\n"
               "                  (channel o*N + k is order k of quantity o; they sum to it)\n"
               "  --quiet         print nothing but errors\n"
               "  --keep-diverged exit 0 even when order 3 diverged (rho31 > 10: by default an\n"
               "                  error line and exit status 3; the file is written either way)\n");
}

/* Everything main allocates, so that every exit path frees it (leak checkers stay quiet). */
static reissner_model *model;
static reissner_synth *syn;
static reissner_reference *ref;
static float *interleaved;
static double *data, *force, *force_file;
static SNDFILE *out_file;
static const char *out_path; /* removed again when a failure follows its creation */

static void cleanup(void)
{
    free(interleaved);
    free(data);
    free(force);
    free(force_file);
    interleaved = NULL, data = force = force_file = NULL;
    reissner_synth_free(syn);
    reissner_model_free(model);
    reissner_reference_free(ref);
    syn = NULL, model = NULL, ref = NULL;
}

static int fail(const char *msg)
{
    fprintf(stderr, "reissner-render: %s\n", msg);
    if (out_file) {
        sf_close(out_file);
        out_file = NULL;
        if (out_path) remove(out_path);
    }
    cleanup();
    return 2;
}

int main(int argc, char **argv)
{
    char err[REISSNER_ERRLEN];
    reissner_scene scene;
    reissner_scene_default(&scene);
    const char *outpath = NULL, *input = NULL, *format = "float";
    const char *scenefile = NULL, *preset = NULL;
    int normalize = 0, quiet = 0, format_given = 0, per_order = 0, keep_diverged = 0;
    int file_from_set = 0; /* excite.file given by --set (found from the current directory) */
    /* pass 1: where the scene starts (a file or a preset), so --set applies on top of it */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--preset") || !strcmp(a, "--set") || !strcmp(a, "-o") ||
                   !strcmp(a, "--input") || !strcmp(a, "--format")) {
            if (i + 1 >= argc) {
                snprintf(err, sizeof err, "option %s needs a value", a);
                return fail(err);
            }
            if (!strcmp(a, "--preset")) preset = argv[i + 1];
            i++;
        } else if (!strcmp(a, "--normalize") || !strcmp(a, "--quiet") ||
                   !strcmp(a, "--per-order") || !strcmp(a, "--keep-diverged")) {
        } else if (a[0] == '-' && a[1]) {
            snprintf(err, sizeof err, "unknown option '%s' (see --help)", a);
            return fail(err);
        } else if (scenefile) {
            snprintf(err, sizeof err, "more than one scene file: '%s' and '%s'", scenefile, a);
            return fail(err);
        } else {
            scenefile = a;
        }
    }
    if (scenefile && preset) return fail("give either a scene file or --preset, not both");
    if (preset && reissner_scene_preset(&scene, preset, err)) return fail(err);
    if (scenefile && reissner_scene_load_file(&scene, scenefile, err)) return fail(err);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--set")) {
            const char *kv = argv[++i];
            const char *eq = strchr(kv, '=');
            if (!eq || eq == kv) {
                snprintf(err, sizeof err, "--set '%s': expected section.key=value", kv);
                return fail(err);
            }
            char key[128];
            size_t kl = (size_t)(eq - kv);
            if (kl >= sizeof key) return fail("--set: key too long");
            memcpy(key, kv, kl);
            key[kl] = 0;
            if (!strcmp(key, "excite.file")) file_from_set = 1;
            if (reissner_scene_set(&scene, key, eq + 1, err)) {
                char msg[REISSNER_ERRLEN + 16];
                snprintf(msg, sizeof msg, "--set: %s", err);
                return fail(msg);
            }
        } else if (!strcmp(a, "-o")) outpath = argv[++i];
        else if (!strcmp(a, "--input")) input = argv[++i];
        else if (!strcmp(a, "--format")) format = argv[++i], format_given = 1;
        else if (!strcmp(a, "--preset")) i++;
        else if (!strcmp(a, "--normalize")) normalize = 1;
        else if (!strcmp(a, "--per-order")) per_order = 1;
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--keep-diverged")) keep_diverged = 1;
    }
    if (!outpath) return fail("no output file: give -o OUT.wav (see --help)");
    int subtype, major;
    if (rt_sound_format(outpath, "-o", format, format_given, &major, &subtype, err))
        return fail(err);

    /* the force signal: --input, or the scene's excite.file for kind = signal — a relative
     * excite.file from a scene file is found from that file's directory (from the current one
     * when --set gave it), and the messages name the key it came from */
    const char *input_key = "--input";
    static char input_path[4096];
    if (!input && scene.excite_kind == REISSNER_EXCITE_SIGNAL && scene.excite_file[0]) {
        input_key = "excite.file";
        input = scene.excite_file;
        const char *slash = scenefile ? strrchr(scenefile, '/') : NULL;
        if (scene.excite_file[0] != '/' && slash && !file_from_set) {
            snprintf(input_path, sizeof input_path, "%.*s/%s", (int)(slash - scenefile),
                     scenefile, scene.excite_file);
            input = input_path;
        }
    }
    if (!input && scene.excite_kind == REISSNER_EXCITE_SIGNAL)
        return fail("excite.kind = signal needs a force signal: give --input FILE or set "
                    "excite.file");
    long force_frames = 0;
    if (input) {
        if (rt_read_force(input, input_key, scene.sample_rate, &force_file, &force_frames, err))
            return fail(err);
        if (reissner_scene_set(&scene, "excite.kind", "signal", err)) return fail(err);
    }

    /* plan: the Volterra synth, or the exact reference solver (slow: its cost is printed) */
    double t0 = now();
    if (reissner_scene_validate(&scene, err)) return fail(err);
    if (scene.sample_rate != floor(scene.sample_rate)) {
        /* sound files store whole rates: a fractional one would be written as another */
        snprintf(err, sizeof err,
                 "synth.sample_rate = %.10g Hz is not a whole number of Hz (accepted by "
                 "reissner-render: an integer from 1000 to 1e6 Hz, the rate the file stores)",
                 scene.sample_rate);
        return fail(err);
    }
    const int use_ref = scene.engine == REISSNER_ENGINE_REFERENCE;
    if (use_ref) {
        /* it runs at the synth's internal rate and decimates by the synth's filter itself */
        if (reissner_reference_create(&scene, &ref, err)) return fail(err);
    } else {
        if (reissner_model_create(&scene, &model, err)) return fail(err);
        if (reissner_synth_create(model, &syn, err)) return fail(err);
    }
    double t_plan = now() - t0;
    const reissner_scene *sc = &scene;
    double fs = scene.sample_rate;
    size_t total = (size_t)llround(sc->duration * fs);
    const int nord = per_order ? sc->order : 1;
    if (per_order && use_ref) return fail("--per-order needs synth.engine = volterra");
    if (per_order && sc->n_outputs * nord > REISSNER_MAX_OUTPUTS)
        return fail("--per-order: too many channels (listen quantities x synth.order > 16)");
    int nch = sc->n_outputs * nord;
    /* open the output now: an unwritable path fails before the (possibly long) rendering */
    SF_INFO info;
    memset(&info, 0, sizeof info);
    info.samplerate = (int)llround(fs);
    info.channels = nch;
    info.format = major | subtype;
    if (!sf_format_check(&info)) {
        snprintf(err, sizeof err, "-o '%s': this container does not take --format %s", outpath,
                 format);
        return fail(err);
    }
    SNDFILE *out = out_file = sf_open(outpath, SFM_WRITE, &info);
    if (!out) {
        snprintf(err, sizeof err, "-o '%s': %s", outpath, sf_strerror(NULL));
        return fail(err);
    }
    out_path = outpath;
    {
        /* what each channel holds, for reissner-analyze's pictures: the WAV/FLAC/AIFF comment
         * "reissner channels: NAME [UNIT]; ..." (NAME[k] for order k with --per-order) */
        static char com[2048];
        rt_channel_comment(&scene, per_order, normalize, com, sizeof com);
        sf_set_string(out, SF_STR_COMMENT, com);
        sf_set_string(out, SF_STR_SOFTWARE, "libreissner reissner-render");
    }
    interleaved = malloc(total * (size_t)nch * sizeof(float) + 1);
    data = malloc(total * (size_t)nch * sizeof(double) + 1);
    if (!interleaved || !data) return fail("out of memory for the output");

    /* the whole force signal */
    force = calloc(total + 2, sizeof *force);
    if (!force) return fail("out of memory for the input");
    rt_force(sc, force_file, force_frames, total, force);
    double t1 = now(), c1 = cpu_now(), first_fault;
    int rc = rt_process(syn, ref, per_order, force, total, nch, data, &first_fault, !quiet,
                        "reissner-render");
    double t_run = now() - t1, c_run = cpu_now() - c1;
    if (syn) rt_warn_status(syn, sc, first_fault, "reissner-render");

    double peak[REISSNER_MAX_OUTPUTS] = {0}, gpeak = 0;
    for (size_t i = 0; i < total; i++)
        for (int o = 0; o < nch; o++) {
            double a = fabs(data[i * nch + o]);
            if (a > peak[o]) peak[o] = a;
            if (a > gpeak) gpeak = a;
        }
    double gain = 1.0;
    if (normalize && gpeak > 0) gain = pow(10.0, -1.0 / 20.0) / gpeak;
    size_t clipped = 0;
    for (size_t i = 0; i < total * (size_t)nch; i++) {
        double y = data[i] * gain;
        if (subtype != SF_FORMAT_FLOAT && fabs(y) > 1.0) clipped++;
        interleaved[i] = (float)y;
    }
    if (subtype != SF_FORMAT_FLOAT) sf_command(out, SFC_SET_CLIPPING, NULL, SF_TRUE);
    sf_writef_float(out, interleaved, (sf_count_t)total);
    sf_close(out);
    out_file = NULL;

    if (!quiet) {
        if (model) reissner_model_print_summary(model, stdout);
        if (ref) {
            const reissner_modal *mb = reissner_reference_modal(ref);
            reissner_reference_stats rs;
            reissner_reference_get_stats(ref, &rs);
            const int stiff = sc->ref_integrator == REISSNER_REF_STIFF;
            printf("engine: exact reference solver, %d modes (all dynamic), %d quadrature points, "
                   "%d internal steps per sample\n",
                   mb->n, reissner_reference_n_points(ref), reissner_reference_substeps(ref));
            if (stiff)
                printf("  integrator: stiff (3-node Radau IIA; %d modes above omega h = 2 by the "
                       "L-stable collocation); pointwise rule checked against its double: %.2g\n",
                       reissner_reference_stiff_modes(ref), reissner_reference_rule_error(ref));
            else
                printf("  integrator: collocation (2-node exponential Radau, every mode "
                       "resolved)\n");
            for (int f = 0; f < REISSNER_NFAM; f++)
                if (mb->set.kmax[f] >= 0)
                    printf("  %-8s k <= %d (first reached at order %d)\n",
                           reissner_family_name((reissner_family)f), mb->set.kmax[f],
                           mb->set.first_order[f]);
            printf("  fixed point: %.2f iterations per step, %lu steps refined, %lu steps "
                   "unconverged, %lu non-finite resets\n",
                   rs.steps ? (double)rs.iterations / rs.steps : 0.0, rs.refined, rs.failures,
                   rs.resets);
            if (rs.failures || rs.resets)
                printf("  NOT CONVERGED: %lu unconverged steps, %lu resets: this rendering is not "
                       "the exact solution (exit status 1)\n",
                       rs.failures, rs.resets);
            if (reissner_reference_internal_rate(ref) > sc->sample_rate)
                printf("latency: %d samples (run at %gx the output rate, decimated by the synth's "
                       "linear-phase filter)\n",
                       reissner_reference_latency(ref),
                       reissner_reference_internal_rate(ref) / sc->sample_rate);
        }
        printf("excite: %s %s %s at %.4g of the length, direction (%.3g, %.3g, %.3g), %s "
               "%g%s\n",
               sc->excite_kind == REISSNER_EXCITE_STRIKE ? "strike" : "signal",
               sc->load_frame == REISSNER_LOAD_DEAD ? "dead" : "follower",
               sc->load_type == REISSNER_LOAD_FORCE ? "force" : "torque", sc->excite_position,
               sc->excite_direction[0], sc->excite_direction[1], sc->excite_direction[2],
               sc->excite_kind == REISSNER_EXCITE_STRIKE ? "amplitude" : "gain",
               sc->excite_amplitude,
               sc->excite_kind != REISSNER_EXCITE_STRIKE ? ""
               : sc->load_type == REISSNER_LOAD_FORCE    ? " N"
                                                         : " N m");
        if (syn && reissner_synth_latency(syn)) {
            const int Mo = reissner_model_oversample(model),
                      Ds = reissner_model_source_interval(model, NULL),
                      chunk = Mo > 0 ? (Ds - 1 + Mo - 1) / Mo : 0;
            printf("latency: %d samples (the linear-phase decimator of the %dx oversampled "
                   "recursion%s",
                   reissner_synth_latency(syn), Mo, chunk > 0 ? "" : ")\n");
            if (chunk > 0)
                printf(", %d, and the source interval's chunk, %d)\n",
                       reissner_synth_latency(syn) - chunk, chunk);
        }
        for (int o = 0; o < nch; o++) {
            char name[64], full[80];
            reissner_output_name(&sc->outputs[o / nord], name, sizeof name);
            if (per_order) snprintf(full, sizeof full, "%s[%d]", name, o % nord + 1);
            else snprintf(full, sizeof full, "%s", name);
            printf("channel %d: %-14s peak %.6g (%.1f dB re 1)%s\n", o + 1, full, peak[o],
                   peak[o] > 0 ? 20 * log10(peak[o]) : -INFINITY,
                   normalize ? "" : " [SI units]");
        }
        if (syn) {
            reissner_synth_status ss;
            reissner_synth_get_status(syn, &ss);
            if (sc->series == REISSNER_SERIES_RENORMALISED)
                printf("convergence: renormalised series, largest frequency shift %.3g cents, %lu "
                       "clamps; remaining-error indicator rho_rn max %.3g (limit %g, "
                       REISSNER_RENORM_RHO_MEANING "); Kirchhoff-Carrier pitch-glide ratio max "
                       "%.3g (the truncated series' domain, not this one's)",
                       ss.renorm_cents_max, ss.renorm_clamps, ss.renorm_rho_max,
                       REISSNER_RENORM_RHO_LIMIT, ss.kc_ratio_max);
            else
                printf("convergence: Kirchhoff-Carrier pitch-glide ratio max %.3g (the series' "
                       "domain ends near 1)",
                       ss.kc_ratio_max);
            if (sc->order >= 3) printf("; rho31 = |u3|/|u1| max %.3g", ss.rho31_max);
            if (ss.spin_max > 0) printf("; rigid spin max %.3g rad", ss.spin_max);
            printf("\n");
            if (sc->order >= 3 && sc->series == REISSNER_SERIES_RENORMALISED &&
                ss.rho31_max > REISSNER_RHO31_RENORM_LIMIT)
                fprintf(stderr, "reissner-render: warning: rho31 reached %.3g (> %g): the "
                                "renormalised order 3's correction is no longer small and no "
                                "longer improves on its order 1 here (measured: reissner-bench "
                                "--domain); use synth.order = 1 or 2 (renormalised), lower "
                                "excite.amplitude or add loss\n",
                        ss.rho31_max, REISSNER_RHO31_RENORM_LIMIT);
            else if (sc->order >= 3 && sc->series != REISSNER_SERIES_RENORMALISED &&
                     ss.rho31_max > REISSNER_RHO31_LIMIT)
                fprintf(stderr, "reissner-render: warning: rho31 reached %.3g (> %g): order 3 no "
                                "longer improves on order 1 here (measured: reissner-bench "
                                "--domain); use synth.series = renormalised (the resonators "
                                "glide), lower excite.amplitude or add loss\n",
                        ss.rho31_max, REISSNER_RHO31_LIMIT);
            printf("faults: %lu\n", ss.faults);
        }
        if (normalize) printf("normalised: gain %.6g (peak -1 dBFS)\n", gain);
        if (clipped)
            printf("clipping: %zu samples beyond full scale (use --normalize or --format float)\n",
                   clipped);
        else
            printf("clipping: none\n");
        double dur = total / fs;
        printf("wrote %s: %zu frames, %d channels, %.0f Hz, %.3f s\n", outpath, total, nch, fs, dur);
        double rtf = t_run > 0 ? dur / t_run : INFINITY;
        if (rtf >= 1.0)
            printf("compute: plan %.3f s, render %.3f s (CPU %.3f s), real-time factor %.1fx "
                   "(%.1f ns per output sample)\n",
                   t_plan, t_run, c_run, rtf, 1e9 * t_run / (double)total);
        else
            printf("compute: plan %.3f s, render %.3f s (CPU %.3f s), %.4g s of compute per "
                   "second of sound (CPU %.4g s; %.4g ms per output sample)\n",
                   t_plan, t_run, c_run, t_run / dur, c_run / dur, 1e3 * t_run / (double)total);
    }
    if (ref) {
        reissner_reference_stats rs;
        reissner_reference_get_stats(ref, &rs);
        if (rs.failures || rs.resets) {
            fprintf(stderr,
                    "reissner-render: error: the reference solver left %lu steps unconverged and "
                    "reset %lu times: the output is not the exact solution\n",
                    rs.failures, rs.resets);
            rc = 1;
        }
    }
    /* A run far outside the domain its own indicator measures is an error, not a sound: at
     * order 3, rho31 = |u3|/|u1| above REISSNER_RHO31_DIVERGED (10; the domain ends near 1,
     * reissner-bench --domain) means the secular order-3 terms dominate and the outputs grow
     * without bound.  Exit status 3 (the file is written), unless --keep-diverged. */
    if (syn) {
        reissner_synth_status ss;
        reissner_synth_get_status(syn, &ss);
        if (reissner_model_scene(model)->order >= 3 && ss.rho31_max > REISSNER_RHO31_DIVERGED &&
            !keep_diverged) {
            const int rn = reissner_model_scene(model)->series == REISSNER_SERIES_RENORMALISED;
            fprintf(stderr,
                    "reissner-render: error: the series diverged: rho31 reached %.3g (> %g; its "
                    "domain ends near %g), so %s is not the string's motion: use %s, lower "
                    "excite.amplitude, add loss, or synth.engine = reference "
                    "(--keep-diverged keeps it with exit status 0)\n",
                    ss.rho31_max, REISSNER_RHO31_DIVERGED,
                    rn ? REISSNER_RHO31_RENORM_LIMIT : REISSNER_RHO31_LIMIT, outpath,
                    rn ? "synth.order = 1 or 2 (renormalised: the order-3 correction is what "
                         "diverged)"
                       : "synth.series = renormalised (the resonators glide)");
            if (rc == 0) rc = 3;
        }
    }
    cleanup();
    return rc;
}
