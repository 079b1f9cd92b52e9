/* ORAC node tests: a minimal check harness (no framework to install). */
#ifndef ORAC_TEST_H
#define ORAC_TEST_H

#include <stdio.h>
#include <stdlib.h>

static int test_failures = 0;

#define CHECK(condition)                                                                                    \
    do {                                                                                                    \
        if (!(condition)) {                                                                                 \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition);                   \
            test_failures++;                                                                                \
        }                                                                                                   \
    } while (0)

#define CHECK_EQ(actual, expected)                                                                          \
    do {                                                                                                    \
        long long actual_value_ = (long long)(actual);                                                      \
        long long expected_value_ = (long long)(expected);                                                  \
        if (actual_value_ != expected_value_) {                                                             \
            fprintf(stderr, "%s:%d: %s == %lld (0x%llX), expected %lld (0x%llX)\n", __FILE__, __LINE__,     \
                    #actual, actual_value_, (unsigned long long)actual_value_, expected_value_,             \
                    (unsigned long long)expected_value_);                                                   \
            test_failures++;                                                                                \
        }                                                                                                   \
    } while (0)

static inline int test_result(const char *name)
{
    if (test_failures == 0) {
        printf("%s: all checks passed\n", name);
        return EXIT_SUCCESS;
    }
    printf("%s: %d check(s) failed\n", name, test_failures);
    return EXIT_FAILURE;
}

#endif /* ORAC_TEST_H */
