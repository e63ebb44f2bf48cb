/* libFuzzer target: the scene parser (make fuzz).
 *
 * The input is a scene file.  It is loaded on top of the default scene; on success it is
 * validated, written, read back and written again (the two texts must be equal: load(write(s))
 * reproduces s), and a small model is planned from it (modes capped, order 1) and run for a few
 * samples.  Every failing call must leave a NUL-terminated, non-empty message.  A broken
 * invariant aborts (a finding).  tests/test_fuzzregress.c feeds fuzz/corpus/fuzz_scene and
 * fuzz/regressions/fuzz_scene through the same function, with gcc, in make check. */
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
    if (size > 1 << 16) return 0;
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    reissner_scene s;
    char err[REISSNER_ERRLEN];
    reissner_scene_default(&s);
    memset(err, 'x', sizeof err);
    reissner_status st = reissner_scene_load_string(&s, text, "fuzz.ini", err);
    fz_check_err(st, err);
    if (st == REISSNER_OK) fz_validated_scene(&s);
    free(text);
    return 0;
}
