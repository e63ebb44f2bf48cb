/* libFuzzer target: reissner_scene_set, key = value pairs (make fuzz).
 *
 * The input is a list of lines `section.key=value` (split at the first '='; a line without one is
 * passed as a key with an empty value).  Each is set on one scene in turn; a failing set must
 * leave the scene unchanged and a NUL-terminated, non-empty message.  At the end the scene goes
 * through the same checks as fuzz_scene (validate, write/read round trip, a small plan).
 * tests/test_fuzzregress.c feeds fuzz/corpus/fuzz_set and fuzz/regressions/fuzz_set through it. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fuzz_common.h"

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

int FUZZ_ENTRY(const uint8_t *data, size_t size);
int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    if (size > 1 << 14) return 0;
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    reissner_scene s, before;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    int lines = 0;
    for (char *line = text, *next; line && lines < 64; line = next, lines++) {
        next = strchr(line, '\n');
        if (next) *next++ = 0;
        char *eq = strchr(line, '=');
        const char *value = "";
        if (eq) *eq = 0, value = eq + 1;
        before = s;
        memset(err, 'x', sizeof err);
        reissner_status st = reissner_scene_set(&s, line, value, err);
        fz_check_err(st, err);
        if (st != REISSNER_OK) { /* a failed set changes nothing */
            char *a = fz_write(&before), *b = fz_write(&s);
            int same = !strcmp(a, b) && s.n_listen_positions == before.n_listen_positions;
            free(a);
            free(b);
            if (!same) {
                fprintf(stderr, "fuzz_set: a failed set changed the scene: %s\n", err);
                abort();
            }
        }
    }
    fz_validated_scene(&s);
    free(text);
    return 0;
}
