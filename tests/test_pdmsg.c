/* Tests of the Pd external's message parsing without Pd (pd_external/reissner_msg.c, compiled
 * into this test): the actions of good messages, the errors of bad ones (naming the parameter,
 * the value and what is accepted), all-or-nothing application to a scene, the light keys, the
 * float formatting, the tokenizer, and a deterministic random-message loop (fuzz/fuzz_pdmsg.c is
 * the libFuzzer version). */
#include <string.h>
#include "testutil.h"
#include "../pd_external/reissner_msg.c"

/* Print measured values (REISSNER_VERBOSE=1). */
static int verbose_(void)
{
    const char *v = getenv("REISSNER_VERBOSE");
    return v && *v && *v != '0';
}
#define REPORT(...) \
    do { \
        if (verbose_()) fprintf(stderr, __VA_ARGS__); \
    } while (0)

static rmsg_atom F(double f) { rmsg_atom a = {1, f, NULL}; return a; }
static rmsg_atom S(const char *s) { rmsg_atom a = {0, 0.0, s}; return a; }

static reissner_status parse(const char *sel, int argc, const rmsg_atom *argv, rmsg_action *a,
                             char *err)
{
    err[0] = 0;
    return rmsg_parse(sel, argc, argv, a, err);
}

START_TEST(pdmsg_good)
{
    char err[REISSNER_ERRLEN];
    rmsg_action a;
    rmsg_atom v[4];

    ck_assert(parse("strike", 0, NULL, &a, err) == REISSNER_OK);
    ck_assert(a.kind == RMSG_STRIKE && !a.has_amp && !a.has_dur);
    v[0] = F(0.5), v[1] = F(0.002);
    ck_assert(parse("strike", 2, v, &a, err) == REISSNER_OK);
    ck_assert(a.has_amp && a.has_dur && a.amp == 0.5 && a.dur == 0.002);

    v[0] = S("string.tension"), v[1] = F(72);
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(a.kind == RMSG_SET && a.npairs == 1);
    ck_assert_str_eq(a.key[0], "string.tension");
    ck_assert_str_eq(a.value[0], "72");

    v[0] = S("excite.direction"), v[1] = F(0), v[2] = F(1), v[3] = F(0.2f);
    ck_assert(parse("set", 4, v, &a, err) == REISSNER_OK);
    ck_assert_str_eq(a.value[0], "0 1 0.2"); /* 0.2f printed as the float it is */

    v[0] = F(2);
    ck_assert(parse("order", 1, v, &a, err) == REISSNER_OK);
    ck_assert_str_eq(a.key[0], "synth.order");
    ck_assert_str_eq(a.value[0], "2");
    v[0] = F(12000);
    ck_assert(parse("cutoff", 1, v, &a, err) == REISSNER_OK);
    ck_assert_str_eq(a.key[0], "synth.cutoff");
    v[0] = F(0.25);
    ck_assert(parse("excite", 1, v, &a, err) == REISSNER_OK);
    ck_assert_str_eq(a.key[0], "excite.position");
    ck_assert_str_eq(a.value[0], "0.25");

    v[0] = F(0.3f), v[1] = S("b2"), v[2] = S("x3.vel");
    ck_assert(parse("listen", 3, v, &a, err) == REISSNER_OK);
    ck_assert_int_eq(a.npairs, 2);
    ck_assert_str_eq(a.key[0], "listen.quantity");
    ck_assert_str_eq(a.value[0], "b2 x3.vel");
    ck_assert_str_eq(a.key[1], "listen.position");
    ck_assert_str_eq(a.value[1], "0.3");
    ck_assert(parse("listen", 1, v, &a, err) == REISSNER_OK);
    ck_assert_int_eq(a.npairs, 1);

    v[0] = S("piano-c4");
    ck_assert(parse("preset", 1, v, &a, err) == REISSNER_OK);
    ck_assert(a.kind == RMSG_PRESET);
    ck_assert(parse("reset", 0, NULL, &a, err) == REISSNER_OK && a.kind == RMSG_RESET);
    ck_assert(parse("info", 0, NULL, &a, err) == REISSNER_OK && a.kind == RMSG_INFO);
}
END_TEST

