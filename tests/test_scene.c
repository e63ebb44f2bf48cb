/* Tests of the scene module: presets, the key setter, INI files (errors with file:line), the
 * loss-mode rules, the listen pairing, validation and the write/load roundtrip. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen, close, unlink */
#include <string.h>
#include <unistd.h>
#include "reissner/scene.h"
#include "testutil.h"

#define LN10 2.30258509299404568401799145468436421
#define PI 3.14159265358979323846264338327950288

static int n_presets(void)
{
    const char *const *p = reissner_preset_names();
    int n = 0;
    while (p[n]) n++;
    return n;
}

/* Field-for-field comparison (exact); returns 0 when equal, else names the first difference. */
static int scene_diff(const reissner_scene *a, const reissner_scene *b, char *why, size_t n)
{
    int i;
#define D(f)                                                                                     \
    if (a->f != b->f) {                                                                          \
        snprintf(why, n, #f ": %.17g != %.17g", (double)a->f, (double)b->f);                     \
        return 1;                                                                                \
    }
#define S(f)                                                                                     \
    if (strcmp(a->f, b->f)) {                                                                    \
        snprintf(why, n, #f ": '%.80s' != '%.80s'", a->f, b->f);                                 \
        return 1;                                                                                \
    }
    S(preset)
    D(beam.length) D(beam.radius) D(beam.area) D(beam.inertia) D(beam.polar) D(beam.density)
    D(beam.young) D(beam.shear) D(beam.poisson) D(beam.shear_coef) D(beam.tension)
    D(beam.yield) D(beam.sigma0) D(beam.sigma1) D(beam.twist)
    D(loss_mode) D(t60_low) D(f_low) D(t60_high) D(f_high)
    D(excite_kind) D(load_type) D(load_frame) D(excite_position) D(excite_direction[0])
    D(excite_direction[1]) D(excite_direction[2]) D(excite_amplitude) D(excite_duration)
    D(excite_width) D(excite_time) D(excite_hold) S(excite_file)
    D(n_outputs)
    for (i = 0; i < a->n_outputs && i < REISSNER_MAX_OUTPUTS; i++) {
        D(outputs[i].kind) D(outputs[i].index) D(outputs[i].deriv) D(outputs[i].position)
    }
    D(n_listen_positions)
    for (i = 0; i < a->n_listen_positions && i < REISSNER_MAX_OUTPUTS; i++) {
        D(listen_positions[i])
    }
    D(order) D(cutoff) D(modes) D(sample_rate) D(duration) D(oversample) D(synth_hold)
    D(engine) D(strategy) D(all_families)
    D(ref_order) D(ref_cap) D(ref_substeps)
#undef D
#undef S
    return 0;
}

#define ck_assert_scene_eq(a, b)                                                                 \
    do {                                                                                         \
        char why_[256];                                                                          \
        ck_assert_msg(!scene_diff((a), (b), why_, sizeof why_), "scenes differ: %s", why_);     \
    } while (0)

/* The scene as text (reissner_scene_write through a tmpfile). */
static char *scene_text(const reissner_scene *s)
{
    FILE *f = tmpfile();
    long n;
    char *buf;
    ck_assert_ptr_nonnull(f);
    reissner_scene_write(s, f);
    n = ftell(f);
    ck_assert_int_gt(n, 0);
    rewind(f);
    buf = malloc((size_t)n + 1);
    ck_assert_ptr_nonnull(buf);
    ck_assert_uint_eq(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static reissner_scene preset(const char *name)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    ck_assert_msg(reissner_scene_preset(&s, name, err) == REISSNER_OK, "%s", err);
    return s;
}

static reissner_scene load(const char *text)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    ck_assert_msg(reissner_scene_load_string(&s, text, "t.ini", err) == REISSNER_OK, "%s: %s",
                  text, err);
    return s;
}

/* ---- presets -------------------------------------------------------------------------------- */

START_TEST(test_presets_validate)
{
    const char *name = reissner_preset_names()[_i];
    reissner_scene s = preset(name), v;
    char err[REISSNER_ERRLEN];
    ck_assert_str_eq(s.preset, name);
    v = s;
    ck_assert_msg(reissner_scene_validate(&v, err) == REISSNER_OK, "%s: %s", name, err);
    /* presets are stored validated: validation changes nothing */
    ck_assert_scene_eq(&v, &s);
    /* common defaults */
    ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_T60);
    ck_assert_int_eq(s.excite_kind, REISSNER_EXCITE_STRIKE);
    ck_assert_int_eq(s.load_type, REISSNER_LOAD_FORCE);
    ck_assert_int_eq(s.load_frame, REISSNER_LOAD_DEAD);
    ck_assert(s.excite_direction[0] == 0 && s.excite_direction[1] == 1 &&
              s.excite_direction[2] == 0);
    ck_assert(s.excite_duration == 1e-3 && s.excite_width == 0 && s.excite_time == 0);
    ck_assert_int_eq(s.excite_hold, REISSNER_HOLD_ZOH);
    ck_assert_int_eq(s.n_outputs, 2);
    ck_assert_int_eq(s.outputs[0].kind, REISSNER_OUT_SUPPORT);
    ck_assert_int_eq(s.outputs[0].index, 1);
    ck_assert_int_eq(s.outputs[1].kind, REISSNER_OUT_SUPPORT);
    ck_assert_int_eq(s.outputs[1].index, 0);
    ck_assert(s.outputs[0].position == 0 && s.outputs[1].position == 0);
    ck_assert(s.order >= 1 && s.order <= 3);
    ck_assert(s.cutoff == 0 && s.modes == 0 && s.sample_rate == 48000 && s.duration == 3);
    ck_assert_int_eq(s.oversample, 0);
    ck_assert_int_eq(s.synth_hold, REISSNER_HOLD_CUBIC);
    ck_assert_int_eq(s.source_interval, 0);
    ck_assert_int_eq(s.engine, REISSNER_ENGINE_VOLTERRA);
    ck_assert_int_eq(s.strategy, REISSNER_STRATEGY_AUTO);
    ck_assert_int_eq(s.all_families, 0);
    ck_assert_int_eq(s.ref_order, 3);
    ck_assert_int_eq(s.ref_cap, 0);
    ck_assert_int_eq(s.ref_substeps, 0);
    ck_assert(s.beam.shear_coef == 1.0);
    ck_assert_int_eq(s.beam.twist, REISSNER_TWIST_FREE);
}
END_TEST

START_TEST(test_steel_e2_numbers)
{
    reissner_scene s = preset("steel-e2"), d;
    reissner_beam_params p;
    double s0, s1;
    reissner_scene_default(&d);
    ck_assert_scene_eq(&d, &s);
    ck_assert(s.beam.radius == 0.5e-3 && s.beam.density == 7850 && s.beam.young == 2e11);
    ck_assert(s.beam.shear == 8e10 && s.beam.tension == 70 && s.beam.length == 0.65);
    ck_assert(s.beam.yield == 2.0e9 && s.excite_amplitude == 0.3);
    ck_assert(s.excite_position == 1.0 / 7);
    ck_assert(s.beam.area == 0 && s.beam.inertia == 0 && s.beam.polar == 0);
    ck_assert(s.t60_low == 6 && s.f_low == 82 && s.t60_high == 1 && s.f_high == 2000);
    ck_assert_int_eq(reissner_loss_from_t60(6, 82, 1, 2000, &s0, &s1, NULL), REISSNER_OK);
    ck_assert(s.beam.sigma0 == s0 && s.beam.sigma1 == s1);
    /* the beam module's default string is this preset's string */
    reissner_beam_params_default(&p);
    ck_assert(p.length == s.beam.length && p.radius == s.beam.radius &&
              p.density == s.beam.density && p.young == s.beam.young &&
              p.shear == s.beam.shear && p.poisson == s.beam.poisson &&
              p.shear_coef == s.beam.shear_coef && p.tension == s.beam.tension &&
              p.yield == s.beam.yield && p.sigma0 == s.beam.sigma0 &&
              p.sigma1 == s.beam.sigma1 && p.twist == s.beam.twist);
}
END_TEST

/* The string presets are tuned: f1 = sqrt(N0 / (rho A)) / (2 l) near the named note. */
START_TEST(test_preset_tuning)
{
    static const struct {
        const char *name;
        double f;
    } t[] = {{"steel-e2", 82.41}, {"steel-e4", 329.63}, {"piano-c4", 261.63}, {"nylon-g3", 196.0}};
    size_t i;
    for (i = 0; i < sizeof t / sizeof t[0]; i++) {
        reissner_scene s = preset(t[i].name);
        double A = PI * s.beam.radius * s.beam.radius;
        double f = sqrt(s.beam.tension / (s.beam.density * A)) / (2 * s.beam.length);
        ck_assert_msg(fabs(f / t[i].f - 1) < 0.01, "%s: %g Hz vs %g Hz", t[i].name, f, t[i].f);
    }
    {
        /* nylon: G derived from poisson */
        reissner_scene s = preset("nylon-g3");
        reissner_beam b;
        ck_assert(s.beam.shear == 0 && s.beam.poisson == 0.4);
        ck_assert_int_eq(reissner_beam_init(&b, &s.beam, NULL), REISSNER_OK);
        ck_assert_rel(b.G, 4e9 / 2.8, 1e-15, 0);
    }
}
END_TEST

START_TEST(test_preset_then_key)
{
    reissner_scene s, e = preset("piano-c4");
    char err[REISSNER_ERRLEN];
    e.beam.tension = 600;
    s = load("preset = piano-c4\n[string]\ntension = 600\n");
    ck_assert_scene_eq(&s, &e);
    /* the same via [scene], on top of another preset */
    s = preset("rubber-bar");
    ck_assert_msg(reissner_scene_load_string(
                      &s, "; comment\n\n[scene]\npreset = piano-c4\n[string]\ntension = 600\n",
                      "t.ini", err) == REISSNER_OK,
                  "%s", err);
    ck_assert_scene_eq(&s, &e);
    /* no preset: the keys go on top of the scene given */
    s = preset("steel-e4");
    ck_assert_int_eq(reissner_scene_load_string(&s, "[synth]\nduration = 1.5\n", "t.ini", err),
                     REISSNER_OK);
    e = preset("steel-e4");
    e.duration = 1.5;
    ck_assert_scene_eq(&s, &e);
}
END_TEST

START_TEST(test_preset_unknown)
{
    reissner_scene s = preset("steel-e4"), before = s;
    char err[REISSNER_ERRLEN];
    const char *const *p;
    ck_assert_int_eq(reissner_scene_preset(&s, "banjo", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "banjo"));
    for (p = reissner_preset_names(); *p; p++) ck_assert_ptr_nonnull(strstr(err, *p));
    ck_assert_scene_eq(&s, &before);
}
END_TEST

/* ---- roundtrip -------------------------------------------------------------------------- */

START_TEST(test_roundtrip_presets)
{
    const char *name = reissner_preset_names()[_i];
    reissner_scene s = preset(name), t, u;
    char err[REISSNER_ERRLEN], *text = scene_text(&s), *text2;
    /* into the default scene and into another preset: the base does not matter */
    reissner_scene_default(&t);
    ck_assert_msg(reissner_scene_load_string(&t, text, "w.ini", err) == REISSNER_OK, "%s\n%s",
                  err, text);
    ck_assert_scene_eq(&t, &s);
    u = preset("rubber-bar");
    u.loss_mode = REISSNER_LOSS_SIGMA;
    ck_assert_msg(reissner_scene_load_string(&u, text, "w.ini", err) == REISSNER_OK, "%s", err);
    ck_assert_scene_eq(&u, &s);
    text2 = scene_text(&t);
    ck_assert_str_eq(text2, text);
    free(text);
    free(text2);
}
END_TEST

/* A scene that exercises everything: sigma mode, long lines, odd paths, every enum changed. */
static reissner_scene busy_scene(void)
{
    reissner_scene s = preset("nylon-g3");
    char err[REISSNER_ERRLEN], path[300];
    int i;
    static const char *const kv[][2] = {
        {"string.radius", "0"},           {"string.area", "1.234567890123e-6"},
        {"string.inertia", "1.1e-13"},    {"string.polar", "2.3e-13"},
        {"string.twist", "fixed"},        {"string.shear_coef", "0.9"},
        {"loss.sigma1", "3.3e-8"},        {"excite.kind", "signal"},
        {"excite.type", "torque"},        {"excite.frame", "follower"},
        {"excite.direction", "0.1, -0.2, 0.3"},
        {"excite.amplitude", "-2.5"},     {"excite.width", "0.05"},
        {"excite.time", "0.125"},         {"excite.hold", "foh"},
        {"synth.order", "2"},             {"synth.cutoff", "12345.678"},
        {"synth.modes", "40"},            {"synth.sample_rate", "44100"},
        {"synth.duration", "0.1"},        {"synth.oversample", "3"},
        {"synth.hold", "zoh"},            {"synth.engine", "reference"},
        {"synth.strategy", "quadrature"}, {"synth.families", "all"},
        {"reference.order", "5"},         {"reference.cap", "7"},
        {"reference.substeps", "9"},
    };
    for (i = 0; i < (int)(sizeof kv / sizeof kv[0]); i++)
        ck_assert_msg(reissner_scene_set(&s, kv[i][0], kv[i][1], err) == REISSNER_OK, "%s", err);
    /* 16 outputs with awkward positions: the listen lines are far longer than inih's 200 bytes */
    s.n_outputs = REISSNER_MAX_OUTPUTS;
    for (i = 0; i < REISSNER_MAX_OUTPUTS; i++) {
        s.outputs[i].kind = (reissner_out_kind)(i % 3);
        s.outputs[i].index = i % (i % 3 == 1 ? 3 : 6);
        s.outputs[i].deriv = i % 3 == 2 ? 0 : (i / 3) % 3;
        s.outputs[i].position = (i + 1) / 17.0 + 1e-17 * i;
    }
    /* a 250-byte path with spaces, a quote and a semicolon */
    memset(path, 'p', sizeof path);
    memcpy(path, " my \"dir\" ; x/", 14);
    path[250] = ' ';
    path[251] = '\0';
    ck_assert_msg(reissner_scene_set(&s, "excite.file", path, err) == REISSNER_OK, "%s", err);
    ck_assert_str_eq(s.excite_file, path);
    ck_assert_msg(reissner_scene_validate(&s, err) == REISSNER_OK, "%s", err);
    return s;
}

START_TEST(test_roundtrip_busy)
{
    reissner_scene s = busy_scene(), t;
    char err[REISSNER_ERRLEN], *text = scene_text(&s);
    ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_SIGMA);
    reissner_scene_default(&t);
    ck_assert_msg(reissner_scene_load_string(&t, text, "w.ini", err) == REISSNER_OK, "%s\n%s",
                  err, text);
    ck_assert_scene_eq(&t, &s);
    free(text);
}
END_TEST

