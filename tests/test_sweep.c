/* reissner-sweep (issue #18), through the binaries in $REISSNER_BIN (default build/bin):
 *  - a 12-row sweep (two plans: string.tension; light keys excite.amplitude and position; a quoted
 *    excite.direction) run by GNU parallel in 3 shards, one shard killed (SIGKILL) once it has
 *    written its first record, then rerun: every row has exactly one sound, scene file and record,
 *    no temporary file is left, the sound's samples and the scene files equal a serial run's, the
 *    rerun skips the rows already complete, the index (--collect) lists the 12 rows in order, and
 *    the serial run makes 2 plans for the 12 rows;
 *  - bad manifests and flags are refused before anything is rendered (exit 2; the output
 *    directory is not even created), naming the row, the key and the value;
 *  - --grid expands into a manifest (lists and ranges), and a failed row (order 3 diverged) is
 *    recorded with its error while the others render (exit 1; --collect exits 1 too);
 *  - the scene files pin the shared plan's measured choices (synth.feed, synth.source_interval):
 *    reissner-render STEM.ini reproduces each row of an order-2 grid to the retune's rounding,
 *    where without the pins rows differ (scene_files_reproduce). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <sndfile.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "testutil.h"

static char dir_[512], bin_[1024];

/* A scratch directory of this test (its process) and the absolute binary directory. */
static const char *scratch(void)
{
    snprintf(dir_, sizeof dir_, "/tmp/reissner-sweep-%ld", (long)getpid());
    ck_assert_msg(mkdir(dir_, 0700) == 0 || errno == EEXIST, "mkdir %s", dir_);
    const char *b = getenv("REISSNER_BIN");
    b = b && *b ? b : "build/bin";
    if (b[0] == '/') snprintf(bin_, sizeof bin_, "%s", b);
    else {
        char cwd[768];
        ck_assert_ptr_nonnull(getcwd(cwd, sizeof cwd));
        snprintf(bin_, sizeof bin_, "%s/%s", cwd, b);
    }
    return dir_;
}

static void scratch_remove(void)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir_);
    if (system(cmd) != 0) fprintf(stderr, "sweep: could not remove %s\n", dir_);
}

/* Run a shell command in the scratch directory (BIN in it stands for the binaries); its exit
 * status; stdout and stderr go to out.txt and err.txt there, read into the buffers. */
static int sh(const char *cmd, char *out, size_t on, char *err, size_t en)
{
    char full[8192];
    snprintf(full, sizeof full, "cd %s && BIN=%s; %s >out.txt 2>err.txt </dev/null", dir_, bin_,
             cmd);
    int rc = system(full);
    ck_assert_msg(rc != -1 && WIFEXITED(rc), "%s: did not exit normally (%d)", cmd, rc);
    char p[700];
    const char *names[2] = {"out.txt", "err.txt"};
    char *bufs[2] = {out, err};
    size_t ns[2] = {on, en};
    for (int i = 0; i < 2; i++) {
        if (!bufs[i]) continue;
        snprintf(p, sizeof p, "%s/%s", dir_, names[i]);
        FILE *f = fopen(p, "r");
        size_t n = f ? fread(bufs[i], 1, ns[i] - 1, f) : 0;
        bufs[i][n] = 0;
        if (f) fclose(f);
    }
    return WEXITSTATUS(rc);
}

