/* libFuzzer / AFL harness for the Pd external's message parsing (pd_external/reissner_msg.c):
 * the input is text, one message per line ("set string.tension 72"), tokenized as Pd would read
 * it; every message is parsed and, when it parses, applied to a running scene, which is then
 * validated.  Nothing may crash, leak or read out of bounds, and every error must be a
 * terminated, non-empty line.
 *
 *   clang -g -O1 -fsanitize=fuzzer,address,undefined -Ilibreissner/include \
 *         fuzz/fuzz_pdmsg.c build/lib/libreissner.a $(pkg-config --libs gsl inih) -lm
 *
 * (the library is linked for reissner_scene_*; build it with the same sanitizers for the best
 * coverage). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "../pd_external/reissner_msg.c"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 16) return 0;
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    reissner_scene scene;
    reissner_scene_default(&scene);
    char *save = text;
    for (char *line = text; line; line = save) {
        char *nl = strchr(line, '\n');
        save = nl ? nl + 1 : NULL;
        if (nl) *nl = 0;
        const char *sel;
        rmsg_atom atoms[RMSG_MAXATOMS];
        int argc = rmsg_tokenize(line, &sel, atoms, RMSG_MAXATOMS);
        if (argc < 0) continue;
        char err[REISSNER_ERRLEN];
        rmsg_action a;
        memset(err, 0x55, sizeof err);
        if (rmsg_parse(sel, argc, atoms, &a, err) != REISSNER_OK) {
            if (!memchr(err, 0, sizeof err) || !err[0]) abort();
            continue;
        }
        reissner_scene t = scene;
        int replan;
        memset(err, 0x55, sizeof err);
        if (rmsg_apply(&a, &t, &replan, err) != REISSNER_OK) {
            if (!memchr(err, 0, sizeof err) || !err[0]) abort();
            continue;
        }
        reissner_scene u = t;
        memset(err, 0x55, sizeof err);
        if (reissner_scene_validate(&u, err) == REISSNER_OK) scene = t;
        else if (!memchr(err, 0, sizeof err) || !err[0]) abort();
    }
    free(text);
    return 0;
}

#ifdef RMSG_FUZZ_MAIN
/* Without libFuzzer: run the harness on the files given (or stdin), e.g. as a smoke test. */
#include <stdio.h>
int main(int argc, char **argv)
{
    for (int i = 1; i <= (argc > 1 ? argc - 1 : 1); i++) {
        FILE *f = argc > 1 ? fopen(argv[i], "rb") : stdin;
        if (!f) return 1;
        static uint8_t buf[1 << 16];
        size_t n = fread(buf, 1, sizeof buf, f);
        if (f != stdin) fclose(f);
        LLVMFuzzerTestOneInput(buf, n);
    }
    return 0;
}
#endif
