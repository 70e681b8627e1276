/* Initial parameterization (paper §4.1, DESIGN §5.4; tests of issue 4) on the built-in surfaces:
 * every used vertex gets a valid u in its own tile's star, tile corners land on the base face
 * barycenters, no triangle is flipped or degenerate in its tile's chart, surface-boundary vertices
 * land on base boundary edges, and the result does not depend on the thread count. Plus the
 * bijectivity counters on a hand-made parameterization with known flips. */
#include "test_init_util.h"

#include "core/procedural.h"
#include "sample/refine.h"
#include "sample/resample.h"

#include <omp.h>

static void check_surface(const char *spec, uint32_t n, uint64_t seed)
{
    tiu_run r;
    tiu_run_init(&r, spec, n, seed);
    tiu_check_valid(&r);
    uint32_t misplaced, eligible = tiu_check_corners(&r, &misplaced);
    assert_int_equal(misplaced, 0);
    /* most corners belong to their triangle's vertices alone on these meshes */
    assert_true(2 * eligible >= r.base.topo.face_count);
    tiu_check_tile_flips(&r, spec);
    assert_int_equal(r.stats.tiles, r.tiling.tile_count);
    assert_int_equal(r.stats.unmatched_vertices, 0);
    assert_int_equal(r.stats.tangled_tiles, 0);
    assert_int_equal(r.stats.outside_values, 0);
    tiu_run_free(&r);
}

static void test_icosphere(void **state)
{
    (void)state;
    check_surface("@icosphere", 12, 1);
    check_surface("@icosphere", 30, 2);
}

static void test_torus(void **state)
{
    (void)state;
    check_surface("@torus", 30, 1);
}

static void test_genus2(void **state)
{
    (void)state;
    check_surface("@genus:2", 30, 1);
}

static void test_disk(void **state)
{
    (void)state;
    check_surface("@disk", 12, 1);
    check_surface("@disk", 30, 3);
}

/* The same invariants for other chart shapes: h = 0 (the polar map) and h = ½. A corner may
 * leave its barycenter only where a tile's loop meets two corners in the wrong angular order
 * (init.c, make_increasing; test_models_init allows 1 %): none on the flat disk, whose tiles
 * are the paper's Euclidean ones, at most one on the torus, whose tiles follow its uneven
 * curvature (srm_chart_options.density; measured: one, the same tiling for both h). */
static void test_other_h(void **state)
{
    (void)state;
    const double hs[2] = {0.0, 0.5};
    const char *specs[2] = {"@torus", "@disk"};
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++) {
            tiu_run r;
            tiu_run_init_h(&r, specs[k], 20, 1, hs[i]);
            tiu_check_valid(&r);
            uint32_t misplaced;
            (void)tiu_check_corners(&r, &misplaced);
            print_message("%s h = %g: %u corners off their barycenter\n", specs[k], hs[i], misplaced);
            assert_true(misplaced <= (k == 0 ? 1u : 0u));
            tiu_check_tile_flips(&r, specs[k]);
            assert_int_equal(r.stats.tangled_tiles, 0);
            tiu_run_free(&r);
        }
}

/* A surface-boundary vertex lies on a base boundary edge: its coordinate of the face's corner
 * opposite that edge is 0 and the edge has no twin. Its run is ordered along the boundary. */
static void test_disk_boundary_on_base_boundary(void **state)
{
    (void)state;
    tiu_run r;
    tiu_run_init(&r, "@disk", 12, 1);
    uint32_t checked = 0;
    for (uint32_t v = 0; v < r.topo.vertex_count; v++) {
        if (!srm_topo_is_boundary_vertex(&r.topo, v)) continue;
        const srm_uv *s = r.uv + v;
        bool on_boundary_edge = false;
        for (unsigned k = 0; k < 3; k++) {
            if (s->bary[k] > 1e-12) continue;
            uint32_t he = 3 * s->face + (k + 1) % 3; /* the edge opposite corner k */
            if (r.base.topo.twin[he] == SRM_NONE) on_boundary_edge = true;
        }
        if (!on_boundary_edge)
            fail_msg("boundary vertex %u has u (%u: %g %g %g) off the base boundary", v, s->face,
                     s->bary[0], s->bary[1], s->bary[2]);
        checked++;
    }
    assert_true(checked > 0);
    assert_int_equal(r.stats.run_vertices, checked);
    tiu_run_free(&r);
}

/* The resampler (paper §3.4) finds every sample of a level-4 refinement in some chart with a
 * positive weight: the initial parameterization covers the closed surfaces. */