static void write_text(const char *name, const char *text)
{
    char p[700];
    snprintf(p, sizeof p, "%s/%s", dir_, name);
    FILE *f = fopen(p, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *t = malloc((size_t)n + 1);
    ck_assert_ptr_nonnull(t);
    size_t got = fread(t, 1, (size_t)n, f);
    t[got] = 0;
    fclose(f);
    return t;
}

static int exists(const char *sub, const char *name)
{
    char p[900];
    snprintf(p, sizeof p, "%s/%s/%s", dir_, sub, name);
    return access(p, F_OK) == 0;
}

/* The samples of two sound files of the same shape (frames, channels, rate; *n samples in all),
 * read as float into malloc'd *xa, *xb. */
static void read_pair(const char *a, const char *b, float **xa, float **xb, size_t *n)
{
    SF_INFO ia, ib;
    memset(&ia, 0, sizeof ia);
    memset(&ib, 0, sizeof ib);
    SNDFILE *fa = sf_open(a, SFM_READ, &ia), *fb = sf_open(b, SFM_READ, &ib);
    ck_assert_msg(fa && fb, "open %s / %s", a, b);
    ck_assert_msg(ia.frames == ib.frames && ia.channels == ib.channels &&
                      ia.samplerate == ib.samplerate && ia.frames > 0,
                  "%s: %lld x %d at %d, %s: %lld x %d at %d", a, (long long)ia.frames,
                  ia.channels, ia.samplerate, b, (long long)ib.frames, ib.channels,
                  ib.samplerate);
    *n = (size_t)ia.frames * (size_t)ia.channels;
    *xa = malloc(*n * sizeof **xa);
    *xb = malloc(*n * sizeof **xb);
    ck_assert(*xa && *xb);
    ck_assert(sf_readf_float(fa, *xa, ia.frames) == ia.frames);
    ck_assert(sf_readf_float(fb, *xb, ib.frames) == ib.frames);
    sf_close(fa);
    sf_close(fb);
}

/* The sample data of two sound files are equal (the headers may differ: the PEAK chunk's
 * timestamp). */
static void same_samples(const char *a, const char *b)
{
    float *xa, *xb;
    size_t n;
    read_pair(a, b, &xa, &xb, &n);
    ck_assert_msg(memcmp(xa, xb, n * sizeof *xa) == 0, "%s and %s: the samples differ", a, b);
    free(xa);
    free(xb);
}

/* The largest difference of two sound files' samples relative to the peak of b (over every
 * channel), and how many samples differ beyond one float32 rounding (the files hold float32:
 * renders 1e-12 apart in double may round to neighbouring floats) plus 1e-12 of the peak. */
static double rel_diff(const char *a, const char *b, long *beyond)
{
    float *xa, *xb;
    size_t n;
    read_pair(a, b, &xa, &xb, &n);
    double pk = 0, d = 0;
    for (size_t i = 0; i < n; i++) pk = fmax(pk, fabs(xb[i]));
    ck_assert(pk > 0);
    *beyond = 0;
    for (size_t i = 0; i < n; i++) {
        const float big = fmaxf(fabsf(xa[i]), fabsf(xb[i]));
        const double e = fabs((double)xa[i] - xb[i]);
        d = fmax(d, e);
        *beyond += e > 1e-12 * pk + (nextafterf(big, INFINITY) - big);
    }
    free(xa);
    free(xb);
    return d / pk;
}

#define NROWS 12
#define BASE "--set synth.order=2 --set synth.modes=8 --set synth.duration=0.4"

static const char *MANIFEST =
    "output,string.tension,excite.amplitude,excite.position,excite.direction\n"
    "t60-a.wav,60,0.1,0.1,\"0,1,0\"\n"
    "t60-b.wav,60,0.3,0.1,\n"
    "t60-c.wav,60,0.1,0.25,\"0,1,0\"\n"
    "t60-d.wav,60,0.3,0.25,\n"
    "t60-e.wav,60,0.2,0.4,\n"
    "t60-f.wav,60,0.2,0.15,\n"
    "t70-a.wav,70,0.1,0.1,\n"
    "t70-b.wav,70,0.3,0.1,\"0,1,0\"\n"
    "t70-c.wav,70,0.1,0.25,\n"
    "t70-d.wav,70,0.3,0.25,\n"
    "t70-e.wav,70,0.2,0.4,\"0,1,0\"\n"
    "t70-f.wav,70,0.2,0.15,\n";

static void row_name(int r, char *buf, size_t n)
{
    snprintf(buf, n, "t%d-%c", r < 6 ? 60 : 70, 'a' + r % 6);
}

/* The records of the rows of shard 1 of 3 (rows 1, 4, 7, 10) in DIR par. */
static int shard1_records(void)
{
    int n = 0;
    for (int r = 1; r < NROWS; r += 3) {
        char nm[32];
        row_name(r, nm, sizeof nm);
        strcat(nm, ".json");
        n += exists("par", nm);
    }
    return n;
}

static int count_tmp(const char *sub)
{
    char p[700];
    snprintf(p, sizeof p, "%s/%s", dir_, sub);
    DIR *d = opendir(p);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d))) {
        size_t l = strlen(e->d_name);
        n += e->d_name[0] == '.' && l > 4 && !strcmp(e->d_name + l - 4, ".tmp");
    }
    if (d) closedir(d);
    return n;
}