START_TEST(test_load_file)
{
    char path[] = "/tmp/reissner-scene-XXXXXX", err[REISSNER_ERRLEN];
    int fd = mkstemp(path);
    FILE *f;
    reissner_scene s = busy_scene(), t;
    ck_assert_int_ge(fd, 0);
    f = fdopen(fd, "w");
    ck_assert_ptr_nonnull(f);
    reissner_scene_write(&s, f);
    fclose(f);
    reissner_scene_default(&t);
    ck_assert_msg(reissner_scene_load_file(&t, path, err) == REISSNER_OK, "%s", err);
    ck_assert_scene_eq(&t, &s);
    /* errors carry the path and the line */
    f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs("[string]\r\nlength = 0.6\r\n\r\ndensity = heavy\r\n", f);
    fclose(f);
    ck_assert_int_eq(reissner_scene_load_file(&t, path, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, path));
    ck_assert_ptr_nonnull(strstr(err, ":4:"));
    ck_assert_ptr_nonnull(strstr(err, "string.density"));
    unlink(path);
    ck_assert_int_eq(reissner_scene_load_file(&t, path, err), REISSNER_EIO);
    ck_assert_ptr_nonnull(strstr(err, path));
}
END_TEST

/* ---- bad inputs ----------------------------------------------------------------------------- */

