/* rt_test.h - minimal assertion macros for the runtime tests; each test prints "N passed, M failed". */
#ifndef AEROLIN_RT_TEST_H
#define AEROLIN_RT_TEST_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int rt_test_passed, rt_test_failed;

#define EXPECT(cond, ...)                                                                   \
    do {                                                                                    \
        if (cond) {                                                                         \
            rt_test_passed++;                                                               \
        } else {                                                                            \
            rt_test_failed++;                                                               \
            fprintf(stderr, "%s:%d: expectation failed: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                                   \
            fputc('\n', stderr);                                                            \
        }                                                                                   \
    } while (0)

/* |got - want| <= rel * max(|want|, floor)  */
#define EXPECT_CLOSE(got, want, rel, floor)                                                  \
    do {                                                                                     \
        double got_ = (got), want_ = (want);                                                 \
        double scale_ = fabs(want_) > (floor) ? fabs(want_) : (floor);                       \
        EXPECT(fabs(got_ - want_) <= (rel) * scale_, "%s = %.17g, expected %.17g", #got, got_, \
               want_);                                                                       \
    } while (0)

#define EXPECT_STATUS(got, want, ws)                                                         \
    do {                                                                                     \
        int got_ = (got);                                                                    \
        EXPECT(got_ == (want), "status %d (%s), expected %d; message: %s", got_,             \
               aerolin_status_name(got_) ? aerolin_status_name(got_) : "?", (int)(want),     \
               (ws) ? aerolin_ws_message(ws) : "");                                          \
    } while (0)

#define EXPECT_CONTAINS(text, needle)                                                        \
    do {                                                                                     \
        const char *text_ = (text);                                                          \
        EXPECT(text_ && strstr(text_, (needle)), "'%s' does not contain '%s'",                \
               text_ ? text_ : "(null)", (needle));                                          \
    } while (0)

static int rt_test_finish(void)
{
    printf("%d passed, %d failed\n", rt_test_passed, rt_test_failed);
    return rt_test_failed == 0 && rt_test_passed > 0 ? 0 : 1;
}

#endif