START_TEST(parallel_kill_resume)
{
    ck_assert_msg(system("command -v parallel >/dev/null 2>&1") == 0,
                  "GNU parallel is missing (Debian package parallel; scripts/install-deps.sh "
                  "installs it)");
    scratch();
    write_text("m.csv", MANIFEST);
    char out[16384], err[16384], cmd[4096];
    /* the serial run */
    int rc = sh("$BIN/reissner-sweep " BASE " -m m.csv -o serial --quiet", out, sizeof out, err,
                sizeof err);
    ck_assert_msg(rc == 0, "serial: exit %d: %s", rc, err);
    ck_assert_msg(strstr(out, "12 rows: 12 rendered, 0 skipped (complete), 0 failed; 2 plans for "
                              "12 rows (10 shared)"),
                  "serial: %s", out);
    TU_REPORT("sweep: serial: %s", out);

    /* 3 shards through GNU parallel; shard 1 killed once its first record is there */
    const char *par = "parallel --will-cite -j3 'echo $$ > pid.{}; exec '$BIN'/reissner-sweep " BASE
                      " -m m.csv -o par --shard {}/3' ::: 0 1 2";
    snprintf(cmd, sizeof cmd, "cd %s && BIN=%s; %s >par1.txt 2>&1 </dev/null", dir_, bin_, par);
    pid_t child = fork();
    ck_assert(child >= 0);
    if (child == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    int killed = 0, tmp_at_kill = 0, recs_at_kill = 0;
    const double t0 = (double)time(NULL);
    while (!killed && (double)time(NULL) - t0 < 60) {
        if (waitpid(child, &rc, WNOHANG) == child) break;
        if ((recs_at_kill = shard1_records()) >= 1) {
            char pf[700];
            snprintf(pf, sizeof pf, "%s/pid.1", dir_);
            char *t = read_text(pf);
            ck_assert_ptr_nonnull(t);
            long pid = atol(t);
            free(t);
            ck_assert(pid > 1);
            tmp_at_kill = count_tmp("par");
            ck_assert_int_eq(kill((pid_t)pid, SIGKILL), 0);
            killed = 1;
            waitpid(child, &rc, 0);
        }
        struct timespec ts = {0, 1000000};
        nanosleep(&ts, NULL);
    }
    ck_assert_msg(killed, "shard 1 finished before it could be killed (or wrote nothing)");
    const int recs_after = shard1_records();
    TU_REPORT("sweep: shard 1 killed with %d of its 4 records written (%d after), %d temporary "
              "files in the directory\n",
              recs_at_kill, recs_after, tmp_at_kill);
    ck_assert_msg(recs_after < 4, "shard 1 had finished when it was killed: rows too fast");
    ck_assert_msg(WIFEXITED(rc) && WEXITSTATUS(rc) != 0,
                  "parallel did not see the killed shard (status %d)", rc);

    /* the rerun: every shard completes, skipping what is complete */
    rc = sh(par, out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0, "rerun: exit %d: %s %s", rc, out, err);
    TU_REPORT("sweep: rerun:\n%s", out);
    char want[200];
    snprintf(want, sizeof want, "sweep 1/3: 4 rows: %d rendered, %d skipped (complete), 0 failed",
             4 - recs_after, recs_after);
    ck_assert_msg(strstr(out, want), "rerun of shard 1: expected '%s' in\n%s", want, out);
    ck_assert_msg(strstr(out, "sweep 0/3: 4 rows: 0 rendered, 4 skipped (complete), 0 failed"),
                  "%s", out);
    ck_assert_msg(strstr(out, "sweep 2/3: 4 rows: 0 rendered, 4 skipped (complete), 0 failed"),
                  "%s", out);
    rc = sh("$BIN/reissner-sweep -m m.csv -o par --collect", out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0, "collect: exit %d: %s %s", rc, out, err);
    ck_assert_msg(strstr(out, "12 rows: 12 ok, 0 failed, 0 missing"), "%s", out);

    /* exactly the 3 files of every row and the index; no temporary file */
    char p[900];
    snprintf(p, sizeof p, "%s/par", dir_);
    DIR *d = opendir(p);
    ck_assert_ptr_nonnull(d);
    int entries = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        ck_assert_msg(e->d_name[0] != '.', "left in par/: %s", e->d_name);
        entries++;
    }
    closedir(d);
    ck_assert_int_eq(entries, 3 * NROWS + 1);
    for (int r = 0; r < NROWS; r++) {
        char nm[32], a[900], b[900];
        row_name(r, nm, sizeof nm);
        snprintf(a, sizeof a, "%s/par/%s.wav", dir_, nm);
        snprintf(b, sizeof b, "%s/serial/%s.wav", dir_, nm);
        same_samples(a, b);
        snprintf(a, sizeof a, "%s/par/%s.ini", dir_, nm);
        snprintf(b, sizeof b, "%s/serial/%s.ini", dir_, nm);
        char *ta = read_text(a), *tb = read_text(b);
        ck_assert_msg(ta && tb && !strcmp(ta, tb), "%s: the scene files differ", nm);
        free(ta);
        free(tb);
        snprintf(a, sizeof a, "%s/par/%s.json", dir_, nm);
        ta = read_text(a);
        ck_assert_ptr_nonnull(ta);
        ck_assert_msg(strstr(ta, "\"status\":\"ok\"") && strchr(ta, '\n') == ta + strlen(ta) - 1,
                      "%s.json: %s", nm, ta);
        free(ta);
    }
    /* the index: the 12 records in manifest order */
    snprintf(p, sizeof p, "%s/par/index.jsonl", dir_);
    char *idx = read_text(p);
    ck_assert_ptr_nonnull(idx);
    int lines = 0;
    for (char *l = idx; *l;) {
        char *nl = strchr(l, '\n');
        ck_assert_ptr_nonnull(nl);
        char head[128], nm[32];
        row_name(lines, nm, sizeof nm);
        snprintf(head, sizeof head, "{\"row\":%d,\"output\":\"%s.wav\",", lines, nm);
        ck_assert_msg(!strncmp(l, head, strlen(head)), "index line %d: %.80s", lines + 1, l);
        lines++;
        l = nl + 1;
    }
    ck_assert_int_eq(lines, NROWS);
    free(idx);
    /* the plans of the serial run: 2, the other 10 rows retuned */
    int shared = 0;
    for (int r = 0; r < NROWS; r++) {
        char nm[32], a[900];
        row_name(r, nm, sizeof nm);
        snprintf(a, sizeof a, "%s/serial/%s.json", dir_, nm);
        char *t = read_text(a);
        ck_assert_ptr_nonnull(t);
        shared += strstr(t, "\"plan\":\"shared\"") != NULL;
        free(t);
    }
    ck_assert_int_eq(shared, NROWS - 2);
    scratch_remove();
}
END_TEST

