/* The contact sheet of a plan (render.h): every candidate as a tile, as in the paper's fig. 12
 * for a block. Each tile is its own one-frame export of the preshaped hand at the candidate's
 * palm pose, so the hand is the same one the glTF file of that grasp would show. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/render_internal.h"

#define SHEET_CLEARANCE 0.015 /* m: the preshape's opening beyond the gap, as the planner's default */
#define SHEET_PAD 4           /* px between tiles */

hands_render_sheet_options hands_render_sheet_options_defaults(void)
{
    hands_render_sheet_options o = {256, 256, 6, HANDS_VIEW_PERSP, -1};
    return o;
}

/* Where the tile's hand goes and how it is shaped; 0 when there is no hand to show. */
static int tile_hand(const hands_render_sheet_input *in, const hands_system_postures *sys, const hands_candidate *c,
                     int chosen, hands_hand_state *hand, hands_transform *palm)
{
    if (chosen) {
        *hand = in->plan->preshape;
        *palm = c->wrist;
        return 1;
    }
    int placed = c->status != HANDS_CANDIDATE_REJECTED || c->rejected_by >= HANDS_TEST_WRIST;
    hands_structure s = placed ? c->structure : HANDS_STRUCTURE_PINCH_TI;
    hands_preshape pre;
    if (hands_plan_preshape(in->hand, sys, s, c->gap + SHEET_CLEARANCE, &pre, NULL) != HANDS_OK)
        return 0;
    *hand = pre.state;
    if (placed) {
        *palm = c->wrist;
        return 1;
    }
    return hands_plan_place(in->hand, &pre, c->center, c->pinch, c->palm, in->mode, palm, NULL) == HANDS_OK;
}

/* The render scene of one tile: the object, the table, the hand (or only the two contacts). */
static hands_status tile_scene(const hands_render_sheet_input *in, const hands_system_postures *sys,
                               const hands_candidate *c, int chosen, hands_render_scene **out, hands_error *err)
{
    hands_timeline *t = NULL;
    hands_status st = hands_timeline_create(1, 30, &t, err);
    if (st != HANDS_OK)
        return st;
    hands_timeline_frame *f = &t->frames[0];
    hands_arm_state rest = hands_arm_state_rest(in->arm);
    memcpy(f->arm, rest.q, sizeof f->arm);
    int has_hand = tile_hand(in, sys, c, chosen, &f->hand, &f->palm);
    if (!has_hand)
        hands_hand_state_rest(in->hand, &f->hand);
    f->object = hands_transform_identity();
    hands_export_input ex = {t, in->hand, in->arm, in->object, in->support};
    st = hands_render_scene_from_export(&ex, out, err);
    hands_timeline_destroy(t);
    if (st != HANDS_OK)
        return st;
    hands_render_scene_hide(*out, HANDS_RENDER_ARM, true);
    hands_render_scene_hide(*out, HANDS_RENDER_HAND, !has_hand);
    hands_vec3 pts[2] = {c->thumb_point, c->finger_point};
    return hands_render_scene_set_contacts(*out, pts, 2, err);
}

/* The tile's two caption lines. */
static void captions(const hands_render_sheet_input *in, const hands_candidate *c, int chosen, char *l1, char *l2,
                     size_t n)
{
    const hands_environment *env = in->parts && c->part >= 0 && c->part < in->part_count ? &in->parts[c->part].env : NULL;
    if (env && c->thumb_surface >= 0 && c->thumb_surface < env->surface_count && c->finger_surface >= 0 &&
        c->finger_surface < env->surface_count)
        snprintf(l1, n, "#%d %s %s/%s%s", c->index, hands_candidate_family_name(c->family),
                 env->surfaces[c->thumb_surface].name, env->surfaces[c->finger_surface].name, chosen ? " chosen" : "");
    else
        snprintf(l1, n, "#%d %s%s", c->index, hands_candidate_family_name(c->family), chosen ? "  chosen" : "");
    if (c->status == HANDS_CANDIDATE_FEASIBLE)
        snprintf(l2, n, "rank %d %s cost %.3f", c->rank, hands_structure_name(c->structure), c->cost);
    else if (c->status == HANDS_CANDIDATE_UNTESTED)
        snprintf(l2, n, "untested %s", hands_structure_name(c->structure));
    else
        snprintf(l2, n, "rejected: %s", hands_plan_test_name(c->rejected_by));
}

static void blit(unsigned char *dst, int dw, const unsigned char *src, int w, int h, int x, int y)
{
    for (int r = 0; r < h; r++)
        memcpy(dst + 3 * ((size_t)(y + r) * dw + x), src + 3 * (size_t)r * w, 3 * (size_t)w);
}

/* A frame around the chosen tile. */
static void frame(unsigned char *rgb, int w, int h)
{
    static const unsigned char col[3] = {30, 160, 90};
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (x < 4 || y < 4 || x >= w - 4 || y >= h - 4)
                memcpy(rgb + 3 * ((size_t)y * w + x), col, 3);
}

static hands_status draw_tile(hands_renderer *r, const hands_render_sheet_input *in, const hands_render_scene *s,
                              const hands_render_options *base, int i, unsigned char *tile, hands_error *err)
{
    const hands_candidate *c = &in->plan->candidates[i];
    int chosen = in->plan->chosen == i && c->status == HANDS_CANDIDATE_FEASIBLE;
    hands_render_options o = *base;
    o.grey = c->status == HANDS_CANDIDATE_REJECTED ? 0.8 : 0;
    hands_status st = hands_render_image(r, s, &o, 0, tile, err);
    if (st != HANDS_OK)
        return st;
    char l1[64], l2[64];
    captions(in, c, chosen, l1, l2, sizeof l1);
    static const unsigned char ink[3] = {250, 250, 250}, plate[3] = {40, 44, 52}, red[3] = {255, 150, 140};
    int scale = o.width >= 320 ? 2 : 1;
    rs_text(tile, o.width, o.height, 6 * scale, 6 * scale, scale, l1, ink, plate);
    rs_text(tile, o.width, o.height, 6 * scale, o.height - 13 * scale, scale, l2,
            c->status == HANDS_CANDIDATE_REJECTED ? red : ink, plate);
    if (chosen)
        frame(tile, o.width, o.height);
    return HANDS_OK;
}

