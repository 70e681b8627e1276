/* Shared pieces of the initial-parameterization tests (test_init.c, test_models_init.c): the
 * stages up to srm_param_init on one mesh, and the checks of issue 4 that hold for every mesh.
 * Header-only. */
#ifndef TEST_INIT_UTIL_H
#define TEST_INIT_UTIL_H

#include "testutil.h"

#include "base/base.h"
#include "param/param.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct tiu_run {
    srm_mesh mesh;
    srm_topo topo;
    srm_tiling tiling;
    srm_base base;
    srm_atlas atlas;
    srm_mvp mvp;
    srm_uv *uv;
    srm_param_init_stats stats;
} tiu_run;

/* Loads and cleans spec (a built-in model or a file), chartifies with n seeds and initializes. */
static inline void tiu_run_init_h(tiu_run *r, const char *spec, uint32_t n, uint64_t seed,
                                  double h);

static inline void tiu_run_init(tiu_run *r, const char *spec, uint32_t n, uint64_t seed)
{
    tiu_run_init_h(r, spec, n, seed, 1.0);
}

/* The same with the chart shape parameter h (DESIGN §5.1). */
static inline void tiu_run_init_h(tiu_run *r, const char *spec, uint32_t n, uint64_t seed, double h)
{
    memset(r, 0, sizeof *r);
    srm_error err;
    if (srm_load_mesh(spec, &r->mesh, NULL, &err) != SRM_OK)
        fail_msg("load %s: %s", spec, err.message);
    SRM_ASSERT_OK(srm_mesh_clean(&r->mesh, NULL, NULL, &err));
    SRM_ASSERT_OK(srm_topo_build(&r->topo, r->mesh.triangles, r->mesh.face_count,
                                 r->mesh.vertex_count, &err));
    srm_chart_options o;
    srm_chart_options_default(&o);
    o.base_vertices = n;
    o.seed = seed;
    if (srm_chart_tile(&r->topo, r->mesh.positions, &o, &r->tiling, NULL, &err) != SRM_OK)
        fail_msg("tile %s N=%u: %s", spec, n, err.message);
    if (srm_base_build(&r->mesh, &r->topo, &r->tiling, &r->base, &err) != SRM_OK)
        fail_msg("base %s N=%u: %s", spec, n, err.message);
    srm_chart_params params;
    srm_chart_params_default(&params);
    params.h = h;
    SRM_ASSERT_OK(srm_atlas_build(&r->atlas, &r->base.topo, &params, &err));
    SRM_ASSERT_OK(srm_mvp_build(&r->mvp, &r->topo, r->mesh.positions, &err));
    r->uv = malloc((r->mesh.vertex_count + 1) * sizeof *r->uv);
    assert_non_null(r->uv);
    srm_status st = srm_param_init(&r->topo, r->mesh.positions, &r->mvp, &r->tiling, &r->base,
                                   &r->atlas, r->uv, &r->stats, &err);
    if (st != SRM_OK) fail_msg("init %s N=%u: %s", spec, n, err.message);
}

static inline void tiu_run_free(tiu_run *r)
{
    free(r->uv);
    srm_mvp_free(&r->mvp);
    srm_atlas_free(&r->atlas);
    srm_base_free(&r->base);
    srm_tiling_free(&r->tiling);
    srm_topo_free(&r->topo);
    srm_mesh_free(&r->mesh);
}

/* Every used vertex has a valid u, in the closed star of its own tile's base vertex. */
static inline void tiu_check_valid(const tiu_run *r)
{
    uint32_t first;
    uint32_t bad = srm_param_count_invalid(&r->topo, r->base.topo.face_count, r->uv, 1e-12, &first);
    if (bad) fail_msg("%u vertices have an invalid u (first: vertex %u)", bad, first);
    for (uint32_t v = 0; v < r->topo.vertex_count; v++) {
        if (r->topo.out[v] == SRM_NONE) continue;
        srm_uv in;
        if (!srm_atlas_uv_in_star(&r->atlas, r->tiling.label[v], r->uv + v, 1e-12, &in))
            fail_msg("vertex %u of tile %u has u outside its tile's star", v, r->tiling.label[v]);
    }
}