static void check_resample_covers(const char *spec, uint32_t n)
{
    tiu_run r;
    tiu_run_init(&r, spec, n, 1);
    srm_error err;
    srm_chart_images ci;
    srm_refinement ref;
    SRM_ASSERT_OK(srm_chart_images_build(&ci, &r.topo, &r.atlas, r.uv, &err));
    SRM_ASSERT_OK(srm_refine_build(&ref, &r.base.topo, 4, &err));
    double *out = malloc(3 * sizeof *out * ref.vertex_count);
    assert_non_null(out);
    srm_resample_stats rs;
    SRM_ASSERT_OK(
        srm_resample(&ci, &r.atlas, r.mesh.positions, r.mesh.triangles, &ref, out, NULL, &rs, &err));
    assert_int_equal(rs.samples, ref.vertex_count);
    if (rs.uncovered_samples)
        fail_msg("%s: %u of %u samples uncovered", spec, rs.uncovered_samples, rs.samples);
    free(out);
    srm_refine_free(&ref);
    srm_chart_images_free(&ci);
    tiu_run_free(&r);
}

static void test_resample_covers(void **state)
{
    (void)state;
    check_resample_covers("@icosphere", 30);
    check_resample_covers("@torus", 30);
}

static void test_thread_count_independent(void **state)
{
    (void)state;
    int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    tiu_run a, b;
    tiu_run_init(&a, "@torus", 30, 1);
    omp_set_num_threads(2);
    tiu_run_init(&b, "@torus", 30, 1);
    omp_set_num_threads(saved);
    assert_int_equal(a.mesh.vertex_count, b.mesh.vertex_count);
    for (uint32_t v = 0; v < a.mesh.vertex_count; v++) {
        assert_int_equal(a.uv[v].face, b.uv[v].face);
        assert_memory_equal(a.uv[v].bary, b.uv[v].bary, sizeof a.uv[v].bary);
    }
    tiu_run_free(&a);
    tiu_run_free(&b);
}

/* ---- the counters on a hand-made parameterization ----
 * Base: a tetrahedron (every vertex of valence 3, so R_b doubles angles). Input: its 1-to-4
 * split; u(v) is v's exact position: a base vertex, or the midpoint of a base edge. In chart b
 * the triangles of D_b are the three corner triangles (b, m, m') at b: 12 in all, none flipped. */
typedef struct tiny {
    srm_mesh base, mesh;
    srm_topo base_topo, topo;
    srm_atlas atlas;
    srm_uv *uv;
} tiny;