/* An integer key's value in a scene file (-1 when absent). */
static int ini_int(const char *path, const char *key)
{
    char *t = read_text(path), want[64];
    ck_assert_ptr_nonnull(t);
    snprintf(want, sizeof want, "\n%s = ", key);
    const char *p = strstr(t, want);
    int v = p ? atoi(p + strlen(want)) : -1;
    free(t);
    return v;
}

/* An integer after `label` in a text (-1 when absent). */
static int after(const char *text, const char *label)
{
    const char *p = strstr(text, label);
    return p ? atoi(p + strlen(label)) : -1;
}

/* The scene files pin the plan (issue 18): the rows of a plan share the first row's feeding set
 * and source interval (measured on its strike, retuned), which a fresh plan of another row's scene
 * may choose otherwise.  A grid at order 2 over excite.position and loss.sigma0 (light) and
 * synth.modes = 12, 32 (heavy: two plans; at 12 modes the rows' own plans take another D, at 32
 * another Kfeed).  Truth: reissner-render of each STEM.ini, a fresh plan, equals the row's sound
 * to the retune's rounding (1e-12 of the peak; the files hold float32, so one float rounding
 * more); without the pins (synth.feed = 0, synth.source_interval = 0 on the command line) rows of
 * both plans differ, D for one, Kfeed for the other (the case discriminates).  A rerun accepts the
 * pinned files as complete; a scene file whose pin is edited is rendered again. */
