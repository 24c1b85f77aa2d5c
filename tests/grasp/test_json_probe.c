/* The JSON fuzz corpus as a regression test: every file of fuzz/json/ goes through the probe
 * the libFuzzer target calls (which aborts on a broken invariant). Files named ok_* must read,
 * bad_* must be refused. The first byte of each file picks the reader (json_probe.h). */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grasp/json_probe.h"

static void test_corpus(void **state)
{
    (void)state;
    DIR *d = opendir(test_source_path("fuzz/json"));
    assert_non_null(d);
    int ok = 0, bad = 0, readers[HANDS__JSON_READERS] = {0};
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", test_source_path("fuzz/json"), e->d_name);
        char *data;
        size_t size;
        assert_int_equal(hands_file_read(path, 1 << 24, &data, &size, NULL), HANDS_OK);
        hands_status st = hands__json_probe((const unsigned char *)data, size);
        if (size > 0)
            readers[hands__json_probe_reader((unsigned char)data[0])]++;
        free(data);
        if (!strncmp(e->d_name, "ok_", 3)) {
            if (st != HANDS_OK)
                fail_msg("%s should read, got %s", e->d_name, hands_status_name(st));
            ok++;
        } else if (!strncmp(e->d_name, "bad_", 4)) {
            if (st == HANDS_OK)
                fail_msg("%s should be refused", e->d_name);
            bad++;
        }
    }
    closedir(d);
    assert_true(ok >= 5 && bad >= 5);
    for (int r = 0; r < HANDS__JSON_READERS; r++)
        assert_true(readers[r] >= 2); /* every reader has seeds */
}

/* Bytes that are no document at all are refused by every reader, with a message. */
static void test_junk(void **state)
{
    (void)state;
    assert_int_equal(hands__json_probe_reader('3'), HANDS__JSON_GOALS);
    assert_int_equal(hands__json_probe_reader('0' + HANDS__JSON_READERS), HANDS__JSON_SCENE);
    assert_int_equal(hands__json_probe_reader(HANDS__JSON_READERS + 1), HANDS__JSON_HAND);
    assert_int_equal(hands__json_probe(NULL, 0), HANDS_ERR_PARSE);
    for (int r = 0; r < HANDS__JSON_READERS; r++) {
        unsigned char junk[] = {(unsigned char)('0' + r), '{', '"', 0xff, '[', 0};
        assert_int_not_equal(hands__json_probe(junk, sizeof junk), HANDS_OK);
        unsigned char empty[] = {(unsigned char)('0' + r)};
        assert_int_not_equal(hands__json_probe(empty, 1), HANDS_OK);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_corpus),
        cmocka_unit_test(test_junk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