static void tiny_init(tiny *t)
{
    static const double P[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    static const uint32_t T[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    srm_error err;
    memset(t, 0, sizeof *t);
    SRM_ASSERT_OK(srm_mesh_init(&t->base, 4, 4));
    memcpy(t->base.positions, P, sizeof P);
    memcpy(t->base.triangles, T, sizeof T);
    SRM_ASSERT_OK(srm_mesh_copy(&t->mesh, &t->base));
    SRM_ASSERT_OK(srm_subdivide(&t->mesh, false, &err));
    SRM_ASSERT_OK(srm_topo_build(&t->base_topo, t->base.triangles, 4, 4, &err));
    SRM_ASSERT_OK(srm_topo_build(&t->topo, t->mesh.triangles, t->mesh.face_count,
                                 t->mesh.vertex_count, &err));
    srm_chart_params p;
    srm_chart_params_default(&p);
    SRM_ASSERT_OK(srm_atlas_build(&t->atlas, &t->base_topo, &p, &err));
    t->uv = calloc(t->mesh.vertex_count, sizeof *t->uv);
    assert_non_null(t->uv);
    for (uint32_t v = 0; v < t->mesh.vertex_count; v++) {
        const double *x = t->mesh.positions + 3 * (size_t)v;
        bool found = false;
        for (uint32_t f = 0; f < 4 && !found; f++)
            for (int i = 0; i < 3 && !found; i++)
                for (int j = 0; j < 3 && !found; j++) {
                    const double *a = P[T[3 * f + i]], *b = P[T[3 * f + j]];
                    if (fabs(x[0] - 0.5 * (a[0] + b[0])) + fabs(x[1] - 0.5 * (a[1] + b[1])) +
                            fabs(x[2] - 0.5 * (a[2] + b[2])) >
                        1e-12)
                        continue;
                    t->uv[v].face = f;
                    t->uv[v].bary[i] += 0.5;
                    t->uv[v].bary[j] += 0.5;
                    found = true;
                }
        assert_true(found);
    }
}

static void tiny_free(tiny *t)
{
    free(t->uv);
    srm_atlas_free(&t->atlas);
    srm_topo_free(&t->topo);
    srm_topo_free(&t->base_topo);
    srm_mesh_free(&t->mesh);
    srm_mesh_free(&t->base);
}

/* The input vertex whose u is the point of base face f with barycentrics (b0, b1, b2). */
static uint32_t tiny_vertex(const tiny *t, uint32_t f, double b0, double b1, double b2)
{
    for (uint32_t v = 0; v < t->mesh.vertex_count; v++) {
        srm_uv in;
        if (!srm_uv_in_face(t->atlas.tri, t->uv + v, f, 1e-12, &in)) continue;
        if (fabs(in.bary[0] - b0) + fabs(in.bary[1] - b1) + fabs(in.bary[2] - b2) < 1e-12) return v;
    }
    fail_msg("no vertex at (%g %g %g) of face %u", b0, b1, b2, f);
    return SRM_NONE;
}

static void test_counters_identity(void **state)
{
    (void)state;
    tiny t;
    tiny_init(&t);
    srm_flip_count c;
    uint32_t pf[4], pd[4];
    srm_param_count_flips(&t.topo, &t.atlas, t.uv, NULL, &c, pf, pd);
    assert_int_equal(c.triangles, 12);
    assert_int_equal(c.flipped, 0);
    assert_int_equal(c.degenerate, 0);
    for (int b = 0; b < 4; b++)
        assert_int_equal(pf[b] + pd[b], 0);
    assert_int_equal(srm_param_count_invalid(&t.topo, 4, t.uv, 1e-12, NULL), 0);
    tiny_free(&t);
}

/* b = 0's fan: face 0 = (0, 2, 1), face 1 = (0, 1, 3), face 2 = (0, 3, 2); with α = 2 the edges to
 * 2, 1, 3 have chart angles 0°, 120°, 240°, and the corner triangles (0, m02, m01), (0, m01, m03),
 * (0, m03, m02) span 0°–120°, 120°–240°, 240°–360°. The point of face f at z-angle a, radius r in
 * 0's frame (corner 0 of every face is vertex 0): */
static srm_uv tiny_point(uint32_t f, double a_deg, double r)
{
    double a = a_deg * 3.14159265358979323846 / 180.0;
    double gp = r * sin(a) / 0.86602540378443864676, gm = r * cos(a) - 0.5 * gp;
    srm_uv s = {f, {1.0 - gm - gp, gm, gp}};
    return s;
}

static void test_counters_flip(void **state)
{
    (void)state;
    tiny t;
    tiny_init(&t);
    /* m02 moved into face 1 at chart angle 150°: (0, m02, m01) now runs 150° → 120° and
     * (0, m03, m02) 240° → 150°: both clockwise; (0, m01, m03) is untouched */
    uint32_t m02 = tiny_vertex(&t, 0, 0.5, 0.5, 0.0);
    t.uv[m02] = tiny_point(1, 15.0, 0.5);
    srm_flip_count c;
    uint32_t pf[4], pd[4];
    srm_param_count_flips(&t.topo, &t.atlas, t.uv, NULL, &c, pf, pd);
    assert_int_equal(pf[0], 2);
    assert_int_equal(pd[0], 0);
    assert_true(c.flipped >= 2);
    tiny_free(&t);
}

static void test_counters_degenerate(void **state)
{
    (void)state;
    tiny t;
    tiny_init(&t);
    /* m01 moved onto m02's ray (chart angle 0°, radius ¼): (0, m02, m01) is collinear and
     * (0, m01, m03) runs 0° → 240°, clockwise */
    uint32_t m01 = tiny_vertex(&t, 0, 0.5, 0.0, 0.5);
    t.uv[m01] = tiny_point(0, 0.0, 0.25);
    srm_flip_count c;
    uint32_t pf[4], pd[4];
    srm_param_count_flips(&t.topo, &t.atlas, t.uv, NULL, &c, pf, pd);
    assert_int_equal(pd[0], 1);
    assert_int_equal(pf[0], 1);
    tiny_free(&t);
}

/* The tile variant: every vertex in tile 0. Only the three corner triangles at 0 lie in Ω_0;
 * the other 13 tile triangles have a vertex outside it and count as flipped. */
static void test_counters_tile(void **state)
{
    (void)state;
    tiny t;
    tiny_init(&t);
    uint32_t *label = calloc(t.mesh.vertex_count, sizeof *label);
    assert_non_null(label);
    srm_flip_count c;
    srm_param_count_flips(&t.topo, &t.atlas, t.uv, label, &c, NULL, NULL);
    assert_int_equal(c.triangles, 16);
    assert_int_equal(c.flipped, 13);
    assert_int_equal(c.degenerate, 0);
    free(label);
    tiny_free(&t);
}

static void test_count_invalid(void **state)
{
    (void)state;
    tiny t;
    tiny_init(&t);
    t.uv[2].face = 4;
    t.uv[4].bary[0] = NAN;
    t.uv[5].bary[0] += 0.1; /* sums to 1.1 */
    uint32_t first;
    assert_int_equal(srm_param_count_invalid(&t.topo, 4, t.uv, 1e-9, &first), 3);
    assert_int_equal(first, 2);
    tiny_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_icosphere),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_genus2),
        cmocka_unit_test(test_disk),
        cmocka_unit_test(test_other_h),
        cmocka_unit_test(test_disk_boundary_on_base_boundary),
        cmocka_unit_test(test_resample_covers),
        cmocka_unit_test(test_thread_count_independent),
        cmocka_unit_test(test_counters_identity),
        cmocka_unit_test(test_counters_flip),
        cmocka_unit_test(test_counters_degenerate),
        cmocka_unit_test(test_counters_tile),
        cmocka_unit_test(test_count_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
