/* The motion timeline (timeline.h): a frame array with phases and contacts beside it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "hands/timeline.h"

static const char *const PHASE_NAMES[] = {"approach", "preshape", "close", "hold", "lift", "place"};

hands_status hands_timeline_create(int frame_count, double fps, hands_timeline **out, hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline: NULL output");
    if (frame_count < 1 || frame_count > HANDS_TIMELINE_MAX_FRAMES)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline: frame_count %d is outside 1 .. %d",
                           frame_count, HANDS_TIMELINE_MAX_FRAMES);
    if (!isfinite(fps) || fps <= 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline: fps %g is not a positive number", fps);
    hands_timeline *t = calloc(1, sizeof *t);
    hands_timeline_frame *f = t ? calloc((size_t)frame_count, sizeof *f) : NULL;
    if (!f) {
        free(t);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "timeline: no memory for %d frames", frame_count);
    }
    for (int i = 0; i < frame_count; i++) {
        f[i].time = i / fps;
        f[i].palm = hands_transform_identity();
        f[i].object = hands_transform_identity();
    }
    t->fps = fps;
    t->frame_count = frame_count;
    t->frames = f;
    *out = t;
    return HANDS_OK;
}

void hands_timeline_destroy(hands_timeline *timeline)
{
    if (!timeline)
        return;
    free(timeline->frames);
    free(timeline);
}

double hands_timeline_duration(const hands_timeline *timeline)
{
    if (!timeline || timeline->frame_count < 1)
        return 0;
    return timeline->frames[timeline->frame_count - 1].time - timeline->frames[0].time;
}

static int known_phase(const char *name)
{
    for (size_t i = 0; i < sizeof PHASE_NAMES / sizeof PHASE_NAMES[0]; i++)
        if (!strcmp(name, PHASE_NAMES[i]))
            return 1;
    return 0;
}

hands_status hands_timeline_add_phase(hands_timeline *timeline, const char *name, double start, double end,
                                      hands_error *err)
{
    if (!timeline || !name)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline phase: NULL argument");
    if (!known_phase(name))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "timeline phase '%s': not one of approach, preshape, close, hold, lift, place", name);
    if (!isfinite(start) || !isfinite(end) || start < 0 || end < start)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline phase '%s': bad interval [%g, %g] s", name,
                           start, end);
    if (timeline->phase_count == HANDS_TIMELINE_MAX_PHASES)
        return hands__fail(err, HANDS_ERR_LIMIT, "timeline phase '%s': already %d phases", name,
                           HANDS_TIMELINE_MAX_PHASES);
    hands_timeline_phase *p = &timeline->phases[timeline->phase_count++];
    memset(p, 0, sizeof *p);
    strncpy(p->name, name, HANDS_PHASE_NAME_MAX - 1);
    p->start = start;
    p->end = end;
    return HANDS_OK;
}

const hands_timeline_phase *hands_timeline_find_phase(const hands_timeline *timeline, const char *name)
{
    if (!timeline || !name)
        return NULL;
    for (int i = 0; i < timeline->phase_count; i++)
        if (!strcmp(timeline->phases[i].name, name))
            return &timeline->phases[i];
    return NULL;
}

static int vec_finite(hands_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

hands_status hands_timeline_add_contact(hands_timeline *timeline, const hands_timeline_contact *contact,
                                        hands_error *err)
{
    if (!timeline || !contact)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline contact: NULL argument");
    if (contact->digit < -1 || contact->digit >= HANDS_FINGER_COUNT)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline contact: digit %d is outside -1 .. 4",
                           contact->digit);
    if (!vec_finite(contact->point) || !vec_finite(contact->normal) || !isfinite(contact->depth))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline contact: non-finite point, normal or depth");
    if (timeline->contact_count == HANDS_TIMELINE_MAX_CONTACTS)
        return hands__fail(err, HANDS_ERR_LIMIT, "timeline contact: already %d contacts", HANDS_TIMELINE_MAX_CONTACTS);
    timeline->contacts[timeline->contact_count++] = *contact;
    return HANDS_OK;
}

/* "" when pose is finite with a unit quaternion, else the part at fault. */
static const char *pose_fault(const hands_transform *t)
{
    const hands_quat *q = &t->rot;
    if (!isfinite(q->w) || !isfinite(q->x) || !isfinite(q->y) || !isfinite(q->z))
        return "rot";
    if (fabs(q->w * q->w + q->x * q->x + q->y * q->y + q->z * q->z - 1) > 1e-6)
        return "rot (not a unit quaternion)";
    return vec_finite(t->pos) ? "" : "pos";
}

static hands_status check_frame(const hands_timeline_frame *f, int i, hands_error *err)
{
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        if (!isfinite(f->arm[j]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline frame %d: arm[%d] is not finite", i, j);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        if (!isfinite(f->hand.q[j]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline frame %d: hand.q[%d] is not finite", i, j);
    const char *bad = pose_fault(&f->palm);
    if (*bad)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline frame %d: palm.%s", i, bad);
    bad = pose_fault(&f->object);
    if (*bad)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline frame %d: object.%s", i, bad);
    if (!isfinite(f->aperture))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline frame %d: aperture is not finite", i);
    return HANDS_OK;
}

hands_status hands_timeline_validate(const hands_timeline *timeline, hands_error *err)
{
    if (!timeline || !timeline->frames)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline: NULL");
    if (!isfinite(timeline->fps) || timeline->fps <= 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline: fps %g is not positive", timeline->fps);
    if (timeline->frame_count < 1)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "timeline: no frames");
    for (int i = 0; i < timeline->frame_count; i++) {
        const hands_timeline_frame *f = &timeline->frames[i];
        if (!isfinite(f->time) || f->time < 0 || (i > 0 && f->time <= timeline->frames[i - 1].time))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "timeline frame %d: time %g s is not after the previous frame's", i, f->time);
        hands_status st = check_frame(f, i, err);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}
