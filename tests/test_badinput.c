/* Bad input everywhere (issue #9), as tables:
 *  - the command-line flags of reissner-render and reissner-bench (the binaries in $REISSNER_BIN,
 *    default build/bin): each bad call must exit non-zero with a message naming the flag or value;
 *  - the fault path as a user meets it: a force file with a NaN makes reissner-render exit 1 with
 *    an error and a `faults:` count;
 *  - the public API: NULL pointers, n = 0, huge n, indices out of range; each gets a status (and
 *    a message where the function takes `err`), nothing crashes;
 *  - fault recovery: a non-finite input or state, or a finite input that overflows an output,
 *    returns REISSNER_ENUM, counts a fault, emits only finite values and leaves silence.
 * Scene-file syntax errors are in test_scene.c (the table `bad`). */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <sndfile.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "testutil.h"
#include "reissner/reissner.h"
#include "reissner/reference.h"

static const char *bindir(void)
{
    const char *b = getenv("REISSNER_BIN");
    return b && *b ? b : "build/bin";
}

/* A scratch directory for the run: named after the process that built the suite (Check forks
 * one child per test), created on demand, removed by that process after the tools' tests (an
 * unchecked teardown runs there). */
static long scratch_owner;
static char scratch_dir[256];

static void scratch_remove(void)
{
    if ((long)getpid() != scratch_owner) return;
    if (!scratch_dir[0]) /* the tests ran in forked children: the name is the same */
        snprintf(scratch_dir, sizeof scratch_dir, "/tmp/reissner-badinput-%ld", scratch_owner);
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", scratch_dir);
    if (system(cmd) != 0) fprintf(stderr, "badinput: could not remove %s\n", scratch_dir);
}

static const char *scratch(void)
{
    if (!scratch_dir[0])
        snprintf(scratch_dir, sizeof scratch_dir, "/tmp/reissner-badinput-%ld",
                 scratch_owner ? scratch_owner : (long)getpid());
    ck_assert_msg(mkdir(scratch_dir, 0700) == 0 || errno == EEXIST, "mkdir %s", scratch_dir);
    return scratch_dir;
}

/* Run `BIN/tool args` in the scratch directory; returns the exit status, stderr and stdout in
 * the buffers. */
static int run_tool(const char *tool, const char *args, char *errbuf, size_t en, char *outbuf,
                    size_t on)
{
    char cmd[4096], ef[512], of[512];
    snprintf(ef, sizeof ef, "%s/stderr.txt", scratch());
    snprintf(of, sizeof of, "%s/stdout.txt", scratch());
    char abs_bin[1024];
    if (bindir()[0] == '/') snprintf(abs_bin, sizeof abs_bin, "%s", bindir());
    else {
        char cwd[768];
        ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
        snprintf(abs_bin, sizeof abs_bin, "%s/%s", cwd, bindir());
    }
    snprintf(cmd, sizeof cmd, "cd %s && %s/%s %s >%s 2>%s </dev/null", scratch(), abs_bin, tool,
             args, of, ef);
    int rc = system(cmd);
    ck_assert_msg(rc != -1 && WIFEXITED(rc), "%s %s: did not exit normally (status %d)", tool,
                  args, rc);
    FILE *f = fopen(ef, "r");
    size_t n = f ? fread(errbuf, 1, en - 1, f) : 0;
    errbuf[n] = 0;
    if (f) fclose(f);
    f = fopen(of, "r");
    n = f ? fread(outbuf, 1, on - 1, f) : 0;
    outbuf[n] = 0;
    if (f) fclose(f);
    return WEXITSTATUS(rc);
}

typedef struct {
    const char *tool, *args;
    int rc;            /* expected exit status */
    const char *names[3]; /* stderr must contain each */
} flag_case;