/* Tile corners land on base face barycenters. For every base face F whose corner triangle's three
 * vertices are off the surface boundary and at no other corner triangle (so that the corner is
 * theirs alone), their u lie in the closure of F and the triangle they span in F's barycentric
 * plane contains c(F) = (1/3, 1/3, 1/3). Returns the number of such faces; *misplaced gets
 * the number of them that fail. A corner fails when the tile's loop meets two corner vertices
 * in the wrong angular order (a convoluted tile boundary): the angles must increase along the
 * loop, so one of the two is moved off its barycenter (init.c, make_increasing). */
static inline uint32_t tiu_check_corners(const tiu_run *r, uint32_t *misplaced)
{
    uint32_t nf = r->base.topo.face_count, eligible = 0;
    *misplaced = 0;
    uint32_t *at = calloc(r->topo.vertex_count + 1, sizeof *at);
    assert_non_null(at);
    for (uint32_t F = 0; F < nf; F++)
        for (int k = 0; k < 3; k++)
            at[r->topo.tri[3 * (size_t)r->base.corner_face[F] + k]]++;
    for (uint32_t F = 0; F < nf; F++) {
        const uint32_t *v = r->topo.tri + 3 * (size_t)r->base.corner_face[F];
        bool alone = true;
        for (int k = 0; k < 3; k++)
            alone = alone && at[v[k]] == 1 && !srm_topo_is_boundary_vertex(&r->topo, v[k]);
        if (!alone) continue;
        eligible++;
        srm_uv in[3];
        bool inside = true;
        for (int k = 0; k < 3; k++) inside = inside && srm_uv_in_face(r->atlas.tri, r->uv + v[k], F, 1e-9, in + k);
        if (!inside) {
            (*misplaced)++;
            continue;
        }
        /* barycentric coordinates of c(F) in the triangle of the three points (using (β1, β2)) */
        double ax = in[0].bary[1], ay = in[0].bary[2], bx = in[1].bary[1], by = in[1].bary[2];
        double cx = in[2].bary[1], cy = in[2].bary[2], px = 1.0 / 3.0, py = 1.0 / 3.0;
        double d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
        double l1 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) / d;
        double l2 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) / d;
        double l3 = 1.0 - l1 - l2;
        *misplaced += !(d > 0.0 && l1 > 0.0 && l2 > 0.0 && l3 > 0.0);
    }
    free(at);
    return eligible;
}

/* No input triangle of a tile is flipped in its tile's chart, and none is degenerate except the
 * boundary ears (three surface-boundary vertices of one tile: they all lie on the base boundary,
 * a straight line in the chart). */
static inline void tiu_check_tile_flips(const tiu_run *r, const char *what)
{
    uint32_t ears = 0;
    for (uint32_t f = 0; f < r->topo.face_count; f++) {
        const uint32_t *v = r->topo.tri + 3 * (size_t)f;
        uint32_t b = r->tiling.label[v[0]];
        if (r->tiling.label[v[1]] != b || r->tiling.label[v[2]] != b) continue;
        bool ear = true;
        for (int k = 0; k < 3; k++)
            ear = ear && srm_topo_is_boundary_vertex(&r->topo, v[k]);
        ears += ear;
    }
    srm_flip_count c;
    srm_param_count_flips(&r->topo, &r->atlas, r->uv, r->tiling.label, &c, NULL, NULL);
    if (c.flipped || c.degenerate > ears)
        fail_msg("%s: %llu flipped and %llu degenerate (%u boundary ears) of %llu tile triangles "
                 "in their tile's "
                 "chart",
                 what, (unsigned long long)c.flipped, (unsigned long long)c.degenerate, ears,
                 (unsigned long long)c.triangles);
    assert_int_equal(r->stats.boundary_ears, ears);
    assert_true(c.triangles > 0);
}

#endif