START_TEST(pdmsg_bad)
{
    struct {
        const char *sel;
        int argc;
        rmsg_atom argv[3];
        const char *msg;
    } c[] = {
        {"strike", 1, {S("abc")}, "strike: amplitude 'abc' is not a number (accepted: -1e+06"},
        {"strike", 1, {F(2e6)}, "strike: amplitude 2e+06 is out of range (accepted: -1e+06"},
        {"strike", 2, {F(1), F(0)}, "strike: duration 0 s is out of range (accepted: (0, 10] s)"},
        {"strike", 2, {F(1), F(NAN)}, "strike: duration nan s is out of range"},
        {"strike", 3, {F(1), F(1), F(1)}, "strike: 3 arguments (accepted: strike [amplitude"},
        {"set", 0, {F(0)}, "set: no key and no value (accepted: set section.key value..."},
        {"set", 1, {S("string.tension")}, "set: no value (accepted"},
        {"set", 2, {F(1), F(2)}, "set: the key '1' is a number (accepted: a symbol section.key"},
        {"order", 0, {F(0)}, "order: the Volterra order needs one number, got nothing "
                             "(accepted: integer 1 to 3)"},
        {"order", 1, {S("two")}, "order: the Volterra order 'two' needs one number, got a symbol"},
        {"cutoff", 2, {F(1), F(2)}, "cutoff: the cutoff '1' needs one number, got more than one"},
        {"excite", 1, {S("left")}, "excite: the position 'left' needs one number, got a symbol "
                                   "(accepted: a fraction of the length in (0, 1))"},
        {"listen", 0, {F(0)}, "listen: position missing (accepted: listen X [quantity ...]"},
        {"listen", 1, {S("b2")}, "listen: position 'b2' is not a number"},
        {"listen", 2, {F(0.5), F(3)}, "listen: quantity 1 '3' is a number (accepted: a1 a2 a3"},
        {"preset", 1, {S("banjo")}, "preset: preset = 'banjo' is not a known preset (accepted: "
                                    "steel-e2"},
        {"preset", 1, {F(3)}, "preset: '3' is a number (accepted: one preset name"},
        {"preset", 0, {F(0)}, "preset: no name (accepted"},
        {"reset", 1, {F(1)}, "reset: takes no arguments, got 1"},
        {"bang!", 0, {F(0)}, "unknown message 'bang!' (accepted: strike set preset order cutoff "
                             "excite listen reset info)"},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char err[REISSNER_ERRLEN];
        rmsg_action a;
        ck_assert_msg(parse(c[i].sel, c[i].argc, c[i].argv, &a, err) == REISSNER_EINVAL,
                      "case %zu (%s) accepted", i, c[i].sel);
        ck_assert_msg(strstr(err, c[i].msg) != NULL, "case %zu: got '%s', expected '%s'", i, err,
                      c[i].msg);
    }
}
END_TEST

START_TEST(pdmsg_apply)
{
    char err[REISSNER_ERRLEN];
    rmsg_action a;
    rmsg_atom v[4];
    reissner_scene sc, before;
    reissner_scene_default(&sc);
    int replan = -1;

    v[0] = S("string.tension"), v[1] = F(72);
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_OK);
    ck_assert(sc.beam.tension == 72 && replan == 1);

    v[0] = S("Excite.Amplitude"), v[1] = F(0.5);
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_OK);
    ck_assert(sc.excite_amplitude == 0.5 && replan == 0); /* light: no new plan */
    ck_assert(rmsg_key_is_light("excite.duration") && rmsg_key_is_light("synth.duration"));
    ck_assert(!rmsg_key_is_light("excite.position") && !rmsg_key_is_light("loss.t60_low"));

    /* listen with 3 quantities from 2: positions paired by the single value */
    v[0] = F(0.3f), v[1] = S("b2"), v[2] = S("b2.vel"), v[3] = S("support.f2");
    ck_assert(parse("listen", 4, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_OK);
    ck_assert(reissner_scene_validate(&sc, err) == REISSNER_OK);
    ck_assert_int_eq(sc.n_outputs, 3);
    ck_assert(fabs(sc.outputs[1].position - 0.3) < 1e-7);

    /* all or nothing: the second key of a listen fails, the scene is unchanged */
    before = sc;
    v[0] = F(1.5f), v[1] = S("b3");
    ck_assert(parse("listen", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_EINVAL);
    ck_assert_msg(strstr(err, "listen.position: item 1 = 1.5 is out of range"), "%s", err);
    ck_assert(memcmp(&before, &sc, sizeof sc) == 0);

    /* refused in Pd */
    v[0] = S("synth.sample_rate"), v[1] = F(48000);
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_EINVAL);
    ck_assert(strstr(err, "reissner~ runs at Pd's sample rate"));
    v[0] = S("synth.engine"), v[1] = S("Reference");
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_EINVAL);
    v[1] = S("volterra");
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_OK);

    /* the library's own messages come through */
    v[0] = S("string.tensoin"), v[1] = F(70);
    ck_assert(parse("set", 2, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_EINVAL);
    ck_assert_msg(strstr(err, "did you mean string.tension?"), "%s", err);

    v[0] = S("nylon-g3");
    ck_assert(parse("preset", 1, v, &a, err) == REISSNER_OK);
    ck_assert(rmsg_apply(&a, &sc, &replan, err) == REISSNER_OK && replan == 1);
    ck_assert_str_eq(sc.preset, "nylon-g3");
}
END_TEST