static const flag_case FLAGS[] = {
    /* reissner-render */
    {"reissner-render", "--bogus -o x.wav", 2, {"unknown option", "--bogus"}},
    {"reissner-render", "-x", 2, {"unknown option", "-x"}},
    {"reissner-render", "--set", 2, {"--set", "needs a value"}},
    {"reissner-render", "-o", 2, {"-o", "needs a value"}},
    {"reissner-render", "--preset", 2, {"--preset", "needs a value"}},
    {"reissner-render", "--input", 2, {"--input", "needs a value"}},
    {"reissner-render", "--format", 2, {"--format", "needs a value"}},
    {"reissner-render", "", 2, {"no output file", "-o"}},
    {"reissner-render", "--set string.tension=abc -o x.wav", 2,
     {"string.tension", "abc", "not a number"}},
    {"reissner-render", "--set string.tension=1e12 -o x.wav", 2, {"string.tension", "1e12", "1e+09"}},
    {"reissner-render", "--set string.tension=-5 -o x.wav", 2, {"string.tension", "-5"}},
    {"reissner-render", "--set string.tension=2000 -o x.wav", 2, {"string.tension", "yield"}},
    {"reissner-render", "--set string.tension -o x.wav", 2, {"--set", "string.tension", "key=value"}},
    {"reissner-render", "--set =70 -o x.wav", 2, {"--set", "=70"}},
    {"reissner-render", "--set string.tensoin=70 -o x.wav", 2,
     {"string.tensoin", "string.tension"}},
    {"reissner-render", "--set synth.sample_rate=0 -o x.wav", 2, {"synth.sample_rate", "0"}},
    {"reissner-render", "--set synth.sample_rate=48k -o x.wav", 2, {"synth.sample_rate", "48k"}},
    {"reissner-render", "--set synth.duration=-1 -o x.wav", 2, {"synth.duration", "-1"}},
    {"reissner-render", "--set synth.order=2.5 -o x.wav", 2, {"synth.order", "2.5"}},
    {"reissner-render", "--set synth.order=9 -o x.wav", 2, {"synth.order", "9"}},
    {"reissner-render", "--set synth.cutoff=30000 -o x.wav", 2, {"synth.cutoff", "Nyquist"}},
    {"reissner-render", "--set excite.amplitude=nan -o x.wav", 2, {"excite.amplitude", "nan"}},
    {"reissner-render", "--set excite.position=1 -o x.wav", 2, {"excite.position", "1"}},
    {"reissner-render", "--set listen.quantity=b9 -o x.wav", 2, {"listen.quantity", "b9"}},
    {"reissner-render", "--preset banjo -o x.wav", 2, {"banjo", "steel-e2"}},
    {"reissner-render", "--format mp3 -o x.wav", 2, {"--format", "mp3"}},
    {"reissner-render", "-o x.mp3", 2, {"-o", "x.mp3", "extension"}},
    {"reissner-render", "-o x", 2, {"-o", "extension"}},
    {"reissner-render", "--format float -o x.flac", 2, {"--format float", "FLAC"}},
    {"reissner-render", "-o /nonexistent-dir/x.wav", 2, {"-o", "/nonexistent-dir/x.wav"}},
    {"reissner-render", "missing.ini -o x.wav", 2, {"missing.ini"}},
    {"reissner-render", "a.ini b.ini -o x.wav", 2, {"more than one scene file", "b.ini"}},
    {"reissner-render", "a.ini --preset steel-e4 -o x.wav", 2, {"scene file", "--preset"}},
    {"reissner-render", "--input missing.wav -o x.wav", 2, {"--input", "missing.wav"}},
    {"reissner-render", "--input bad.ini -o x.wav", 2, {"--input", "bad.ini"}},
    {"reissner-render", "--set excite.kind=signal -o x.wav", 2, {"excite.kind = signal", "--input"}},
    {"reissner-render", "--per-order --set synth.engine=reference -o x.wav", 2,
     {"--per-order", "synth.engine"}},
    /* an unconverged reference is flagged and fails (the collocation integrator resonates with
     * an undamped axial mode at omega h = pi: tests/test_reference.c, reference_resonance);
     * --quiet: no progress bar on stderr when the run is slow (sanitizers) */
    {"reissner-render",
     "--quiet --set synth.engine=reference --set reference.integrator=collocation "
     "--set synth.modes=1 --set loss.sigma0=0 --set loss.sigma1=0 --set reference.substeps=1 "
     "--set synth.sample_rate=15538 --set synth.duration=0.1 --set excite.amplitude=3 -o x.wav",
     1, {"unconverged", "not the exact solution"}},
    {"reissner-render", "bad.ini -o x.wav", 2, {"bad.ini:3:", "syntax"}},
    {"reissner-render", "garbage.ini -o x.wav", 2, {"garbage.ini:1:"}},
    {"reissner-render", "/ -o x.wav", 2, {"/:1:", "Is a directory"}},
    /* reissner-bench */
    {"reissner-bench", "--bogus", 2, {"unknown option", "--bogus"}},
    {"reissner-bench", "extra", 2, {"unknown argument", "extra"}},
    {"reissner-bench", "--csv", 2, {"--csv", "needs a file name"}},
    {"reissner-bench", "--accuracy --truth bogus", 2, {"--truth", "bogus", "full"}},
    {"reissner-bench", "--truth", 2, {"--truth", "needs"}},
    {"reissner-bench", "--plot", 2, {"--plot", "needs a file name"}},
    {"reissner-bench", "--csv /nonexistent-dir/x.csv", 2, {"--csv", "/nonexistent-dir/x.csv"}},
    {"reissner-bench", "--plot /nonexistent-dir/x.png", 2, {"--plot", "/nonexistent-dir/x.png"}},
    {"reissner-bench", "--decay abc", 2, {"--decay", "abc", "1 to 3600"}},
    {"reissner-bench", "--decay 0", 2, {"--decay", "'0'", "1 to 3600"}},
    {"reissner-bench", "--decay 1e9", 2, {"--decay", "1e9"}},
    {"reissner-bench", "--decay 5x", 2, {"--decay", "5x"}},
    {"reissner-bench", "--decay 2 --plot p.png", 2, {"--plot", "--decay"}},
};
#define N_FLAGS ((int)(sizeof FLAGS / sizeof FLAGS[0]))

static void write_file(const char *name, const char *text, size_t n)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", scratch(), name);
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(text, 1, n, f), n);
    fclose(f);
}

START_TEST(tool_flags)
{
    const flag_case *c = &FLAGS[_i];
    static const char bad_ini[] = "[string]\nlength = 0.65\ntension 70\n";
    static const char garbage[] = "\x01\x02\xff\xfe\x80garbage\x7f\n\x00\x9b";
    write_file("bad.ini", bad_ini, sizeof bad_ini - 1);
    write_file("garbage.ini", garbage, sizeof garbage - 1);
    write_file("a.ini", "[string]\ntension = 70\n", 22);
    write_file("b.ini", "[string]\ntension = 70\n", 22);
    char err[8192], out[8192];
    int rc = run_tool(c->tool, c->args, err, sizeof err, out, sizeof out);
    ck_assert_msg(rc == c->rc, "%s %s: exit %d, expected %d; stderr: %s", c->tool, c->args, rc,
                  c->rc, err);
    for (int j = 0; j < 3 && c->names[j]; j++)
        ck_assert_msg(strstr(err, c->names[j]) != NULL, "%s %s: stderr '%s' does not name '%s'",
                      c->tool, c->args, err, c->names[j]);
    ck_assert_msg(strstr(err, c->tool) == err, "%s %s: stderr does not start with the tool: %s",
                  c->tool, c->args, err);
}
END_TEST