typedef struct {
    const char *text;
    reissner_status st;
    int line;             /* expected "bad.ini:LINE:", 0 = none */
    int at_validate;      /* loads fine, validation fails */
    const char *names[4]; /* the message must contain each */
} bad_case;

static const bad_case bad[] = {
    {"[string]\nlength = 0.65\ntension 70\n", REISSNER_EPARSE, 3, 0, {"syntax", "tension 70"}},
    {"[string\nlength = 1\n", REISSNER_EPARSE, 1, 0, {"section"}},
    {"[string]\n= 5\n", REISSNER_EPARSE, 2, 0, {"key"}},
    {"[excite]\nfile = \"abc\n", REISSNER_EPARSE, 2, 0, {"quote"}},
    {"[string] x\n", REISSNER_EPARSE, 1, 0, {"[string]"}},
    {"; c\n[strng]\nlength = 0.65\n", REISSNER_EINVAL, 2, 0, {"[strng]", "did you mean [string]"}},
    {"[string]\ntensoin = 70\n", REISSNER_EINVAL, 2, 0, {"string.tensoin", "string.tension"}},
    {"[loss]\ntension = 70\n", REISSNER_EINVAL, 2, 0, {"loss.tension", "string.tension"}},
    {"tension = 70\n", REISSNER_EINVAL, 1, 0, {"tension", "string.tension"}},
    {"[scene]\nfoo = 1\n", REISSNER_EINVAL, 2, 0, {"scene.foo"}},
    {"[string]\ntension = abc\n", REISSNER_EINVAL, 2, 0, {"string.tension", "abc", "not a number"}},
    {"[string]\ntension = 70N\n", REISSNER_EINVAL, 2, 0, {"string.tension", "70N", "'N'"}},
    {"[string]\ntension = 70 # N\n", REISSNER_EINVAL, 2, 0, {"string.tension", "';'"}},
    {"[string]\ntension = nan\n", REISSNER_EINVAL, 2, 0, {"string.tension", "nan", "finite"}},
    {"[string]\ntension = inf\n", REISSNER_EINVAL, 2, 0, {"string.tension", "inf", "finite"}},
    {"[string]\ntension = -1e999\n", REISSNER_EINVAL, 2, 0, {"string.tension", "finite"}},
    {"[string]\ntension =\n", REISSNER_EINVAL, 2, 0, {"string.tension", "empty"}},
    {"[string]\nradius = -0.001\n", REISSNER_EINVAL, 2, 0, {"string.radius", "-0.001", "1e-06"}},
    {"[string]\nyield = -1\n", REISSNER_EINVAL, 2, 0, {"string.yield"}},
    {"[string]\npoisson = -1\n", REISSNER_EINVAL, 2, 0, {"string.poisson"}},
    {"[string]\ntension = 70\ntension = 71\n", REISSNER_EINVAL, 3, 0,
     {"string.tension", "twice", "line 2"}},
    {"[string]\ntwist = maybe\n", REISSNER_EINVAL, 2, 0,
     {"string.twist", "maybe", "fixed", "free"}},
    {"[excite]\nkind = hammer\n", REISSNER_EINVAL, 2, 0, {"excite.kind", "strike", "signal"}},
    {"[synth]\norder = 4\n", REISSNER_EINVAL, 2, 0, {"synth.order", "1 to 3"}},
    {"[synth]\norder = 2.5\n", REISSNER_EINVAL, 2, 0, {"synth.order", "integer"}},
    {"[synth]\nsample_rate = 0\n", REISSNER_EINVAL, 2, 0, {"synth.sample_rate", "1000"}},
    {"[synth]\nduration = 0\n", REISSNER_EINVAL, 2, 0, {"synth.duration"}},
    {"[synth]\ncutoff = 0.5\n", REISSNER_EINVAL, 2, 0, {"synth.cutoff"}},
    {"[synth]\nmodes = -1\n", REISSNER_EINVAL, 2, 0, {"synth.modes"}},
    {"[reference]\norder = 6\n", REISSNER_EINVAL, 2, 0, {"reference.order"}},
    {"[excite]\nposition = 1.5\n", REISSNER_EINVAL, 2, 0, {"excite.position", "1.5"}},
    {"[excite]\nposition = 0\n", REISSNER_EINVAL, 2, 0, {"excite.position"}},
    {"[excite]\nduration = 11\n", REISSNER_EINVAL, 2, 0, {"excite.duration"}},
    {"[excite]\namplitude = 2e6\n", REISSNER_EINVAL, 2, 0, {"excite.amplitude"}},
    {"[excite]\ndirection = 0 0 0\n", REISSNER_EINVAL, 2, 0, {"excite.direction", "zero"}},
    {"[excite]\ndirection = 1, 2\n", REISSNER_EINVAL, 2, 0, {"excite.direction", "2 items"}},
    {"[excite]\ndirection = 1 2 x\n", REISSNER_EINVAL, 2, 0, {"excite.direction", "'x'"}},
    {"[listen]\nposition = 1.5\n", REISSNER_EINVAL, 2, 0, {"listen.position", "1.5"}},
    {"[listen]\nquantity = b7\n", REISSNER_EINVAL, 2, 0, {"listen.quantity", "b7"}},
    {"[listen]\nquantity = a1, support.f9\n", REISSNER_EINVAL, 2, 0,
     {"listen.quantity", "support.f9"}},
    {"[listen]\nquantity = x1.jerk\n", REISSNER_EINVAL, 2, 0, {"listen.quantity", ".jerk"}},
    {"[listen]\nquantity = a1,,a2\n", REISSNER_EINVAL, 2, 0, {"listen.quantity", "empty"}},
    {"[listen]\nposition = 0.1, 0.2\nquantity = x1, x2, x3\n", REISSNER_EINVAL, 3, 0,
     {"listen.position", "listen.quantity", "2", "3"}},
    {"[loss]\nt60_low = 0.5\n", REISSNER_EINVAL, 2, 0, {"loss.t60_low", "negative"}},
    {"[loss]\nf_low = 100\nt60_low = 1000\n", REISSNER_EINVAL, 3, 0, {"loss.t60_low", "sigma0"}},
    {"[loss]\nf_high = 50\n", REISSNER_EINVAL, 2, 0, {"loss.f_high"}},
    {"preset = banjo\n", REISSNER_EINVAL, 1, 0, {"banjo", "steel-e2", "nylon-g3", "rubber-bar"}},
    {"[string]\ntension = 70\n[scene]\npreset = steel-e4\n", REISSNER_EINVAL, 4, 0,
     {"preset", "line 2", "string.tension"}},
    {"[string]\npreset = steel-e4\n", REISSNER_EINVAL, 2, 0, {"preset", "[scene]"}},
    {"preset = steel-e4\npreset = steel-e2\n", REISSNER_EINVAL, 2, 0, {"preset", "twice"}},
    {"\xEF\xBB\xBF[string]\nfoo = 1\n", REISSNER_EINVAL, 2, 0, {"string.foo"}},
    /* robustness (issue #9): garbage, units, long lines, repeated keys, types */
    {"\x01\x02\xff\xfe\x80garbage\x7f\n", REISSNER_EPARSE, 1, 0, {"syntax"}},
    {"[string]\n\x01\x02 = 3\n", REISSNER_EINVAL, 2, 0, {"not a key"}},
    {"[syn\x01th]\n", REISSNER_EINVAL, 1, 0, {"section"}},
    {"[string]\ntension = 70 N\n", REISSNER_EINVAL, 2, 0, {"string.tension", "' N'"}},
    {"[string]\nlength = 65cm\n", REISSNER_EINVAL, 2, 0, {"string.length", "'cm'"}},
    {"[string]\nlength = 0,65\n", REISSNER_EINVAL, 2, 0, {"string.length", "',65'"}},
    {"[synth]\nsample_rate = 48 kHz\n", REISSNER_EINVAL, 2, 0, {"synth.sample_rate", "kHz"}},
    {"[string]\ntension = 1e400\n", REISSNER_EINVAL, 2, 0, {"string.tension", "finite"}},
    {"[string]\ntension = '70'\n", REISSNER_EINVAL, 2, 0, {"string.tension", "not a number"}},
    {"[synth]\norder = one\n", REISSNER_EINVAL, 2, 0, {"synth.order", "one", "integer"}},
    {"[synth]\nmodes = 1e6\n", REISSNER_EINVAL, 2, 0, {"synth.modes", "100000"}},
    {"[string]\ntwist = 1\n", REISSNER_EINVAL, 2, 0, {"string.twist", "fixed"}},
    {"[excite]\ntime = -1\n", REISSNER_EINVAL, 2, 0, {"excite.time", "-1", "3600"}},
    {"[string]\ntension\n", REISSNER_EPARSE, 2, 0, {"syntax", "tension"}},
    {"[string]\ntension = 70\n\n[loss]\n[string]\ntension = 71\n", REISSNER_EINVAL, 6, 0,
     {"string.tension", "twice", "line 2"}},
    {"[listen]\nquantity = b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2 b2\n", REISSNER_EINVAL,
     2, 0, {"listen.quantity", "16"}},
    {"[string]\ntension = \"70\n", REISSNER_EPARSE, 2, 0, {"quote"}},
    {"[string]\ntension = \"70\" N\n", REISSNER_EPARSE, 2, 0, {"after the closing quote"}},
    {"[string]\ntension = \"\"\n", REISSNER_EINVAL, 2, 0, {"string.tension", "empty"}},
    /* cross-field: found by validation */
    {"[string]\ntension = 2000\n", REISSNER_EINVAL, 0, 1, {"string.tension", "yield"}},
    {"[string]\nradius = 0\n", REISSNER_EINVAL, 0, 1, {"string.area"}},
    {"[string]\narea = 1e-6\n", REISSNER_EINVAL, 0, 1, {"string.area", "string.radius"}},
    {"[excite]\nposition = 0.1\nwidth = 0.5\n", REISSNER_EINVAL, 0, 1,
     {"excite.width", "excite.position"}},
    {"[string]\ntwist = fixed\n[synth]\nstrategy = fft\n", REISSNER_EUNSUP, 0, 1,
     {"synth.strategy", "string.twist"}},
};
#define N_BAD ((int)(sizeof bad / sizeof bad[0]))