START_TEST(scene_files_reproduce)
{
    scratch();
    char out[16384], err[16384], cmd[2048], a[900], b[900];
    const char *sweep = "$BIN/reissner-sweep --set synth.order=2 --set synth.duration=0.1 "
                        "--grid synth.modes=12,32 --grid excite.position=0.1,0.2,0.37 "
                        "--grid loss.sigma0=1,2 -o pin";
    snprintf(cmd, sizeof cmd, "%s --quiet", sweep);
    int rc = sh(cmd, out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0, "exit %d: %s", rc, err);
    ck_assert_msg(strstr(out, "12 rows: 12 rendered, 0 skipped (complete), 0 failed; 2 plans for "
                              "12 rows (10 shared)"),
                  "%s", out);
    int d_other = 0, kf_other = 0;
    double worst = 0;
    for (int r = 0; r < 12; r++) {
        snprintf(a, sizeof a, "%s/pin/row-%04d.ini", dir_, r);
        const int feed = ini_int(a, "feed"), D = ini_int(a, "source_interval");
        ck_assert_msg(feed >= 1 && D >= 1, "row %d: synth.feed = %d, source_interval = %d: not "
                      "pinned", r, feed, D);
        snprintf(a, sizeof a, "%s/pin/row-%04d.json", dir_, r);
        char *rec = read_text(a), want[96];
        snprintf(want, sizeof want, "\"plan\":{\"kfeed\":%d,", feed);
        ck_assert_msg(rec && strstr(rec, want) && after(rec, "\"source_interval\":") == D,
                      "row %d: the record does not give the plan's choices: %s", r, rec);
        free(rec);
        /* the fresh plan of the scene file */
        snprintf(cmd, sizeof cmd, "$BIN/reissner-render pin/row-%04d.ini -o fresh-%d.wav", r, r);
        rc = sh(cmd, out, sizeof out, err, sizeof err);
        ck_assert_msg(rc == 0, "%s: exit %d: %s", cmd, rc, err);
        snprintf(a, sizeof a, "%s/fresh-%d.wav", dir_, r);
        snprintf(b, sizeof b, "%s/pin/row-%04d.wav", dir_, r);
        long beyond;
        const double d = rel_diff(a, b, &beyond);
        ck_assert_msg(beyond == 0, "row %d: reissner-render of its scene file differs by %.3g of "
                      "the peak (%ld samples beyond the rounding)", r, d, beyond);
        worst = fmax(worst, d);
        /* without the pins: the row's own choices */
        snprintf(cmd, sizeof cmd, "$BIN/reissner-render pin/row-%04d.ini --set synth.feed=0 "
                 "--set synth.source_interval=0 -o own-%d.wav", r, r);
        rc = sh(cmd, out, sizeof out, err, sizeof err);
        ck_assert_msg(rc == 0, "%s: exit %d: %s", cmd, rc, err);
        const int kf_own = after(out, "feeding: k <= "), D_own = after(out, "source interval: ");
        snprintf(a, sizeof a, "%s/own-%d.wav", dir_, r);
        const double d_own = rel_diff(a, b, &beyond);
        TU_REPORT("sweep: row %2d: pinned Kfeed %d, D %d: fresh plan %.2g of the peak; own plan "
                  "Kfeed %d, D %d: %.2g\n", r, feed, D, d, kf_own, D_own, d_own);
        if (D_own != D) d_other += d_own > 1e-3;
        if (kf_own != feed) kf_other += d_own > 1e-5;
    }
    ck_assert_msg(d_other > 0 && kf_other > 0, "the rows' own plans chose another D in %d rows "
                  "and another Kfeed in %d (the test needs both)", d_other, kf_other);
    /* the rerun: complete; an edited pin is not the plan's: rendered again */
    rc = sh(sweep, out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0 && strstr(out, "12 rows: 0 rendered, 12 skipped (complete)"), "%s%s",
                  out, err);
    rc = sh("sed -i 's/^feed = .*/feed = 3/' pin/row-0002.ini && "
            "sed -i 's/^source_interval = .*/source_interval = 0/' pin/row-0007.ini",
            out, sizeof out, err, sizeof err);
    ck_assert_int_eq(rc, 0);
    rc = sh(sweep, out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0 && strstr(out, "row 2 row-0002.wav: ok") &&
                      strstr(out, "row 7 row-0007.wav: ok") &&
                      strstr(out, "12 rows: 2 rendered, 10 skipped (complete)"),
                  "%s%s", out, err);
    TU_REPORT("sweep: scene files reproduce their rows to %.2g of the peak\n", worst);
    scratch_remove();
}
END_TEST

