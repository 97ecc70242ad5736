/* The checks of the C test programs (engine_test.c, realtime_humanoid.c): CHECK(condition) reports a failed condition with its
 * file and line on stderr and counts it; a program ends with `return checks_passed();`, which prints "ok"
 * when none failed (what the Python tests expect on stdout) and gives the exit status. */
#ifndef PNC_TEST_CHECK_H
#define PNC_TEST_CHECK_H

#include <stdio.h>

static int check_failures = 0;

#define CHECK(condition)                                                                    \
    do {                                                                                    \
        if (!(condition)) {                                                                 \
            fprintf(stderr, "%s:%d: failed: %s\n", __FILE__, __LINE__, #condition);         \
            check_failures++;                                                               \
        }                                                                                   \
    } while (0)

static int checks_passed(void) {
    if (check_failures == 0) {
        puts("ok");
    }
    return check_failures == 0 ? 0 : 1;
}

#endif