START_TEST(test_bad_inputs)
{
    const bad_case *b = &bad[_i];
    reissner_scene s, before;
    char err[REISSNER_ERRLEN], where[32];
    reissner_status st;
    int j;
    reissner_scene_default(&s);
    before = s;
    memset(err, 0, sizeof err);
    st = reissner_scene_load_string(&s, b->text, "bad.ini", err);
    if (b->at_validate) {
        ck_assert_msg(st == REISSNER_OK, "case %d: load failed: %s", _i, err);
        st = reissner_scene_validate(&s, err);
    } else {
        ck_assert_scene_eq(&s, &before); /* a failed load changes nothing */
    }
    ck_assert_msg(st == b->st, "case %d (%s): status %d, expected %d: %s", _i, b->text, st, b->st,
                  err);
    if (b->line) {
        snprintf(where, sizeof where, "bad.ini:%d: ", b->line);
        ck_assert_msg(!strncmp(err, where, strlen(where)), "case %d: '%s' does not start with '%s'",
                      _i, err, where);
    }
    for (j = 0; j < 4 && b->names[j]; j++)
        ck_assert_msg(strstr(err, b->names[j]) != NULL, "case %d: '%s' does not name '%s'", _i,
                      err, b->names[j]);
}
END_TEST

START_TEST(test_long_line)
{
    size_t n = 5000;
    char *t = malloc(n + 64), err[REISSNER_ERRLEN];
    reissner_scene s;
    ck_assert_ptr_nonnull(t);
    strcpy(t, "[excite]\n\nfile = ");
    memset(t + strlen(t), 'a', n);
    strcpy(t + 17 + n, "\n");
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_load_string(&s, t, "long.ini", err), REISSNER_EPARSE);
    ck_assert_ptr_nonnull(strstr(err, "long.ini:3:"));
    /* 300 bytes fits our reader but not inih's buffer, and is too long for the field */
    strcpy(t, "[excite]\nfile = ");
    memset(t + 16, 'a', 300);
    strcpy(t + 316, "\n");
    ck_assert_int_eq(reissner_scene_load_string(&s, t, "long.ini", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "long.ini:2: excite.file"));
    /* a 9000-byte section name, key and number: one clear error each, naming the line */
    static const char *const heads[] = {"[", "[string]\n", "[string]\ntension = "};
    for (int h = 0; h < 3; h++) {
        char *u = malloc(9100);
        ck_assert_ptr_nonnull(u);
        size_t l = strlen(heads[h]);
        memcpy(u, heads[h], l);
        memset(u + l, h == 2 ? '7' : 'k', 9000);
        strcpy(u + l + 9000, h == 0 ? "]\n" : h == 1 ? " = 1\n" : "\n");
        ck_assert_int_eq(reissner_scene_load_string(&s, u, "long.ini", err), REISSNER_EPARSE);
        ck_assert_msg(strstr(err, h ? "long.ini:2:" : "long.ini:1:") && strstr(err, "4096"),
                      "%s", err);
        free(u);
    }
    /* 100000 comment lines, then an error: the line number is right */
    {
        char *u = malloc(2000000);
        ck_assert_ptr_nonnull(u);
        size_t p = 0;
        for (int i = 0; i < 100000; i++) p += (size_t)sprintf(u + p, "; comment %d\n", i);
        strcpy(u + p, "[string]\ntension = x\n");
        ck_assert_int_eq(reissner_scene_load_string(&s, u, "many.ini", err), REISSNER_EINVAL);
        ck_assert_msg(strstr(err, "many.ini:100002: string.tension"), "%s", err);
        free(u);
    }
    /* quoted numbers (the outer quotes of any value are removed), and one-line messages */
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_load_string(&s, "[string]\ntension = \"71\" ; N\n", "q.ini",
                                                err), REISSNER_OK);
    ck_assert_double_eq(s.beam.tension, 71);
    ck_assert_int_eq(reissner_scene_set(&s, "string.tension", "7\n7\t", err), REISSNER_EINVAL);
    ck_assert_msg(!strchr(err, '\n') && !strchr(err, '\t'), "%s", err);
    free(t);
}
END_TEST