/* A force file with a NaN in it: the synth resets, render says so once, counts, exits 1. */
/* The progress bar is drawn only on a terminal (isatty): a render of more than a second with its
 * stderr in a file leaves no carriage return there.  The render's own `compute:` line shows it
 * took more than a second (else the duration doubles, up to 4 tries): the bar would have been
 * drawn on a terminal. */
START_TEST(render_no_progress_in_files)
{
    static char err[16384], out[16384];
    double dur = 2, secs = 0;
    for (int tries = 0; tries < 4 && secs <= 1.2; tries++, dur *= 2) {
        char args[256];
        snprintf(args, sizeof args,
                 "--set synth.order=3 --set synth.duration=%g -o progress.wav", dur);
        ck_assert_int_eq(run_tool("reissner-render", args, err, sizeof err, out, sizeof out), 0);
        const char *c = strstr(out, "render ");
        ck_assert_msg(c && sscanf(c, "render %lf s", &secs) == 1, "no render time in:\n%s", out);
        ck_assert_msg(strchr(err, '\r') == NULL, "a carriage return in stderr:\n%s", err);
        ck_assert_msg(strchr(out, '\r') == NULL, "a carriage return in stdout");
    }
    ck_assert_msg(secs > 1.0, "the render took only %.2f s: the test shows nothing", secs);
}
END_TEST

/* A diverged order-3 run (rho31 far above its domain) exits 3 with an error line naming what to
 * do; --keep-diverged keeps exit 0; an ordinary order-3 run exits 0 (issue 17 item 7). */
START_TEST(render_diverged_exit_status)
{
    static char err[16384], out[16384];
    const char *base = "--set synth.order=3 --set synth.modes=8 --set synth.duration=0.1";
    char args[512];
    snprintf(args, sizeof args, "%s --set excite.amplitude=1e4 -o div.wav", base);
    ck_assert_int_eq(run_tool("reissner-render", args, err, sizeof err, out, sizeof out), 3);
    ck_assert_ptr_nonnull(strstr(err, "error: the series diverged: rho31 reached"));
    ck_assert_ptr_nonnull(strstr(err, "--keep-diverged"));
    snprintf(args, sizeof args, "%s --set excite.amplitude=1e4 --keep-diverged --quiet -o div.wav",
             base);
    ck_assert_int_eq(run_tool("reissner-render", args, err, sizeof err, out, sizeof out), 0);
    snprintf(args, sizeof args, "%s -o ok.wav", base);
    ck_assert_int_eq(run_tool("reissner-render", args, err, sizeof err, out, sizeof out), 0);
    ck_assert_ptr_null(strstr(err, "diverged"));
    /* a fractional rate is refused, not written as another (issue 17 item 8) */
    ck_assert_int_eq(run_tool("reissner-render", "--set synth.sample_rate=44100.5 -o f.wav", err,
                              sizeof err, out, sizeof out),
                     2);
    ck_assert_ptr_nonnull(strstr(err, "synth.sample_rate = 44100.5 Hz"));
}
END_TEST

/* s with every run of digits (and the points inside it) replaced by one '#': the shape of a line
 * whose figures are timings. */
static void mask_numbers(const char *s, char *m, size_t n)
{
    size_t j = 0;
    while (*s && j + 1 < n) {
        if (isdigit((unsigned char)*s)) {
            while (isdigit((unsigned char)*s) || (*s == '.' && isdigit((unsigned char)s[1]))) s++;
            m[j++] = '#';
        } else
            m[j++] = *s++;
    }
    m[j] = 0;
}

/* The README's Quick start shows what `make demo` prints: every line of that block but the
 * timing (`compute:`) appears, as it is, in a fresh render's summary (issue 17: the README
 * omitted the faults: line), and the `compute:` line has the render's shape, its figures aside.
 * Read from README.md at the repository root (the tests' working directory); skipped with a note
 * if it is not there. */
START_TEST(readme_demo_output)
{
    FILE *f = fopen("README.md", "r");
    if (!f) {
        fprintf(stderr, "badinput: README.md not in the working directory: readme_demo_output "
                        "skipped\n");
        return;
    }
    static char readme[1 << 17], err[16384], out[16384];
    size_t n = fread(readme, 1, sizeof readme - 1, f);
    readme[n] = 0;
    fclose(f);
    const char *a = strstr(readme, "`make demo` ends with the summary");
    ck_assert_ptr_nonnull(a);
    a = strstr(a, "```\n");
    ck_assert_ptr_nonnull(a);
    a += 4;
    const char *b = strstr(a, "```");
    ck_assert_ptr_nonnull(b);
    char cmd[256];
    snprintf(cmd, sizeof cmd, "mkdir -p %s/out", scratch());
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_int_eq(run_tool("reissner-render", "--preset steel-e2 -o out/demo.wav", err,
                              sizeof err, out, sizeof out), 0);
    int lines = 0;
    for (const char *l = a; l < b;) {
        const char *e = strchr(l, '\n');
        if (!e || e > b) break;
        char line[512];
        size_t len = (size_t)(e - l) < sizeof line - 1 ? (size_t)(e - l) : sizeof line - 1;
        memcpy(line, l, len);
        line[len] = 0;
        l = e + 1;
        if (!strncmp(line, "compute:", 8)) {
            const char *c = strstr(out, "compute:");
            ck_assert_ptr_nonnull(c);
            char got[512], want[512], mine[512];
            size_t k = strcspn(c, "\n");
            k = k < sizeof got - 1 ? k : sizeof got - 1;
            memcpy(got, c, k);
            got[k] = 0;
            mask_numbers(line, want, sizeof want);
            mask_numbers(got, mine, sizeof mine);
            ck_assert_msg(!strcmp(want, mine), "README's compute: line has another shape than the "
                                               "render's:\n%s\n%s", line, got);
            continue;
        }
        if (!len || !strncmp(line, "build/bin/", 10)) continue;
        lines++;
        ck_assert_msg(strstr(out, line) != NULL, "README line not in the render's summary:\n%s\n"
                                                 "summary:\n%s", line, out);
    }
    ck_assert_int_ge(lines, 10);
}
END_TEST