typedef struct {
    const char *manifest; /* NULL: m.csv as in the parallel test */
    const char *args;
    const char *names[4]; /* stderr must contain each */
} bad_case;

static const bad_case BAD[] = {
    {"output,excite.amplitude,excite.positoin\na.wav,0.1,0.2\n", "",
     {"line 1 (header)", "column 3", "excite.positoin", "not a scene key"}},
    {"output,excite.amplitude\na.wav,0.1\nb.wav,abc\n", "",
     {"row 1 (line 3)", "excite.amplitude", "abc", "not a number"}},
    {"output,excite.amplitude\na.wav,0.1\nb.wav,2e9\n", "",
     {"row 1 (line 3)", "excite.amplitude", "2e9"}},
    {"output,excite.amplitude\na.wav,0.1\nb.wav,0.2\na.wav,0.3\n", "",
     {"row 2 (line 4)", "'a.wav'", "already given by row 0"}},
    {"output,excite.amplitude,excite.position\na.wav,0.1,0.2\nb.wav,0.3\n", "",
     {"row 1 (line 3)", "missing column", "excite.position"}},
    {"excite.amplitude\n0.1\n", "", {"no column `output`"}},
    {"output,excite.direction\na.wav,0,1,0\n", "", {"row 0 (line 2)", "4 fields", "quoted"}},
    {"output,excite.direction\na.wav,\"0,1,0\n", "", {"line 2", "not closed"}},
    {"output,excite.position\na.wav,0.2\nb.wav,1.5\n", "", {"row 1", "excite.position", "1.5"}},
    {"output,excite.amplitude\na.mp3,0.1\n", "", {"row 0", "a.mp3", "extension"}},
    {"output,excite.amplitude\nsub/a.wav,0.1\n", "", {"row 0", "sub/a.wav", "'/'"}},
    {NULL, "--shard 3/2", {"--shard", "3/2", "0 <= I < N"}},
    {NULL, "--shard 1", {"--shard", "'1'", "I/N"}},
    {NULL, "--row 12", {"--row 12", "0 .. 11"}},
    {NULL, "--format mp3", {"--format", "mp3"}},
    {NULL, "--grid excite.amplitude=1:2", {"--grid", "1:2", "a:b:n"}},
    {NULL, "--bogus", {"unknown option", "--bogus"}},
};