START_TEST(test_indented_and_comments)
{
    /* indented keys are keys, not inih continuations; comments and case are tolerated */
    reissner_scene s = load("; scene\n# scene\n  [ String ]  ; the string\n  length = 0.6\n"
                            "\tTension: 65   ; N\n  twist = FIXED\n[synth]\n  order = 3.0\n"
                            "  modes = 1e3\n");
    ck_assert(s.beam.length == 0.6 && s.beam.tension == 65);
    ck_assert_int_eq(s.beam.twist, REISSNER_TWIST_FIXED);
    ck_assert_int_eq(s.order, 3);
    ck_assert_int_eq(s.modes, 1000);
}
END_TEST

START_TEST(test_set)
{
    reissner_scene s, before;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    before = s;
    ck_assert_int_eq(reissner_scene_set(&s, "string.tension", "70N", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "string.tension"));
    ck_assert_int_eq(reissner_scene_set(&s, "strng.tension", "70", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "strng"));
    ck_assert_ptr_nonnull(strstr(err, "[string]"));
    ck_assert_int_eq(reissner_scene_set(&s, "tension", "70", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "string.tension"));
    ck_assert_int_eq(reissner_scene_set(&s, "string.tensoin", "70", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "string.tension"));
    ck_assert_int_eq(reissner_scene_set(&s, "listen.quantity", "a1 b9", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "b9"));
    ck_assert_int_eq(reissner_scene_set(&s, "scene.preset", "banjo", err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "piano-c4"));
    ck_assert_scene_eq(&s, &before);

    ck_assert_int_eq(reissner_scene_set(&s, "string.tension", "65.5", err), REISSNER_OK);
    ck_assert(s.beam.tension == 65.5);
    ck_assert_int_eq(reissner_scene_set(&s, "preset", "steel-e4", err), REISSNER_OK);
    before = preset("steel-e4");
    ck_assert_scene_eq(&s, &before);
    ck_assert_int_eq(reissner_scene_set(&s, "scene.preset", "piano-c4", err), REISSNER_OK);
    ck_assert(s.beam.tension == 650);
    /* cross-field errors wait for validation */
    ck_assert_int_eq(reissner_scene_set(&s, "string.tension", "5000", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "string.tension"));
}
END_TEST

