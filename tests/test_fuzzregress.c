/* The fuzzers' seed corpora and every finding kept in fuzz/regressions/, replayed with gcc
 * through the very functions the libFuzzer targets call (fuzz/fuzz_scene.c, fuzz/fuzz_set.c,
 * included here with their entry points renamed).  A broken invariant aborts there, which Check
 * reports as an error of this test.  Files are found relative to REISSNER_SRC (default: the
 * current directory, the repository root under make check). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <string.h>
#include "testutil.h"

#define FUZZ_ENTRY fuzz_scene_entry
#include "../fuzz/fuzz_scene.c"
#undef FUZZ_ENTRY
#define FUZZ_ENTRY fuzz_set_entry
#include "../fuzz/fuzz_set.c"
#undef FUZZ_ENTRY

/* Feed every regular file of SRC/dir to fn; returns the count. */
static int replay_dir(const char *dir, int (*fn)(const uint8_t *, size_t))
{
    const char *src = getenv("REISSNER_SRC");
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", src && *src ? src : ".", dir);
    DIR *d = opendir(path);
    if (!d) return -1;
    int count = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.') continue;
        char file[2048];
        snprintf(file, sizeof file, "%s/%s", path, e->d_name);
        FILE *f = fopen(file, "rb");
        if (!f) continue;
        uint8_t *buf = malloc(1 << 17);
        ck_assert_ptr_nonnull(buf);
        size_t n = fread(buf, 1, 1 << 17, f);
        fclose(f);
        fn(buf, n);
        free(buf);
        count++;
    }
    closedir(d);
    return count;
}

START_TEST(replay_scene)
{
    int c = replay_dir("fuzz/corpus/fuzz_scene", fuzz_scene_entry);
    ck_assert_msg(c > 0, "no seed corpus found in fuzz/corpus/fuzz_scene (set REISSNER_SRC)");
    replay_dir("fuzz/regressions/fuzz_scene", fuzz_scene_entry); /* absent: no finding yet */
}
END_TEST

START_TEST(replay_set)
{
    int c = replay_dir("fuzz/corpus/fuzz_set", fuzz_set_entry);
    ck_assert_msg(c > 0, "no seed corpus found in fuzz/corpus/fuzz_set (set REISSNER_SRC)");
    replay_dir("fuzz/regressions/fuzz_set", fuzz_set_entry); /* absent: no finding yet */
}
END_TEST

/* Byte strings that once broke something or probe the edges, kept inline too. */
START_TEST(inline_cases)
{
    static const char *const scene_cases[] = {
        "", "\n", ";", "[", "]", "[]", "=", "==", "[string]\n=\n", "\xEF\xBB\xBF",
        "\xEF\xBB", "[string]\ntension = 1e400\n", "[string]\ntension = 0x1p3\n",
        "[string]\ntension = -0\n", "[listen]\nquantity = \n", "[listen]\nposition = ,,,\n",
        "[excite]\nfile = \"\"\n", "[excite]\nfile = \"\n", "\r\r\r", "\0\0",
        "[string]\r\nlength = 0.65\r", "preset = steel-e2\npreset = steel-e2\n",
    };
    for (size_t i = 0; i < sizeof scene_cases / sizeof scene_cases[0]; i++)
        fuzz_scene_entry((const uint8_t *)scene_cases[i], strlen(scene_cases[i]));
    static const char *const set_cases[] = {
        "", "=", ".=", "string.=1", ".tension=1", "string.tension", "preset=", "scene.preset=x",
        "string.tension=70\nstring.tension=", "listen.quantity=a1 a2 a3\nlisten.position=0.5",
        "listen.position=0.1 0.2\nlisten.quantity=x1", "loss.t60_low=1e9\nloss.t60_high=1e-6",
    };
    for (size_t i = 0; i < sizeof set_cases / sizeof set_cases[0]; i++)
        fuzz_set_entry((const uint8_t *)set_cases[i], strlen(set_cases[i]));
}
END_TEST

Suite *fuzzregress_suite(void)
{
    Suite *s = suite_create("fuzzregress");
    TCase *tc = tcase_create("replay");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, replay_scene);
    tcase_add_test(tc, replay_set);
    tcase_add_test(tc, inline_cases);
    suite_add_tcase(s, tc);
    return s;
}