/* A mono 48 kHz float WAV of n samples at path. */
static void write_mono_wav(const char *path, const float *x, int n)
{
    SF_INFO info = {0};
    info.samplerate = 48000;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    SNDFILE *f = sf_open(path, SFM_WRITE, &info);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq((int)sf_writef_float(f, x, n), n);
    sf_close(f);
}

/* A scene's relative excite.file is found from the scene file's directory, not the current one,
 * and its errors name excite.file, not --input (issue 17 item 8). */
START_TEST(render_excite_file_relative)
{
    char path[512], cmd[600];
    snprintf(cmd, sizeof cmd, "mkdir -p %s/scenes", scratch());
    ck_assert_int_eq(system(cmd), 0);
    snprintf(path, sizeof path, "%s/scenes/force.wav", scratch());
    float x[480];
    for (int i = 0; i < 480; i++) x[i] = i < 48 ? 0.5f : 0.0f;
    write_mono_wav(path, x, 480);
    snprintf(path, sizeof path, "%s/scenes/s.ini", scratch());
    FILE *g = fopen(path, "w");
    ck_assert_ptr_nonnull(g);
    fprintf(g, "[excite]\nkind = signal\nfile = force.wav\n[synth]\nduration = 0.01\n");
    fclose(g);
    snprintf(path, sizeof path, "%s/scenes/t.ini", scratch());
    g = fopen(path, "w");
    ck_assert_ptr_nonnull(g);
    fprintf(g, "[excite]\nkind = signal\nfile = missing.wav\n");
    fclose(g);
    static char err[8192], out[8192];
    ck_assert_msg(run_tool("reissner-render", "scenes/s.ini -o ef.wav", err, sizeof err, out,
                           sizeof out) == 0,
                  "stderr: %s", err);
    ck_assert_int_eq(run_tool("reissner-render", "scenes/t.ini -o ef.wav", err, sizeof err, out,
                              sizeof out),
                     2);
    ck_assert_ptr_nonnull(strstr(err, "excite.file 'scenes/missing.wav'"));
    ck_assert_ptr_null(strstr(err, "--input"));
}
END_TEST

/* The rendered file says what each channel holds (the comment reissner-analyze names its
 * pictures' quantity and unit from, issue 17 item 8). */
START_TEST(render_channel_comment)
{
    static char err[8192], out[8192];
    ck_assert_int_eq(run_tool("reissner-render",
                              "--set synth.duration=0.01 --set listen.quantity=support.f2,b2.vel "
                              "--set listen.position=0.3 -o cc.wav",
                              err, sizeof err, out, sizeof out),
                     0);
    char path[512];
    snprintf(path, sizeof path, "%s/cc.wav", scratch());
    SF_INFO info = {0};
    SNDFILE *f = sf_open(path, SFM_READ, &info);
    ck_assert_ptr_nonnull(f);
    const char *c = sf_get_string(f, SF_STR_COMMENT);
    ck_assert_ptr_nonnull(c);
    ck_assert_msg(!strcmp(c, "reissner channels: support.f2 [N]; b2.vel [m/s]"), "comment: %s", c);
    sf_close(f);
}
END_TEST

START_TEST(render_nonfinite_input)
{
    char path[512];
    snprintf(path, sizeof path, "%s/nan.wav", scratch());
    float x[4800];
    for (int i = 0; i < 4800; i++) x[i] = i < 48 ? 1.0f : 0.0f;
    x[2400] = NAN;
    x[3000] = INFINITY;
    write_mono_wav(path, x, 4800);
    SF_INFO info;
    SNDFILE *f;
    char err[8192], out[8192];
    int rc = run_tool("reissner-render", "--input nan.wav --set synth.duration=0.1 -o y.wav", err,
                      sizeof err, out, sizeof out);
    ck_assert_msg(rc == 1, "exit %d; stderr %s", rc, err);
    ck_assert_msg(strstr(err, "non-finite") && strstr(err, "2 non-finite") &&
                      strstr(err, "t = 0.0500"), /* the NaN at sample 2400, exactly */
                  "stderr: %s", err);
    ck_assert_msg(strstr(out, "faults: 2"), "stdout: %s", out);
    /* the file written holds only finite values */
    memset(&info, 0, sizeof info);
    snprintf(path, sizeof path, "%s/y.wav", scratch());
    f = sf_open(path, SFM_READ, &info);
    ck_assert_ptr_nonnull(f);
    float y[2 * 4800];
    ck_assert_int_eq((int)sf_readf_float(f, y, 4800), 4800);
    sf_close(f);
    for (int i = 0; i < 2 * 4800; i++) ck_assert_msg(isfinite(y[i]), "sample %d: %g", i, y[i]);
    /* the same file without faults: exit 0 and faults: 0 */
    rc = run_tool("reissner-render", "--set synth.duration=0.05 -o z.wav", err, sizeof err, out,
                  sizeof out);
    ck_assert_msg(rc == 0 && strstr(out, "faults: 0"), "exit %d, stdout %s", rc, out);
}
END_TEST