/* ---- loss modes ----------------------------------------------------------------------------- */

static double sigma_at(const reissner_scene *s, double f)
{
    double w = 2 * PI * f;
    return s->beam.sigma0 + s->beam.sigma1 * w * w;
}

START_TEST(test_loss_modes)
{
    reissner_scene s, t;
    char err[REISSNER_ERRLEN];
    double s0, s1;
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_loss_from_t60(6, 82, 1, 2000, &s0, &s1, NULL), REISSNER_OK);

    /* a sigma key switches to sigma mode; the other sigma keeps its value */
    ck_assert_int_eq(reissner_scene_set(&s, "loss.sigma1", "1e-7", err), REISSNER_OK);
    ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_SIGMA);
    ck_assert(s.beam.sigma0 == s0 && s.beam.sigma1 == 1e-7);
    t = s;
    ck_assert_int_eq(reissner_scene_validate(&t, err), REISSNER_OK);
    ck_assert(t.beam.sigma0 == s0 && t.beam.sigma1 == 1e-7); /* not re-derived from T60 */

    /* back to T60 mode with one key: the other T60 keeps the loss at its frequency */
    {
        double keep = sigma_at(&s, 82);
        ck_assert_int_eq(reissner_scene_set(&s, "loss.t60_high", "0.8", err), REISSNER_OK);
        ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_T60);
        ck_assert_rel(3 * LN10 / s.t60_low, keep, 1e-12, 0);
        ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
        ck_assert_rel(sigma_at(&s, 82), keep, 1e-12, 0);
        ck_assert_rel(sigma_at(&s, 2000), 3 * LN10 / 0.8, 1e-12, 0);
    }

    /* a frequency key also switches; the T60s at the (new) frequencies keep their values */
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_set(&s, "loss.sigma0", "0.5", err), REISSNER_OK);
    ck_assert(s.beam.sigma1 == s1 && s.beam.sigma0 == 0.5);
    {
        double at100 = sigma_at(&s, 100), at2k = sigma_at(&s, 2000);
        ck_assert_int_eq(reissner_scene_set(&s, "loss.f_low", "100", err), REISSNER_OK);
        ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_T60);
        ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
        ck_assert_rel(sigma_at(&s, 100), at100, 1e-12, 0);
        ck_assert_rel(sigma_at(&s, 2000), at2k, 1e-12, 0);
    }

    /* T60 mode: validation derives sigma from the pair, whatever the fields held */
    reissner_scene_default(&s);
    s.beam.sigma0 = 123;
    s.beam.sigma1 = 0.5;
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert(s.beam.sigma0 == s0 && s.beam.sigma1 == s1);

    /* files: the same rules, and sigma mode survives a roundtrip */
    s = load("[loss]\nsigma0 = 0.25\nsigma1 = 2e-8\n");
    ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_SIGMA);
    ck_assert(s.beam.sigma0 == 0.25 && s.beam.sigma1 == 2e-8);
    {
        char *text = scene_text(&s);
        t = load(text);
        ck_assert_scene_eq(&t, &s);
        free(text);
    }
    reissner_scene_default(&t);
    t.beam.sigma0 = 0.25; /* the loss curve after sigma0 = 0.25 */
    s = load("[loss]\nsigma0 = 0.25\nt60_low = 5\n");
    ck_assert_int_eq(s.loss_mode, REISSNER_LOSS_T60);
    ck_assert(s.t60_low == 5);
    ck_assert_rel(sigma_at(&s, 2000), sigma_at(&t, 2000), 1e-12, 0); /* kept at f_high */
    ck_assert_rel(sigma_at(&s, 82), 3 * LN10 / 5, 1e-12, 0);

    /* a T60 pair that needs a negative sigma, through set: validation names it */
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_set(&s, "loss.t60_high", "10", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "loss.t60_high"));
    /* in sigma mode the (inactive) pair is not checked */
    ck_assert_int_eq(reissner_scene_set(&s, "loss.sigma0", "1", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
}
END_TEST

/* ---- listen ------------------------------------------------------------------------------- */

START_TEST(test_listen_pairing)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    /* a single position applies to every quantity, in either order */
    s = load("[listen]\nposition = 0.3\nquantity = a2, b2.vel, x3.acc\n");
    ck_assert_int_eq(s.n_outputs, 3);
    ck_assert_int_eq(s.n_listen_positions, 0);
    ck_assert(s.outputs[0].position == 0.3 && s.outputs[2].position == 0.3);
    ck_assert_int_eq(s.outputs[1].kind, REISSNER_OUT_U);
    ck_assert_int_eq(s.outputs[1].index, 4);
    ck_assert_int_eq(s.outputs[1].deriv, 1);
    ck_assert_int_eq(s.outputs[2].kind, REISSNER_OUT_X);
    ck_assert_int_eq(s.outputs[2].index, 2);
    ck_assert_int_eq(s.outputs[2].deriv, 2);
    s = load("[listen]\nquantity = a2 b2 support.m3\nposition = 0.25\n");
    ck_assert(s.outputs[0].position == 0.25 && s.outputs[2].position == 0.25);
    ck_assert_int_eq(s.outputs[2].kind, REISSNER_OUT_SUPPORT);
    ck_assert_int_eq(s.outputs[2].index, 5);
    /* one to one */
    s = load("[listen]\nposition = 0.1, 0.2 ,0.3\nquantity = x1, x2, support.f1\n");
    ck_assert(s.outputs[0].position == 0.1 && s.outputs[1].position == 0.2 &&
              s.outputs[2].position == 0.3);
    s = load("[listen]\nquantity = x1, x2\n[synth]\norder = 1\n[listen]\nposition = 0.4 0.6\n");
    ck_assert(s.outputs[0].position == 0.4 && s.outputs[1].position == 0.6);
    /* the same count as the preset: positions kept */
    s = load("[listen]\nquantity = a2, a3\n");
    ck_assert(s.outputs[0].position == 0 && s.outputs[1].position == 0);

    /* through set: one key alone works when the result is unambiguous — every current position
     * equal (the preset's two support forces at 0), or only support forces (the README's
     * `--set listen.quantity=support.f1`) */
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_set(&s, "listen.quantity", "support.f1", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert_int_eq(s.n_outputs, 1);
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_set(&s, "listen.quantity", "x1 x2 x3", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert(s.outputs[2].position == 0);
    tu_set(&s, "listen.position", "0.2, 0.4, 0.6");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK); /* paired */
    tu_set(&s, "listen.quantity", "support.f1 support.f2");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert(s.outputs[0].position == 0.2 && s.outputs[1].position == 0.2);
    /* ambiguous (different positions, a quantity that reads them): pending until both are
     * given, the mismatch found by validation, the message names the values to give */
    reissner_scene_default(&s);
    tu_set(&s, "listen.quantity", "x1 x2");
    tu_set(&s, "listen.position", "0.1 0.3");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK); /* paired */
    ck_assert_int_eq(reissner_scene_set(&s, "listen.quantity", "x1 x2 x3", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "listen.position"));
    ck_assert_ptr_nonnull(strstr(err, "(0.1, 0.3)"));
    ck_assert_ptr_nonnull(strstr(err, "1 or 3 values"));
    ck_assert_int_eq(reissner_scene_set(&s, "listen.position", "0.2, 0.4, 0.6", err),
                     REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert_int_eq(s.n_listen_positions, 0);
    ck_assert(s.outputs[2].position == 0.6);
    ck_assert_int_eq(reissner_scene_set(&s, "listen.position", "0.5", err), REISSNER_OK);
    ck_assert(s.outputs[0].position == 0.5 && s.outputs[2].position == 0.5);
    ck_assert_int_eq(reissner_scene_set(&s, "listen.quantity", "b1 b2 b3 a1", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert_int_eq(s.n_outputs, 4);
    ck_assert(s.outputs[3].position == 0.5);
    /* too many */
    ck_assert_int_eq(reissner_scene_set(&s, "listen.quantity",
                                        "a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1", err),
                     REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "16"));
}
END_TEST

START_TEST(test_output_names)
{
    static const char *const good[] = {
        "a1",     "a2",         "a3",         "b1",         "b2",         "b3",
        "x1",     "x2",         "x3",         "a1.vel",     "b3.acc",     "x2.vel",
        "x3.acc", "support.f1", "support.f2", "support.f3", "support.m1", "support.m2",
        "support.m3"};
    static const char *const badn[] = {"b7",       "a0",         "x4",          "c1",
                                       "x1.jerk",  "x1.",        "a1vel",       "support.f9",
                                       "support.", "support.f1.vel", "support.q1", "",
                                       "a12"};
    size_t i;
    char buf[32], err[REISSNER_ERRLEN];
    for (i = 0; i < sizeof good / sizeof good[0]; i++) {
        reissner_output o, p;
        o.position = 0.7;
        p.position = 0;
        ck_assert_msg(reissner_output_parse(good[i], &o, err) == REISSNER_OK, "%s", err);
        ck_assert(o.position == 0.7);
        reissner_output_name(&o, buf, sizeof buf);
        ck_assert_str_eq(buf, good[i]);
        ck_assert_int_eq(reissner_output_parse(buf, &p, NULL), REISSNER_OK);
        ck_assert(p.kind == o.kind && p.index == o.index && p.deriv == o.deriv);
    }
    for (i = 0; i < sizeof badn / sizeof badn[0]; i++) {
        reissner_output o;
        err[0] = '\0';
        ck_assert_msg(reissner_output_parse(badn[i], &o, err) == REISSNER_EINVAL, "%s", badn[i]);
        ck_assert_msg(strstr(err, badn[i]) != NULL, "'%s' does not name '%s'", err, badn[i]);
    }
}
END_TEST

/* ---- validation of scenes filled in by hand ----------------------------------------------- */

START_TEST(test_validate_fields)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
#define BAD(stmt, key)                                                                           \
    do {                                                                                         \
        reissner_scene_default(&s);                                                              \
        stmt;                                                                                    \
        ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);                     \
        ck_assert_msg(strstr(err, key) != NULL, "'%s' does not name %s", err, key);              \
    } while (0)
    BAD(s.order = 7, "synth.order");
    BAD(s.beam.length = NAN, "string.length");
    BAD(s.n_outputs = 0, "listen.quantity");
    BAD(s.outputs[1].index = 9, "listen.quantity");
    BAD(s.outputs[0].position = -0.5, "listen.position");
    BAD(s.excite_kind = (reissner_excite_kind)5, "excite.kind");
    BAD(s.excite_direction[1] = 0, "excite.direction");
    BAD(s.excite_width = 1.0, "excite.width");
    BAD(s.sample_rate = 1e7, "synth.sample_rate");
    BAD(s.ref_substeps = 1001, "reference.substeps");
    BAD(s.t60_low = -1, "loss.t60_low");
#undef BAD
    /* the direction is normalised, and validating twice changes nothing more */
    reissner_scene_default(&s);
    ck_assert_int_eq(reissner_scene_set(&s, "excite.direction", "1, 1, 0", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
    ck_assert_close(s.excite_direction[0], sqrt(0.5), 1e-15);
    ck_assert_close(s.excite_direction[1], sqrt(0.5), 1e-15);
    ck_assert(s.excite_direction[2] == 0);
    {
        reissner_scene t = s;
        ck_assert_int_eq(reissner_scene_validate(&t, err), REISSNER_OK);
        ck_assert_scene_eq(&t, &s);
    }
    /* a failed validation changes nothing */
    reissner_scene_default(&s);
    s.excite_direction[0] = 3;
    s.beam.tension = 1e6;
    {
        reissner_scene t = s;
        ck_assert_int_eq(reissner_scene_validate(&t, err), REISSNER_EINVAL);
        ck_assert_scene_eq(&t, &s);
    }
}
END_TEST

/* A thinner section makes the preset's tension too high: the error names every key of the
 * conflict (the one just set among them) and what each accepts (issue: it blamed only the
 * tension).  The accepted radius is checked: at it, the scene validates. */
START_TEST(test_conflict_names_keys)
{
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    tu_set(&s, "string.radius", "1e-5");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "string.tension = 70 N"));
    ck_assert_ptr_nonnull(strstr(err, "string.radius = 1e-05 m"));
    ck_assert_ptr_nonnull(strstr(err, "string.yield"));
    const char *r = strstr(err, "string.radius >= ");
    ck_assert_ptr_nonnull(r);
    double rmin = 0;
    ck_assert_int_eq(sscanf(r, "string.radius >= %lf", &rmin), 1);
    char v[32];
    snprintf(v, sizeof v, "%.17g", rmin * 1.001);
    tu_set(&s, "string.radius", v);
    ck_assert_msg(reissner_scene_validate(&s, err) == REISSNER_OK, "%s", err);
    reissner_scene_default(&s);
    tu_set(&s, "string.young", "1e5");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "string.young = 100000 Pa"));
    ck_assert_ptr_nonnull(strstr(err, "string.young >= "));
    /* a fractional sample rate is refused, not written as another (issue 17 item 8) */
    reissner_scene_default(&s);
    tu_set(&s, "synth.sample_rate", "44100.5");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "synth.sample_rate = 44100.5 Hz"));
    tu_set(&s, "synth.sample_rate", "44100");
    ck_assert_int_eq(reissner_scene_validate(&s, err), REISSNER_OK);
}
END_TEST

