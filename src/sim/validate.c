/* Grasp validation (validate.h): the object's mass properties, every link's contact and
 * penetration (and from them the contacts when asked to measure them), the six-direction hold
 * test and the quality of the contacts. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/body.h"
#include "hands/validate.h"
#include "sim/mjcf.h"

hands_validate_options hands_validate_options_defaults(void)
{
    hands_validate_options o;
    memset(&o, 0, sizeof o);
    o.sim = hands_sim_options_defaults();
    o.quality = hands_quality_options_defaults();
    o.contact_tolerance = 0.0005;
    o.simulate = true;
    return o;
}

/* a body has at most one link per joint, and one palm */
_Static_assert(HANDS_HAND_DOF + 1 <= HANDS_VALIDATE_MAX_LINKS, "room for every link and the palm");

/* The hand's links and palm at the grasp, each measured against the object: into v->links, and
 * each one's query result into res. */
static hands_status measure_links(const hands_validate_input *in, const hands_bvh *tree, double tolerance,
                                  hands_validation *v, hands_capsule_result *res, hands_error *err)
{
    hands_body b;
    hands_status st = hands_body_of_hand(in->hand, in->state, &in->palm_pose, &b, err);
    v->link_count = 0;
    for (int k = 0; st == HANDS_OK && k < b.count; k++) {
        const hands_body_part *p = &b.part[k];
        int palm = p->kind == HANDS_BODY_PALM;
        if (p->kind != HANDS_BODY_LINK && !palm)
            continue;
        int i = v->link_count++;
        hands_capsule cap = hands_body_part_query_capsule(p);
        if ((st = hands_mesh_capsule_query(tree, &cap, &res[i], err)) != HANDS_OK)
            break;
        v->links[i] = (hands_validation_link){palm ? -1 : p->digit, palm ? -1 : p->link,
                                              res[i].distance <= tolerance, res[i].depth};
    }
    return st;
}

hands_status hands_grasp_validate(const hands_validate_input *in, const hands_validate_options *opts,
                                  hands_validation *out, hands_error *err)
{
    double t0 = sim__now();
    hands_validate_options o = opts ? *opts : hands_validate_options_defaults();
    if (!in || !out || !in->hand || !in->state || !in->object)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "validate: NULL argument");
    if (in->contact_count < HANDS_VALIDATE_MEASURE)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "validate: contact_count %d is negative",
                           in->contact_count);
    if (in->contact_count > 0 && (!in->contact_points || !in->contact_normals))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "validate: %d contacts but no points or normals",
                           in->contact_count);
    if (in->contact_count > HANDS_QUALITY_MAX_CONTACTS)
        return hands__fail(err, HANDS_ERR_LIMIT, "validate: %d contacts, more than %d", in->contact_count,
                           HANDS_QUALITY_MAX_CONTACTS);
    if (!(o.contact_tolerance >= 0 && o.contact_tolerance < 0.01))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "validate: contact_tolerance %g m must lie in [0, 0.01)",
                           o.contact_tolerance);
    if (!isfinite(in->max_penetration))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "validate: max_penetration is not finite");

    hands_mass_options mo = hands_mass_options_defaults();
    mo.density = in->density, mo.mass = in->mass;
    hands_mass_properties mp;
    hands_status st = hands_mesh_mass_properties(in->object, &mo, &mp, err);
    if (st != HANDS_OK)
        return st;

    /* every link measured on a tree of the object; the contacts and the penetration given, or
     * those measures */
    hands_validation v;
    memset(&v, 0, sizeof v);
    hands_capsule_result res[HANDS_VALIDATE_MAX_LINKS];
    hands_vec3 found_points[HANDS_VALIDATE_MAX_LINKS], found_normals[HANDS_VALIDATE_MAX_LINKS];
    int count = in->contact_count;
    const hands_vec3 *points = in->contact_points, *outward = in->contact_normals;
    double depth = in->max_penetration;
    hands_bvh *own = NULL;
    const hands_bvh *tree = in->object_tree;
    if (!tree && (st = hands_bvh_build(in->object, NULL, &own, err)) != HANDS_OK)
        return st;
    tree = own ? own : tree;
    st = measure_links(in, tree, o.contact_tolerance, &v, res, err);
    if (st != HANDS_OK) {
        hands_bvh_destroy(own);
        return st;
    }
    if (count < 0) {
        count = 0;
        for (int i = 0; i < v.link_count; i++)
            if (v.links[i].contacts)
                found_points[count] = res[i].mesh_point, found_normals[count++] = res[i].normal;
        points = found_points, outward = found_normals;
    }
    if (depth < 0) {
        depth = 0;
        for (int i = 0; i < v.link_count; i++)
            depth = fmax(depth, v.links[i].penetration);
    }

    if (o.simulate) { /* on the same tree */
        hands_sim_input si = {in->hand, in->state, in->palm_pose, in->arm, in->object, mp.mass, in->friction, tree};
        st = hands_sim_hold_test(&si, &o.sim, &v.sim, err);
    } else if (!(in->friction > 0) || !isfinite(in->friction)) {
        st = hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "validate: friction %g must be finite and > 0", in->friction);
    }
    hands_bvh_destroy(own);
    if (st != HANDS_OK)
        return st;

    /* the quality: inward normals; GraspIt!'s torque scale, the object's largest radius */
    hands_vec3 *inward = NULL;
    hands_vec3 small[HANDS_VALIDATE_MAX_LINKS];
    if (count > HANDS_VALIDATE_MAX_LINKS) {
        if (!(inward = malloc(sizeof *inward * (size_t)count)))
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "validate: no memory for %d contacts", count);
    } else {
        inward = small;
    }
    for (int i = 0; i < count; i++)
        inward[i] = (hands_vec3){-outward[i].x, -outward[i].y, -outward[i].z};
    hands_quality_options qo = o.quality;
    qo.friction = in->friction;
    if (qo.torque_scale == 0)
        qo.torque_scale = hands_mesh_radius(in->object, mp.center_of_mass);
    hands_quality_input qi = {count, points, inward, mp.center_of_mass, NULL, 0};
    st = hands_quality_evaluate(&qi, &qo, &v.quality, err);
    if (inward != small)
        free(inward);
    if (st != HANDS_OK)
        return st;
    v.max_penetration = depth;
    v.contacts = count;
    v.mass = mp.mass;
    v.centre_of_mass = mp.center_of_mass;
    v.seconds = sim__now() - t0;
    *out = v;
    return HANDS_OK;
}