START_TEST(pdmsg_format_tokenize)
{
    char b[64];
    rmsg_format_float(0.1f, b, sizeof b);
    ck_assert_str_eq(b, "0.1");
    rmsg_format_float(70, b, sizeof b);
    ck_assert_str_eq(b, "70");
    rmsg_format_float(1.0f / 7.0f, b, sizeof b);
    ck_assert((float)strtod(b, NULL) == 1.0f / 7.0f);
    rmsg_format_float(1e-5f, b, sizeof b);
    ck_assert_str_eq(b, "1e-05");
    rmsg_format_float(INFINITY, b, sizeof b);
    ck_assert_str_eq(b, "inf");

    char line[] = "  set string.tension 72.5 ; ";
    const char *sel;
    rmsg_atom at[8];
    ck_assert_int_eq(rmsg_tokenize(line, &sel, at, 8), 2);
    ck_assert_str_eq(sel, "set");
    ck_assert(!at[0].is_float && !strcmp(at[0].s, "string.tension"));
    ck_assert(at[1].is_float && at[1].f == 72.5);
    char l2[] = "listen 0x10 inf";
    ck_assert_int_eq(rmsg_tokenize(l2, &sel, at, 8), 2);
    ck_assert(!at[0].is_float && !at[1].is_float); /* Pd reads neither as a number */
    char l3[] = "   ";
    ck_assert_int_eq(rmsg_tokenize(l3, &sel, at, 8), -1);
    char l4[] = "a 1 2 3";
    ck_assert_int_eq(rmsg_tokenize(l4, &sel, at, 2), -1);
}
END_TEST

/* Random messages built from pieces of real ones: parse and apply never crash, and every error
 * is a non-empty terminated line. */
START_TEST(pdmsg_random)
{
    static const char *const sels[] = {"strike", "set",  "preset", "order", "cutoff", "excite",
                                       "listen", "reset", "info",  "nope",  ""};
    static const char *const syms[] = {"string.tension", "loss.t60_low", "excite.position",
                                       "listen.quantity", "listen.position", "synth.order",
                                       "b2", "x1.acc", "support.m3", "steel-bar", "nan", "-",
                                       "synth.sample_rate", "excite.direction", "string.twist",
                                       "fixed", "scene.preset", "piano-c4", "synth.cutoff",
                                       "string.radius", "loss.sigma1", ""};
    unsigned long long seed = 0x5eed;
    reissner_scene sc;
    reissner_scene_default(&sc);
    int n = tu_quick() ? 2000 : 20000, ok = 0;
    for (int it = 0; it < n; it++) {
        rmsg_atom v[6];
        int argc = (int)tu_rand(&seed, 0, 6);
        for (int i = 0; i < argc; i++) {
            if (tu_rand(&seed, 0, 1) < 0.5) {
                double e = tu_rand(&seed, -8, 8);
                v[i] = F((float)(tu_rand(&seed, -1, 1) * pow(10, e)));
            } else {
                v[i] = S(syms[(int)tu_rand(&seed, 0, sizeof syms / sizeof syms[0])]);
            }
        }
        const char *sel = sels[(int)tu_rand(&seed, 0, sizeof sels / sizeof sels[0])];
        char err[REISSNER_ERRLEN];
        memset(err, 'x', sizeof err);
        rmsg_action a;
        if (rmsg_parse(sel, argc, v, &a, err) != REISSNER_OK) {
            ck_assert(memchr(err, 0, sizeof err) && err[0]);
            continue;
        }
        int replan;
        reissner_scene t = sc;
        memset(err, 'x', sizeof err);
        if (rmsg_apply(&a, &t, &replan, err) != REISSNER_OK) {
            ck_assert(memchr(err, 0, sizeof err) && err[0]);
            continue;
        }
        reissner_scene u = t;
        if (reissner_scene_validate(&u, err) == REISSNER_OK) sc = t, ok++;
    }
    REPORT("pdmsg random: %d of %d messages accepted and valid\n", ok, n);
    ck_assert(ok > 0);
}
END_TEST

Suite *pdmsg_suite(void)
{
    Suite *s = suite_create("pdmsg");
    TCase *tc = tcase_create("pdmsg");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, pdmsg_good);
    tcase_add_test(tc, pdmsg_bad);
    tcase_add_test(tc, pdmsg_apply);
    tcase_add_test(tc, pdmsg_format_tokenize);
    tcase_add_test(tc, pdmsg_random);
    suite_add_tcase(s, tc);
    return s;
}