Suite *scene_suite(void)
{
    Suite *s = suite_create("scene");
    TCase *tc = tcase_create("presets");
    tcase_add_loop_test(tc, test_presets_validate, 0, n_presets());
    tcase_add_test(tc, test_steel_e2_numbers);
    tcase_add_test(tc, test_preset_tuning);
    tcase_add_test(tc, test_preset_then_key);
    tcase_add_test(tc, test_preset_unknown);
    suite_add_tcase(s, tc);

    tc = tcase_create("roundtrip");
    tcase_add_loop_test(tc, test_roundtrip_presets, 0, n_presets());
    tcase_add_test(tc, test_roundtrip_busy);
    tcase_add_test(tc, test_load_file);
    suite_add_tcase(s, tc);

    tc = tcase_create("errors");
    tcase_add_loop_test(tc, test_bad_inputs, 0, N_BAD);
    tcase_add_test(tc, test_long_line);
    tcase_add_test(tc, test_indented_and_comments);
    tcase_add_test(tc, test_set);
    tcase_add_test(tc, test_validate_fields);
    suite_add_tcase(s, tc);

    tc = tcase_create("keys");
    tcase_add_test(tc, test_loss_modes);
    tcase_add_test(tc, test_listen_pairing);
    tcase_add_test(tc, test_conflict_names_keys);
    tcase_add_test(tc, test_output_names);
    suite_add_tcase(s, tc);
    return s;
}
