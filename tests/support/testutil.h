/* Shared helpers for the cmocka tests. */
#ifndef HANDS_TESTUTIL_H
#define HANDS_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "hands/hand.h"

/* Deterministic xorshift64* random numbers, so failures reproduce. */
typedef struct test_rng {
    uint64_t s;
} test_rng;

void test_rng_seed(test_rng *r, uint64_t seed);
double test_rng_uniform(test_rng *r, double lo, double hi);

/* A point uniform in the box [lo - margin, hi + margin] (m). */
hands_vec3 test_rng_point(test_rng *r, hands_vec3 lo, hands_vec3 hi, double margin);

/* The default hand model of one side (fails the test if it does not build). */
hands_hand_model *test_hand_model(hands_side side);

/* |a - b| (m). */
double test_dist(hands_vec3 a, hands_vec3 b);

/* Allocations the library has made so far (malloc, calloc, realloc, aligned_alloc calls from
 * statically linked code), or -1 where the link cannot count them. */
long test_allocations(void);

/* Asserts that the code (a block: commas allowed) allocates nothing, where allocations can be
 * counted. */
#define assert_no_allocation(...)                                                                                  \
    do {                                                                                                           \
        long before_ = test_allocations();                                                                         \
        __VA_ARGS__;                                                                                               \
        if (before_ >= 0)                                                                                          \
            assert_int_equal(test_allocations(), before_);                                                         \
    } while (0)

/* Asserts |a - b| <= tol with a readable message. */
#define assert_near(a, b, tol) test_assert_near((a), (b), (tol), #a, #b, __FILE__, __LINE__)
void test_assert_near(double a, double b, double tol, const char *sa, const char *sb,
                      const char *file, int line);

/* A path under the source tree (HANDS_SOURCE_DIR), in a static buffer. */
const char *test_source_path(const char *relative);

/* A fresh temporary folder for one test (mkdtemp); removed by the caller if it likes. */
const char *test_temp_dir(void);

#endif
