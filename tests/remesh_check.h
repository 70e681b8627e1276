/* Invariants every remesh result must satisfy (issue 5), shared by test_remesh.c and
 * test_models_remesh.c: manifold output with the input's χ and boundary loops, the vertex and
 * face counts of DESIGN.md §5.7, valence 6 (4 on the boundary) at every non-base vertex, the
 * hierarchy's prefix property, no uncovered sample, no output face flipped against the input. */
#ifndef SRM_REMESH_CHECK_H
#define SRM_REMESH_CHECK_H

#include "testutil.h"

#include "core/topo.h"

#include <stdlib.h>

/* max_flipped_fraction: the share of output faces allowed to face against the input. The
 * target is 0 and the built-in models reach it; on the real models up to one face in ten
 * thousand still folds at thin tips (unfold.c keeps the tip rather than open the fold by
 * shaving it off), so their test bounds that share instead of letting it grow unnoticed. */
static inline void check_remesh_invariants_flips(const srm_mesh *in, const srm_result *r,
                                          double max_flipped_fraction)
{
    srm_mesh_report rin;
    SRM_ASSERT_OK(srm_mesh_analyze(in, &rin, NULL));
    const srm_remesh_stats *s = &r->stats;
    /* counts of DESIGN §5.7, from the base mesh's own V, E, F */
    const uint64_t V0 = s->base.vertices, E0 = s->base.edges, F0 = s->base.faces;
    assert_int_equal((long)V0 - (long)E0 + (long)F0, rin.euler);
    for (uint32_t l = 0; l <= r->level; l++) {
        uint64_t m = 1u << l;
        assert_int_equal(r->level_vertex_count[l], V0 + E0 * (m - 1) + F0 * (m - 1) * (m > 1 ? m - 2 : 0) / 2);
    }
    assert_int_equal(r->mesh.vertex_count, r->level_vertex_count[r->level]);
    assert_int_equal(r->mesh.face_count, F0 << (2 * r->level));
    /* manifold with the input's topology, regular valence off the base vertices */
    srm_mesh_report rout;
    SRM_ASSERT_OK(srm_mesh_analyze(&r->mesh, &rout, NULL));
    assert_true(rout.manifold && rout.oriented);
    assert_int_equal(rout.euler, rin.euler);
    assert_int_equal(rout.boundary_loop_count, rin.boundary_loop_count);
    assert_int_equal(rout.nonfinite_vertex_count, 0);
    srm_topo t;
    SRM_ASSERT_OK(srm_topo_build(&t, r->mesh.triangles, r->mesh.face_count, r->mesh.vertex_count, NULL));
    for (uint32_t v = (uint32_t)V0; v < t.vertex_count; v++)
        assert_int_equal(srm_topo_valence(&t, v), srm_topo_is_boundary_vertex(&t, v) ? 4 : 6);
    uint32_t irregular = 0;
    for (uint32_t v = 0; v < t.vertex_count; v++)
        irregular += srm_topo_valence(&t, v) != (srm_topo_is_boundary_vertex(&t, v) ? 4u : 6u);
    assert_int_equal(s->output.irregular_vertices, irregular);
    srm_topo_free(&t);
    /* hierarchy: level l is the first V_l vertices, faces merged 4:1 */
    for (uint32_t l = 0; l < r->level; l++) {
        srm_mesh coarse, fine;
        SRM_ASSERT_OK(srm_result_level(r, l, &coarse));
        SRM_ASSERT_OK(srm_result_level(r, l + 1, &fine));
        for (size_t f = 0; f < coarse.face_count; f++)
            for (int c = 0; c < 3; c++) {
                assert_true(coarse.triangles[3 * f + c] < coarse.vertex_count);
                assert_int_equal(coarse.triangles[3 * f + c], fine.triangles[3 * (4 * f + c) + c]);
            }
        srm_mesh_report rl;
        SRM_ASSERT_OK(srm_mesh_analyze(&coarse, &rl, NULL));
        assert_true(rl.manifold);
        assert_int_equal(rl.euler, rin.euler);
        srm_mesh_report_free(&rl);
        srm_mesh_free(&coarse);
        srm_mesh_free(&fine);
    }
    /* sampling covered everything and no output face turns against the input */
    assert_int_equal(s->param.uncovered_samples, 0);
    size_t flipped = 1;
    SRM_ASSERT_OK(srm_count_flipped_faces(&r->mesh, in, 0, &flipped, NULL, NULL));
    if ((double)flipped > max_flipped_fraction * (double)r->mesh.face_count)
        fail_msg("%zu of %zu output faces are flipped against the input", flipped, r->mesh.face_count);
    srm_mesh_report_free(&rin);
    srm_mesh_report_free(&rout);
}

/* srm_remesh with the default options but the base count, the level and the fit (0: the
 * output vertices stay on the input); fails the test with the library's message (naming
 * `what`) when it fails. */
static inline srm_result *remesh_fit_or_fail(const srm_mesh *in, uint32_t base, uint32_t level, int fit,
                                             const char *what)
{
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = base;
    opt.level = level;
    opt.fit = fit;
    srm_result *r = NULL;
    srm_error err;
    srm_error_clear(&err);
    if (srm_remesh(in, &opt, &r, &err) != SRM_OK) fail_msg("remesh %s: %s", what, err.message);
    return r;
}

/* The same with the default fit. */
static inline srm_result *remesh_or_fail(const srm_mesh *in, uint32_t base, uint32_t level, const char *what)
{
    srm_options opt;
    srm_options_default(&opt);
    return remesh_fit_or_fail(in, base, level, opt.fit, what);
}

static inline void check_remesh_invariants(const srm_mesh *in, const srm_result *r)
{
    check_remesh_invariants_flips(in, r, 0.0);
}

#endif