START_TEST(bad_manifests)
{
    scratch();
    char out[4096], err[4096], cmd[2048];
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const bad_case *c = &BAD[i];
        write_text("m.csv", c->manifest ? c->manifest : MANIFEST);
        snprintf(cmd, sizeof cmd, "rm -rf nd; $BIN/reissner-sweep %s%s -o nd %s",
                 strstr(c->args, "--grid") ? "" : "-m m.csv", "", c->args);
        int rc = sh(cmd, out, sizeof out, err, sizeof err);
        TU_REPORT("sweep: bad %zu: %s", i, err);
        ck_assert_msg(rc == 2, "case %zu (%s): exit %d, expected 2: %s", i, c->args, rc, err);
        for (int k = 0; k < 4 && c->names[k]; k++)
            ck_assert_msg(strstr(err, c->names[k]), "case %zu: '%s' not in: %s", i, c->names[k],
                          err);
        ck_assert_msg(!exists("nd", "."), "case %zu: the output directory was created", i);
    }
    scratch_remove();
}
END_TEST

START_TEST(grid_and_failed_row)
{
    scratch();
    char out[8192], err[8192];
    int rc = sh("$BIN/reissner-sweep --grid excite.amplitude=0.1,0.3,1 "
                "--grid excite.position=0.1:0.5:5 --write-manifest -",
                out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0, "%s", err);
    ck_assert_msg(!strncmp(out, "output,excite.amplitude,excite.position\nrow-0000.wav,0.1,0.1\n",
                           60) &&
                      strstr(out, "\nrow-0007.wav,0.3,0.3\n") &&
                      strstr(out, "\nrow-0014.wav,1,0.5\n") && !strstr(out, "row-0015"),
                  "%s", out);
    /* a row that diverges (order 3 at 30 N) fails alone, recorded with its error */
    rc = sh("$BIN/reissner-sweep --set synth.order=3 --set synth.modes=3 --set synth.duration=0.05 "
            "--grid excite.amplitude=0.3,30,1 -o g",
            out, sizeof out, err, sizeof err);
    ck_assert_msg(rc == 1, "exit %d: %s", rc, err);
    ck_assert_msg(strstr(err, "row 1 (row-0001.wav): the series diverged"), "%s", err);
    ck_assert_msg(strstr(out, "3 rows: 2 rendered, 0 skipped (complete), 1 failed"), "%s", out);
    ck_assert(exists("g", "row-0000.wav") && exists("g", "row-0002.wav"));
    ck_assert(!exists("g", "row-0001.wav") && !exists("g", "row-0001.ini"));
    char p[700];
    snprintf(p, sizeof p, "%s/g/row-0001.json", dir_);
    char *t = read_text(p);
    ck_assert_msg(t && strstr(t, "\"status\":\"failed\",\"error\":\"the series diverged"), "%s",
                  t ? t : "(no record)");
    free(t);
    rc = sh("$BIN/reissner-sweep --grid excite.amplitude=0.3,30,1 -o g --collect", out,
            sizeof out, err, sizeof err);
    ck_assert_msg(rc == 1 && strstr(out, "3 rows: 2 ok, 1 failed, 0 missing"), "%d %s", rc, out);
    /* --list: one row a line, tab-separated */
    rc = sh("$BIN/reissner-sweep --grid excite.amplitude=0.3,30,1 --list --shard 1/2", out,
            sizeof out, err, sizeof err);
    ck_assert_msg(rc == 0 && !strcmp(out, "1\trow-0001.wav\texcite.amplitude=30\n"), "%s%s", out,
                  err);
    scratch_remove();
}
END_TEST

Suite *sweep_suite(void)
{
    Suite *s = suite_create("sweep");
    TCase *tc = tcase_create("sweep");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, parallel_kill_resume);
    tcase_add_test(tc, bad_manifests);
    tcase_add_test(tc, grid_and_failed_row);
    tcase_add_test(tc, scene_files_reproduce);
    suite_add_tcase(s, tc);
    return s;
}