/* The rigid spin (twist free, a torque about e1) is reported, by the status and by render. */
START_TEST(render_rigid_spin)
{
    char err[8192], out[8192];
    int rc = run_tool("reissner-render",
                      "--set excite.type=torque --set excite.direction=1,0,0 --set "
                      "listen.position=0.3 --set listen.quantity=a1 --set synth.duration=0.05 -o s.wav",
                      err, sizeof err, out, sizeof out);
    ck_assert_msg(rc == 0, "exit %d: %s", rc, err);
    ck_assert_msg(strstr(err, "rigid spin") && strstr(err, "string.twist = fixed"), "stderr: %s",
                  err);
    ck_assert_msg(strstr(out, "rigid spin max"), "stdout: %s", out);
    /* twist fixed: no spin, no warning */
    rc = run_tool("reissner-render",
                  "--set excite.type=torque --set excite.direction=1,0,0 --set string.twist=fixed "
                  "--set listen.position=0.3 --set listen.quantity=a1 --set synth.duration=0.05 -o s.wav",
                  err, sizeof err, out, sizeof out);
    ck_assert_msg(rc == 0 && !strstr(err, "rigid spin") && !strstr(out, "rigid spin"),
                  "exit %d: %s / %s", rc, err, out);
}
END_TEST

/* ---- the API ------------------------------------------------------------------------------ */

static reissner_model *plan(const char *const *kv, reissner_synth **s)
{
    reissner_scene sc;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&sc);
    for (int i = 0; kv && kv[i]; i += 2)
        ck_assert_msg(reissner_scene_set(&sc, kv[i], kv[i + 1], err) == REISSNER_OK, "%s", err);
    reissner_model *m;
    ck_assert_msg(reissner_model_create(&sc, &m, err) == REISSNER_OK, "%s", err);
    if (s) ck_assert_msg(reissner_synth_create(m, s, err) == REISSNER_OK, "%s", err);
    return m;
}

