#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef HANDS_TEST_COUNT_ALLOCATIONS
/* The link maps the library's calls to these (--wrap); the counter is atomic because the thread
 * tests allocate from several threads. */
static _Atomic long allocations;
void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void *__real_aligned_alloc(size_t align, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
void *__wrap_aligned_alloc(size_t align, size_t n);
void *__wrap_malloc(size_t n)
{
    allocations++;
    return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t size)
{
    allocations++;
    return __real_calloc(n, size);
}
void *__wrap_realloc(void *p, size_t n)
{
    allocations++;
    return __real_realloc(p, n);
}
void *__wrap_aligned_alloc(size_t align, size_t n)
{
    allocations++;
    return __real_aligned_alloc(align, n);
}
long test_allocations(void) { return allocations; }
#else
long test_allocations(void) { return -1; }
#endif

void test_rng_seed(test_rng *r, uint64_t seed) { r->s = seed ? seed : 0x9E3779B97F4A7C15ull; }

double test_rng_uniform(test_rng *r, double lo, double hi)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    uint64_t x = r->s * 2685821657736338717ull;
    return lo + (hi - lo) * ((double)(x >> 11) / 9007199254740992.0);
}

hands_vec3 test_rng_point(test_rng *r, hands_vec3 lo, hands_vec3 hi, double margin)
{
    hands_vec3 p = {test_rng_uniform(r, lo.x - margin, hi.x + margin), test_rng_uniform(r, lo.y - margin, hi.y + margin),
                    test_rng_uniform(r, lo.z - margin, hi.z + margin)};
    return p;
}

hands_hand_model *test_hand_model(hands_side side)
{
    hands_hand_params p = hands_hand_params_defaults();
    p.side = side;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
    return m;
}

double test_dist(hands_vec3 a, hands_vec3 b)
{
    return sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

void test_assert_near(double a, double b, double tol, const char *sa, const char *sb,
                      const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s = %.12g, %s = %.12g, differ by %.3g > %.3g\n", sa, a, sb, b,
                       fabs(a - b), tol);
        _fail(file, line);
    }
}

const char *test_source_path(const char *relative)
{
    static char buf[4096];
    const char *root = getenv("HANDS_SOURCE_DIR");
    snprintf(buf, sizeof buf, "%s/%s", root ? root : ".", relative);
    return buf;
}

const char *test_temp_dir(void)
{
    static char buf[256];
    const char *base = getenv("TMPDIR");
    snprintf(buf, sizeof buf, "%s/hands-test-XXXXXX", base ? base : "/tmp");
    return mkdtemp(buf);
}
