/* be_check.h - minimal checking macros for the back-end tests: count, report, summarise. */
#ifndef BE_CHECK_H
#define BE_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int be_passed, be_failed;

#define CHECK(cond)                                                          \
    do {                                                                     \
        if (cond) {                                                          \
            be_passed++;                                                     \
        } else {                                                             \
            be_failed++;                                                     \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, \
                    #cond);                                                  \
        }                                                                    \
    } while (0)

#define CHECK_STR(got, want)                                                    \
    do {                                                                        \
        const char *g_ = (got), *w_ = (want);                                   \
        if (g_ && !strcmp(g_, w_)) {                                            \
            be_passed++;                                                        \
        } else {                                                                \
            be_failed++;                                                        \
            fprintf(stderr, "%s:%d: got \"%s\", want \"%s\"\n", __FILE__,       \
                    __LINE__, g_ ? g_ : "(null)", w_);                          \
        }                                                                       \
    } while (0)

/* |got - want| <= rtol*|want| + atol */
#define CHECK_NEAR(got, want, rtol, atol)                                        \
    do {                                                                         \
        double g_ = (got), w_ = (want);                                          \
        if (fabs(g_ - w_) <= (rtol)*fabs(w_) + (atol)) {                         \
            be_passed++;                                                         \
        } else {                                                                 \
            be_failed++;                                                         \
            fprintf(stderr, "%s:%d: %s = %.17g, want %.17g\n", __FILE__,         \
                    __LINE__, #got, g_, w_);                                     \
        }                                                                        \
    } while (0)

static int be_summary(void)
{
    printf("%d passed, %d failed\n", be_passed, be_failed);
    return be_failed ? 1 : 0;
}

#endif /* BE_CHECK_H */
