/* The WebXR generic hand compiled into the library (data/generic-hand, MIT) as a hand model
 * (rig.h): the model the exporter's skin follows to 2 mm. */
#include "core/error.h"
#include "hands/rig.h"

extern const unsigned char hands__rig_right_glb[], hands__rig_left_glb[];
extern const size_t hands__rig_right_glb_size, hands__rig_left_glb_size;

hands_status hands_hand_model_create_webxr(hands_side side, hands_hand_model **out, hands_error *err)
{
    if (!out || (side != HANDS_RIGHT && side != HANDS_LEFT))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "webxr hand: NULL output or bad side");
    *out = NULL;
    int left = side == HANDS_LEFT;
    hands_rig_joints w, p;
    hands_status st = hands_rig_parse(left ? hands__rig_left_glb : hands__rig_right_glb,
                                      left ? hands__rig_left_glb_size : hands__rig_right_glb_size,
                                      left ? "webxr-generic-hand/left.glb" : "webxr-generic-hand/right.glb", &w, err);
    if (st == HANDS_OK)
        st = hands_rig_palm_frame(&w, side, &p, NULL, err);
    hands_hand_spec spec;
    if (st == HANDS_OK)
        st = hands_hand_spec_from_rig(&p, side, &spec, err);
    if (st == HANDS_OK)
        st = hands_hand_model_create_from_spec(&spec, out, err);
    return st;
}