/* Every tile's scene, and the box around all their hands and the object, so that every tile
 * has the same camera and the tiles compare at a glance. */
static hands_status tile_scenes(const hands_render_sheet_input *in, const hands_system_postures *sys,
                                hands_render_scene **scenes, hands_render_options *base, hands_error *err)
{
    int any = 0;
    for (int i = 0; i < in->plan->count; i++) {
        const hands_candidate *c = &in->plan->candidates[i];
        int chosen = in->plan->chosen == i && c->status == HANDS_CANDIDATE_FEASIBLE;
        hands_status st = tile_scene(in, sys, c, chosen, &scenes[i], err);
        if (st != HANDS_OK)
            return st;
        for (int p = 0; p < 2; p++) {
            double lo[3], hi[3];
            if (hands_render_scene_part_bounds(scenes[i], p ? HANDS_RENDER_OBJECT : HANDS_RENDER_HAND, 0, lo, hi,
                                               NULL) != HANDS_OK)
                continue;
            for (int k = 0; k < 3; k++) {
                base->box_lo[k] = any && base->box_lo[k] < lo[k] ? base->box_lo[k] : lo[k];
                base->box_hi[k] = any && base->box_hi[k] > hi[k] ? base->box_hi[k] : hi[k];
            }
            any = 1;
        }
    }
    /* a hand placed far off (a rejected one under the table) must not shrink every tile: frame at
     * most half a hand length around the object */
    double reach = 0.5 * hands_hand_model_spec(in->hand)->hand_length, lo[3], hi[3];
    if (hands_render_scene_part_bounds(scenes[0], HANDS_RENDER_OBJECT, 0, lo, hi, NULL) == HANDS_OK)
        for (int k = 0; k < 3; k++) {
            base->box_lo[k] = fmax(base->box_lo[k], lo[k] - reach);
            base->box_hi[k] = fmin(base->box_hi[k], hi[k] + reach);
        }
    base->use_box = any;
    return HANDS_OK;
}

static hands_status check(const hands_render_sheet_input *in, const hands_render_sheet_options *o, hands_error *err)
{
    if (!in || !in->plan || !in->hand || !in->arm || !in->object || !o)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "sheet: NULL plan, hand, arm, object or options");
    if (o->tile_width < 64 || o->tile_height < 64 || o->tile_width > 2048 || o->tile_height > 2048 || o->columns < 1)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "sheet: tiles %d x %d (64 .. 2048), %d columns",
                           o->tile_width, o->tile_height, o->columns);
    if (in->plan->count < 1 || in->plan->count > HANDS_CANDIDATE_MAX)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "sheet: the plan has %d candidates", in->plan->count);
    return HANDS_OK;
}

hands_status hands_render_plan_sheet(hands_renderer *r, const hands_render_sheet_input *in,
                                     const hands_render_sheet_options *o, unsigned char **rgb, int *width,
                                     int *height, int *tiles, hands_error *err)
{
    hands_status st = check(in, o, err);
    if (st != HANDS_OK || !rgb || !width || !height)
        return st != HANDS_OK ? st : hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "sheet: NULL output");
    hands_system_postures own;
    const hands_system_postures *sys = in->postures;
    if (!sys && (st = hands_system_postures_compute(in->hand, &own, err)) != HANDS_OK)
        return st;
    sys = sys ? sys : &own;
    int n = in->plan->count, cols = n < o->columns ? n : o->columns, rows = (n + cols - 1) / cols;
    int w = cols * o->tile_width + (cols + 1) * SHEET_PAD, h = rows * o->tile_height + (rows + 1) * SHEET_PAD;
    unsigned char *sheet = malloc(3 * (size_t)w * (size_t)h), *tile = malloc(3 * (size_t)o->tile_width * o->tile_height);
    if (!sheet || !tile) {
        free(sheet), free(tile);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "sheet: no memory for %d x %d px", w, h);
    }
    memset(sheet, 72, 3 * (size_t)w * (size_t)h);
    hands_render_options base = hands_render_options_defaults();
    base.width = o->tile_width, base.height = o->tile_height;
    base.views[0] = o->view, base.labels = false, base.contacts = true, base.samples = o->samples;
    hands_render_scene **scenes = calloc((size_t)n, sizeof *scenes);
    st = scenes ? tile_scenes(in, sys, scenes, &base, err) : hands__fail(err, HANDS_ERR_NO_MEMORY, "sheet: no memory");
    int drawn = 0;
    for (int i = 0; i < n && st == HANDS_OK; i++) {
        st = draw_tile(r, in, scenes[i], &base, i, tile, err);
        if (st == HANDS_OK)
            blit(sheet, w, tile, o->tile_width, o->tile_height, SHEET_PAD + (i % cols) * (o->tile_width + SHEET_PAD),
                 SHEET_PAD + (i / cols) * (o->tile_height + SHEET_PAD));
        drawn += st == HANDS_OK;
    }
    for (int i = 0; scenes && i < n; i++)
        hands_render_scene_destroy(scenes[i]);
    free(scenes);
    free(tile);
    if (st != HANDS_OK) {
        free(sheet);
        return st;
    }
    *rgb = sheet, *width = w, *height = h;
    if (tiles)
        *tiles = drawn;
    return HANDS_OK;
}
