/* Internal: the JSON readers on untrusted bytes, shared by the libFuzzer target
 * (fuzz/fuzz_json.c) and the corpus regression test (tests/grasp/test_json_probe.c). */
#ifndef HANDS_SRC_GRASP_JSON_PROBE_H
#define HANDS_SRC_GRASP_JSON_PROBE_H

#include <stddef.h>

#include "hands/core.h"

/* The readers the probe drives, picked by the first byte of the data (the rest is the
 * document), so that one corpus reaches all of them: see hands__json_probe_reader. */
typedef enum hands__json_reader {
    HANDS__JSON_SCENE = 0, /* hands_scene_parse */
    HANDS__JSON_HAND,      /* hands_hand_model_parse */
    HANDS__JSON_ARM,       /* hands_arm_params_from_json, then hands_arm_model_create */
    HANDS__JSON_GOALS,     /* hands_goal_base_parse onto the built-in goals */
    HANDS__JSON_LIBRARY,   /* the posture library file's reader (what hands_posture_library_open
                              reads from disk) */
    HANDS__JSON_RIG,       /* hands_rig_parse (glTF binary or JSON, joint lists), then
                              hands_rig_palm_frame on both sides */
    HANDS__JSON_READERS
} hands__json_reader;

/* The reader a first byte picks: a digit '0'.. by its value, any other byte by its code, both
 * modulo HANDS__JSON_READERS (so seeds stay readable text and mutations reach every reader). */
hands__json_reader hands__json_probe_reader(unsigned char first);

/* Reads data[1..size) with the reader data[0] picks. A failure must come with its status in
 * the error and a message naming the document; a success must survive a round trip (written
 * back to JSON, the text reads again) where the reader has a writer. A broken invariant is a bug
 * and calls abort(). Returns the reader's status (HANDS_ERR_PARSE for empty data). */
hands_status hands__json_probe(const unsigned char *data, size_t size);

#endif
