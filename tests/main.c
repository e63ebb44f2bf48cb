/* Test runner: one SRunner over every suite (the list is generated from tests/test_*.c). */
#include <string.h>
#include "testutil.h"

#define SUITE(name) Suite *name##_suite(void);
#include "suites.inc"
#undef SUITE

int main(int argc, char **argv)
{
    /* Optional argument: run only the suite of that name. */
    const char *only = argc > 1 ? argv[1] : NULL;
    SRunner *sr = srunner_create(NULL);
    int added = 0;
#define SUITE(name) \
    if (!only || !strcmp(only, #name)) srunner_add_suite(sr, name##_suite()), added++;
#include "suites.inc"
#undef SUITE
    if (!added) {
        fprintf(stderr, "run_tests: no suite named '%s'; the suites are:", only);
#define SUITE(name) fprintf(stderr, " %s", #name);
#include "suites.inc"
#undef SUITE
        fprintf(stderr, "\n");
        srunner_free(sr);
        return EXIT_FAILURE;
    }
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
