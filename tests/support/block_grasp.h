/* The simulation tests' shared scene: a 5 cm block held by a five-finger palmar grasp, built
 * with the digit IK (four finger pads on its distal face, the thumb on its proximal one), the
 * palm turned 30 degrees about the vertical and facing down so that world and palm axes differ. */
#ifndef HANDS_TEST_BLOCK_GRASP_H
#define HANDS_TEST_BLOCK_GRASP_H

#include "hands/body.h"
#include "hands/query.h"
#include "hands/hand.h"
#include "hands/mesh.h"

#define TEST_BLOCK_HALF 0.025 /* the block's half size, m */

/* The block's centre in the palm frame, m. */
extern const hands_vec3 test_block_centre;

typedef struct test_block_grasp {
    hands_hand_model *hand;    /* the default right hand */
    hands_transform palm;      /* palm frame -> world */
    hands_hand_state grasp;    /* five digits on the block, each 0.1 mm into it */
    hands_hand_state one_side; /* the fingers as in the grasp, the thumb at rest, clear of it */
    hands_mesh *block;         /* world */
    hands_bvh *tree;           /* its query index */
    hands_shape box;           /* the same block as a shape, world */
} test_block_grasp;

/* cmocka group setup and teardown: *state a test_block_grasp made on the heap (the test fails
 * if anything does not build), then freed. */
int test_block_grasp_setup(void **state);
int test_block_grasp_teardown(void **state);

/* The block whose centre is c in the palm frame `palm`, turned with it, as a mesh (world). */
hands_mesh *test_block_at(hands_transform palm, hands_vec3 c);

#endif
