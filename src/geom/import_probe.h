/* Internal: the whole import pipeline on untrusted bytes, shared by the libFuzzer target
 * (fuzz/fuzz_import.c) and the corpus regression test (tests/geom/test_import_probe.c). */
#ifndef HANDS_SRC_GEOM_IMPORT_PROBE_H
#define HANDS_SRC_GEOM_IMPORT_PROBE_H

#include <stddef.h>

#include "hands/mesh.h"

/* The format hint the probe uses for data: guessed from the content, else picked by the first
 * byte from a short list (so that mutated bytes reach every loader). Never NULL. */
const char *hands__probe_hint(const unsigned char *data, size_t size);

/* Imports data[0..size) from memory (hint as above, a triangle limit of 100,000), computes its
 * topology, its index (with point and capsule queries checked against brute force) and mass
 * properties, and checks every invariant a successful result must satisfy
 * (indices in range, finite coordinates, parts covering the triangles, the report agreeing with
 * the mesh, positive volume, a symmetric inertia tensor obeying the triangle inequality, ...).
 * A failed import must come with a message naming the data. A broken invariant is a bug and
 * calls abort(), which the fuzzer and the test both catch. Returns the first failure (import,
 * then mass properties) or HANDS_OK. */
hands_status hands__import_probe(const unsigned char *data, size_t size);

#endif