/* The call returns `status` and, when word is not NULL, its message names `word`. */
static void expect_err(const char *call, reissner_status st, reissner_status status,
                       const char *err, const char *word)
{
    ck_assert_msg(st == status, "%s: status %d, expected %d", call, (int)st, (int)status);
    if (word)
        ck_assert_msg(strstr(err, word) != NULL, "%s: message '%s' lacks '%s'", call, err, word);
}
#define EXPECT_ERR(call, status, word) \
    (err[0] = 0, expect_err(#call, (call), (status), err, (word)))

START_TEST(api_null_and_ranges)
{
    char err[REISSNER_ERRLEN];
    reissner_scene sc;
    reissner_scene_default(&sc);
    reissner_scene_default(NULL); /* no-op */
    /* scenes */
    EXPECT_ERR(reissner_scene_preset(NULL, "steel-e2", err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_scene_preset(&sc, NULL, err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_scene_preset(&sc, "", err), REISSNER_EINVAL, "steel-e2");
    EXPECT_ERR(reissner_scene_set(NULL, "string.tension", "70", err), REISSNER_EINVAL, NULL);
    EXPECT_ERR(reissner_scene_set(&sc, NULL, "70", err), REISSNER_EINVAL, NULL);
    EXPECT_ERR(reissner_scene_set(&sc, "string.tension", NULL, err), REISSNER_EINVAL, NULL);
    EXPECT_ERR(reissner_scene_set(&sc, "", "1", err), REISSNER_EINVAL, NULL);
    EXPECT_ERR(reissner_scene_set(&sc, "string.tension", "", err), REISSNER_EINVAL,
               "string.tension");
    ck_assert_int_eq(reissner_scene_set(&sc, "string.tension", "x", NULL), REISSNER_EINVAL);
    EXPECT_ERR(reissner_scene_load_string(NULL, "", "x", err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_scene_load_string(&sc, NULL, "x", err), REISSNER_EINVAL, "NULL");
    ck_assert_int_eq(reissner_scene_load_string(&sc, "[string]\ntension = x\n", NULL, NULL),
                     REISSNER_EINVAL);
    EXPECT_ERR(reissner_scene_load_file(&sc, NULL, err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_scene_load_file(&sc, "/nonexistent/x.ini", err), REISSNER_EIO,
               "/nonexistent/x.ini");
    EXPECT_ERR(reissner_scene_load_file(&sc, "/", err), REISSNER_EIO, "directory");
    EXPECT_ERR(reissner_scene_validate(NULL, err), REISSNER_EINVAL, NULL);
    reissner_scene_write(NULL, stdout);
    reissner_scene_write(&sc, NULL);
    reissner_output o = {0};
    EXPECT_ERR(reissner_output_parse(NULL, &o, err), REISSNER_EINVAL, NULL);
    EXPECT_ERR(reissner_output_parse("b2", NULL, err), REISSNER_EINVAL, NULL);
    char name[32];
    reissner_output_name(NULL, name, sizeof name);
    ck_assert_str_eq(name, "?");
    reissner_output_name(&o, NULL, 0);
    /* empty and comment-only files are valid: the scene stays the default */
    reissner_scene d;
    reissner_scene_default(&d);
    ck_assert_int_eq(reissner_scene_load_string(&sc, "", "empty.ini", err), REISSNER_OK);
    ck_assert_int_eq(reissner_scene_load_string(&sc, "; only\n# comments\n\n   \n", "c.ini", err),
                     REISSNER_OK);
    ck_assert_double_eq(sc.beam.tension, d.beam.tension);
    /* models */
    reissner_model *m = NULL;
    EXPECT_ERR(reissner_model_create(NULL, &m, err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_model_create(&sc, NULL, err), REISSNER_EINVAL, "NULL");
    reissner_synth *s = NULL;
    EXPECT_ERR(reissner_synth_create(NULL, &s, err), REISSNER_EINVAL, "NULL");
    reissner_model_free(NULL);
    reissner_synth_free(NULL);
    reissner_synth_reset(NULL);
    ck_assert_ptr_null(reissner_model_scene(NULL));
    ck_assert_ptr_null(reissner_model_modal(NULL));
    ck_assert_int_eq(reissner_model_n_outputs(NULL), 0);
    ck_assert(isnan(reissner_model_sample_rate(NULL)));
    ck_assert_int_eq(reissner_synth_latency(NULL), 0);
    reissner_model_print_summary(NULL, stdout);
    m = plan(NULL, &s);
    const int nm = reissner_model_modal(m)->n;
    EXPECT_ERR(reissner_synth_create(m, NULL, err), REISSNER_EINVAL, "NULL");
    ck_assert(isnan(reissner_model_projection(m, -1)));
    ck_assert(isnan(reissner_model_projection(m, nm)));
    ck_assert(isfinite(reissner_model_projection(m, nm - 1)));
    ck_assert(isnan(reissner_model_output_coef(m, 2, 0)));
    ck_assert(isnan(reissner_model_output_coef(m, -1, 0)));
    ck_assert(isnan(reissner_model_output_coef(m, 0, nm)));
    ck_assert(isfinite(reissner_model_output_coef(m, 1, 0)));
    reissner_model_print_summary(m, NULL);
    /* modal basis accessors */
    const reissner_modal *mb = reissner_model_modal(m);
    double phi[6];
    reissner_mode_eval(mb, nm, 0.1, phi, NULL, NULL);
    ck_assert(isnan(phi[0]));
    reissner_mode_eval(mb, -1, 0.1, NULL, NULL, NULL);
    double dir[3] = {0, 1, 0};
    ck_assert(isnan(reissner_mode_project_load(mb, nm, REISSNER_LOAD_FORCE, dir, 0.5, 0)));
    ck_assert(isnan(reissner_mode_project_load(mb, 0, REISSNER_LOAD_FORCE, NULL, 0.5, 0)));
    ck_assert(isnan(reissner_mode_output_coef(mb, -3, &o)));
    ck_assert(isnan(reissner_mode_output_coef(mb, 0, NULL)));
    double w[2];
    ck_assert_int_eq(reissner_block_omegas(NULL, REISSNER_FAM_PLANE2, 1, w), 0);
    ck_assert_int_eq(reissner_block_omegas(&mb->beam, REISSNER_FAM_PLANE2, -1, w), 0);
    ck_assert_str_eq(reissner_family_name((reissner_family)9), "?");
    ck_assert_uint_eq(reissner_input_families(REISSNER_LOAD_FORCE, NULL), 0);
    ck_assert_ptr_nonnull(reissner_strerror((reissner_status)-99));
    /* synth: NULL, n = 0, bad orders and arrays */
    double in[8] = {0}, a[8], b[8], *out[2] = {a, b}, *out1[2] = {a, NULL};
    ck_assert_int_eq(reissner_synth_process(NULL, in, out, 8), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_process(s, in, NULL, 8), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_process(s, in, out1, 8), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_process(s, in, NULL, 0), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_process(s, NULL, out, 8), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_process_orders(NULL, in, out, 8), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_process_orders(s, in, NULL, 8), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_process_orders(s, in, out1, 8), REISSNER_EINVAL);
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    ck_assert_int_eq(reissner_synth_get_state(NULL, 1, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(s, 0, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(s, 2, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(s, -7, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_get_state(s, 1, NULL, NULL), REISSNER_OK);
    ck_assert_int_eq(reissner_synth_set_state(NULL, 1, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_set_state(s, 2, eta, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_set_state(s, 1, NULL, etad), REISSNER_EINVAL);
    ck_assert_int_eq(reissner_synth_set_state(s, 1, eta, NULL), REISSNER_EINVAL);
    eta[0] = NAN;
    ck_assert_int_eq(reissner_synth_set_state(s, 1, eta, etad), REISSNER_EINVAL);
    reissner_synth_status st;
    reissner_synth_get_status(NULL, &st);
    reissner_synth_get_status(s, NULL);
    reissner_synth_get_status(s, &st);
    ck_assert_uint_eq(st.faults, 0);
    /* excitation helpers */
    reissner_scene_excitation(NULL, 48000, 0, 8, in);
    for (int i = 0; i < 8; i++) ck_assert(in[i] == 0);
    reissner_scene_excitation(&sc, 48000, 0, 8, NULL);
    reissner_scene_excitation(&sc, 0, 0, 8, in);
    reissner_scene_excitation(&sc, NAN, 0, 8, in);
    for (int i = 0; i < 8; i++) ck_assert(in[i] == 0);
    ck_assert(reissner_strike_force(NAN, 1, 1) == 0);
    ck_assert(reissner_strike_force(0.5, 1, NAN) == 0);
    ck_assert(reissner_strike_force(0.5, 1, -1) == 0);
    free(eta);
    free(etad);
    reissner_synth_free(s);
    reissner_model_free(m);
    /* decimator, resonator, beam, reference */
    reissner_decimator *dec = NULL;
    EXPECT_ERR(reissner_decimator_create(0, 1, 48000, 20000, 100, &dec, err), REISSNER_EINVAL,
               "oversample");
    EXPECT_ERR(reissner_decimator_create(2, 0, 48000, 20000, 100, &dec, err), REISSNER_EINVAL,
               "channels");
    EXPECT_ERR(reissner_decimator_create(2, 1, NAN, 20000, 100, &dec, err), REISSNER_EINVAL,
               "fs_out");
    EXPECT_ERR(reissner_decimator_create(2, 1, 48000, 30000, 100, &dec, err), REISSNER_EINVAL,
               "passband");
    EXPECT_ERR(reissner_decimator_create(2, 1, 48000, 20000, 1e9, &dec, err), REISSNER_EINVAL,
               "attenuation");
    EXPECT_ERR(reissner_decimator_create(2, 1, 48000, 20000, 100, NULL, err), REISSNER_EINVAL,
               "NULL");
    ck_assert_int_eq(reissner_decimator_delay(NULL), 0);
    ck_assert_int_eq(reissner_decimator_length(NULL), 0);
    ck_assert_ptr_null(reissner_decimator_taps(NULL));
    ck_assert_int_eq(reissner_decimator_push(NULL, in, a), 0);
    reissner_decimator_align(NULL, 3);
    reissner_decimator_reset(NULL);
    reissner_decimator_free(NULL);
    reissner_resonator r;
    EXPECT_ERR(reissner_resonator_design(NAN, 1, 1e-3, REISSNER_HOLD_ZOH, &r, err),
               REISSNER_EINVAL, "omega");
    EXPECT_ERR(reissner_resonator_design(1, -1, 1e-3, REISSNER_HOLD_ZOH, &r, err),
               REISSNER_EINVAL, "sigma");
    EXPECT_ERR(reissner_resonator_design(1, 1, 0, REISSNER_HOLD_ZOH, &r, err), REISSNER_EINVAL,
               "h");
    reissner_beam bm;
    EXPECT_ERR(reissner_beam_init(NULL, &sc.beam, err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_beam_init(&bm, NULL, err), REISSNER_EINVAL, "NULL");
    double s0, s1;
    ck_assert_int_ne(reissner_loss_from_t60(NAN, 82, 1, 2000, &s0, &s1, err), REISSNER_OK);
    ck_assert_int_ne(reissner_loss_from_t60(6, 82, 1, 82, &s0, &s1, err), REISSNER_OK);
    reissner_reference *ref = NULL;
    EXPECT_ERR(reissner_reference_create(NULL, &ref, err), REISSNER_EINVAL, "NULL");
    EXPECT_ERR(reissner_reference_create(&sc, NULL, err), REISSNER_EINVAL, "NULL");
    ck_assert_int_eq(reissner_reference_process(NULL, in, out, 8), REISSNER_EINVAL);
    reissner_reference_free(NULL);
    reissner_reference_reset(NULL);
    ck_assert_ptr_null(reissner_reference_modal(NULL));
    ck_assert(isnan(reissner_reference_sample_rate(NULL)));
    ck_assert_int_eq(reissner_reference_substeps(NULL), 0);
    ck_assert_int_eq(reissner_reference_n_points(NULL), 0);
    reissner_reference_get_state(NULL, a, b);
    reissner_reference_set_state(NULL, a, b);
    ck_assert(isnan(reissner_reference_energy(NULL)));
    double Lw[3];
    reissner_reference_angular_momentum(NULL, Lw);
    ck_assert(isnan(Lw[0]));
    reissner_reference_get_stats(NULL, NULL);
}
END_TEST

/* One huge block gives the same samples as blocks of 256. */
START_TEST(api_huge_n)
{
    const size_t n = tu_quick() ? (1u << 16) : (1u << 20);
    reissner_synth *s1, *s2;
    reissner_model *m = plan(NULL, &s1);
    ck_assert_int_eq(reissner_synth_create(m, &s2, NULL), REISSNER_OK);
    double *in = calloc(n, sizeof *in), *ya = calloc(2 * n, sizeof *ya),
           *yb = calloc(2 * n, sizeof *yb);
    ck_assert(in && ya && yb);
    reissner_scene_excitation(reissner_model_scene(m), 48000, 0, n, in);
    double *oa[2] = {ya, ya + n};
    ck_assert_int_eq(reissner_synth_process(s1, in, oa, n), REISSNER_OK);
    for (size_t pos = 0; pos < n; pos += 256) {
        double *ob[2] = {yb + pos, yb + n + pos};
        ck_assert_int_eq(reissner_synth_process(s2, in + pos, ob, 256), REISSNER_OK);
    }
    for (size_t i = 0; i < 2 * n; i++) ck_assert_msg(ya[i] == yb[i], "sample %zu", i);
    reissner_synth_status st;
    reissner_synth_get_status(s1, &st);
    ck_assert_uint_eq(st.samples, n);
    free(in);
    free(ya);
    free(yb);
    reissner_synth_free(s1);
    reissner_synth_free(s2);
    reissner_model_free(m);
}
END_TEST

/* ---- fault recovery ------------------------------------------------------------------------ */

typedef struct {
    const char *name;
    const char *kv[12];
    int inject;     /* 0: NaN input, 1: +Inf input, 2: huge finite input, 3: huge state */
    double value;
} fault_case;

static const fault_case FAULTS[] = {
    {"order 1, NaN input", {NULL}, 0, NAN},
    {"order 1, -Inf input", {NULL}, 1, -INFINITY},
    {"order 1, 1e305 N on b2.acc (finite states, infinite output)",
     {"listen.position", "0.3", "listen.quantity", "b2.acc", NULL}, 2, 1e305},
    {"order 1, 1.7e308 N, b2 b2.vel b2.acc support.f2",
     {"listen.position", "0.3", "listen.quantity", "b2 b2.vel b2.acc support.f2", NULL}, 2,
     1.7e308},
    {"order 1, state 1e300 on b2.acc", {"listen.position", "0.3", "listen.quantity", "b2.acc",
                                        NULL}, 3, 1e300},
    {"order 1, state 1e308", {NULL}, 3, 1e308},
    {"order 2, NaN input", {"synth.order", "2", "synth.modes", "3", NULL}, 0, NAN},
    {"order 2, 1e300 N", {"synth.order", "2", "synth.modes", "3", NULL}, 2, 1e300},
    {"order 2, state 1e200", {"synth.order", "2", "synth.modes", "3", NULL}, 3, 1e200},
    {"order 3, 1e150 N on b2.acc", {"synth.order", "3", "synth.modes", "2", "listen.position",
                                    "0.3", "listen.quantity", "b2.acc", NULL}, 2, 1e150},
    {"oversampled order 1, Inf input", {"synth.oversample", "2", NULL}, 1, INFINITY},
};
#define N_FAULTS ((int)(sizeof FAULTS / sizeof FAULTS[0]))

START_TEST(fault_recovery)
{
    const fault_case *c = &FAULTS[_i];
    reissner_synth *s;
    reissner_model *m = plan(c->kv, &s);
    const int nout = reissner_model_n_outputs(m), nm = reissner_model_modal(m)->n;
    enum { B = 64 };
    double in[B] = {0}, buf[REISSNER_MAX_OUTPUTS][B], *out[REISSNER_MAX_OUTPUTS];
    for (int o = 0; o < nout; o++) out[o] = buf[o];
    /* ring first (a strike), so that the reset is visible */
    for (int blk = 0; blk < 4; blk++) {
        reissner_scene_excitation(reissner_model_scene(m), reissner_model_sample_rate(m),
                                  (size_t)blk * B, B, in);
        ck_assert_int_eq(reissner_synth_process(s, in, out, B), REISSNER_OK);
    }
    double *eta = calloc((size_t)nm, sizeof *eta), *etad = calloc((size_t)nm, sizeof *etad);
    memset(in, 0, sizeof in);
    if (c->inject == 3) {
        ck_assert_int_eq(reissner_synth_get_state(s, 1, eta, etad), REISSNER_OK);
        for (int j = 0; j < nm; j++) eta[j] = c->value, etad[j] = c->value;
        ck_assert_int_eq(reissner_synth_set_state(s, 1, eta, etad), REISSNER_OK);
    } else {
        in[10] = c->value;
    }
    reissner_status r = reissner_synth_process(s, in, out, B);
    ck_assert_msg(r == REISSNER_ENUM, "%s: status %d", c->name, (int)r);
    for (int o = 0; o < nout; o++)
        for (int i = 0; i < B; i++)
            ck_assert_msg(isfinite(buf[o][i]), "%s: output %d[%d] = %g", c->name, o, i, buf[o][i]);
    reissner_synth_status st;
    reissner_synth_get_status(s, &st);
    ck_assert_msg(st.faults >= 1, "%s: no fault counted", c->name);
    /* then silence: no input, every output exactly 0 (after the decimator's memory for the
     * oversampled runs, which was reset too) */
    memset(in, 0, sizeof in);
    for (int blk = 0; blk < 3; blk++) {
        ck_assert_int_eq(reissner_synth_process(s, in, out, B), REISSNER_OK);
        for (int o = 0; o < nout; o++)
            for (int i = 0; i < B; i++)
                ck_assert_msg(buf[o][i] == 0, "%s: not silent after the fault: %d[%d] = %g",
                              c->name, o, i, buf[o][i]);
    }
    for (int k = 1; k <= reissner_model_scene(m)->order; k++) {
        ck_assert_int_eq(reissner_synth_get_state(s, k, eta, etad), REISSNER_OK);
        for (int j = 0; j < nm; j++) ck_assert(eta[j] == 0 && etad[j] == 0);
    }
    /* and it plays again */
    reissner_synth_reset(s);
    reissner_scene_excitation(reissner_model_scene(m), reissner_model_sample_rate(m), 0, B, in);
    ck_assert_int_eq(reissner_synth_process(s, in, out, B), REISSNER_OK);
    free(eta);
    free(etad);
    reissner_synth_free(s);
    reissner_model_free(m);
}
END_TEST

/* The reference solver treats a non-finite input as the synth does: rest, REISSNER_ENUM. */
START_TEST(reference_nonfinite_input)
{
    static const char *const kv[] = {"synth.modes", "2", "reference.cap", "4", "reference.order",
                                     "1", "reference.substeps", "1", NULL};
    reissner_scene sc;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&sc);
    for (int i = 0; kv[i]; i += 2)
        ck_assert_msg(reissner_scene_set(&sc, kv[i], kv[i + 1], err) == REISSNER_OK, "%s", err);
    reissner_reference *ref;
    ck_assert_msg(reissner_reference_create(&sc, &ref, err) == REISSNER_OK, "%s", err);
    double in[8] = {0.3, 0.3, 0.3, NAN, 0, 0, 0, 0}, a[8], b[8], *out[2] = {a, b};
    ck_assert_int_eq(reissner_reference_process(ref, in, out, 3), REISSNER_OK);
    ck_assert(a[2] != 0);
    ck_assert_int_eq(reissner_reference_process(ref, in + 3, out, 5), REISSNER_ENUM);
    for (int i = 0; i < 5; i++) ck_assert_msg(a[i] == 0 && b[i] == 0, "sample %d: %g %g", i, a[i], b[i]);
    reissner_reference_free(ref);
}
END_TEST

Suite *badinput_suite(void)
{
    Suite *s = suite_create("badinput");
    scratch_owner = (long)getpid();
    TCase *tc = tcase_create("tools");
    tcase_set_timeout(tc, 60);
    tcase_add_loop_test(tc, tool_flags, 0, N_FLAGS);
    tcase_add_test(tc, render_nonfinite_input);
    tcase_add_test(tc, render_no_progress_in_files);
    tcase_add_test(tc, render_diverged_exit_status);
    tcase_add_test(tc, readme_demo_output);
    tcase_add_test(tc, render_excite_file_relative);
    tcase_add_test(tc, render_channel_comment);
    tcase_add_test(tc, render_rigid_spin);
    tcase_add_unchecked_fixture(tc, NULL, scratch_remove); /* in this process, after the tests */
    suite_add_tcase(s, tc);
    tc = tcase_create("api");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, api_null_and_ranges);
    tcase_add_test(tc, api_huge_n);
    tcase_add_loop_test(tc, fault_recovery, 0, N_FAULTS);
    tcase_add_test(tc, reference_nonfinite_input);
    suite_add_tcase(s, tc);
    return s;
}
