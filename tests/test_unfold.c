/* Unfolding the resampled mesh (src/sample/unfold.c): on a plane, a grid whose vertices were
 * pushed across their neighbours (folded faces) is unfolded with every vertex still on the
 * plane and the boundary untouched; so is a grid bent 90° over a crease, where moving a
 * vertex to its neighbours' centroid does not open the fold; on a thin fin, where the input
 * folds back on itself, the fin is not shaved; a fixed (base) vertex moves only when nothing
 * else opens its fold; a mesh without folds is left bit for bit as it was. */
#include "testutil.h"

#include "core/bvh.h"
#include "core/validate.h"
#include "sample/unfold.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N = 12 }; /* grid of (N+1)^2 vertices on the unit square, z = 0 */

static void grid(srm_mesh *m)
{
    SRM_ASSERT_OK(srm_mesh_init(m, (N + 1) * (N + 1), 2 * N * N));
    for (int j = 0; j <= N; j++)
        for (int i = 0; i <= N; i++) {
            double *p = m->positions + 3 * (size_t)(j * (N + 1) + i);
            p[0] = (double)i / N;
            p[1] = (double)j / N;
            p[2] = 0.0;
        }
    uint32_t *t = m->triangles;
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            uint32_t a = (uint32_t)(j * (N + 1) + i), b = a + 1, c = a + N + 1, d = c + 1;
            *t++ = a, *t++ = b, *t++ = d;
            *t++ = a, *t++ = d, *t++ = c;
        }
}

/* The input face under each output vertex: the input is the same grid. */
static void sources(const srm_mesh *in, const srm_mesh *out, uint32_t *source)
{
    for (size_t v = 0; v < out->vertex_count; v++) {
        const double *p = out->positions + 3 * v;
        int i = (int)fmin(floor(p[0] * N), N - 1), j = (int)fmin(floor(p[1] * N), N - 1);
        double fx = p[0] * N - i, fy = p[1] * N - j;
        source[v] = (uint32_t)(2 * (j * N + i) + (fy > fx ? 1 : 0));
        assert_true(source[v] < in->face_count);
    }
}

/* Runs the unfolding of out (sampled from the input faces `source`) over in; returns a copy of
 * out's positions from before it (the caller frees it). */
static double *unfold(const srm_mesh *in, srm_mesh *out, uint32_t *source, uint32_t fixed, srm_unfold_stats *st)
{
    double *before = malloc(3 * out->vertex_count * sizeof *before);
    memcpy(before, out->positions, 3 * out->vertex_count * sizeof *before);
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, in->triangles, in->face_count, in->vertex_count, NULL));
    SRM_ASSERT_OK(srm_unfold(in, &topo, out, source, fixed, st, NULL));
    srm_topo_free(&topo);
    return before;
}

static void test_unfolds_pushed_vertices(void **state)
{
    (void)state;
    srm_mesh in, out;
    grid(&in);
    grid(&out);
    /* push two interior vertices across their right neighbours: their faces fold */
    const uint32_t pushed[2] = {3 * (N + 1) + 4, 8 * (N + 1) + 7};
    for (int k = 0; k < 2; k++) out.positions[3 * (size_t)pushed[k]] += 1.6 / N;
    uint32_t *source = malloc(out.vertex_count * sizeof *source);
    sources(&in, &out, source);
    const uint32_t fixed = 5; /* the first vertices stand for base vertices (on the boundary) */
    srm_unfold_stats st;
    double *before = unfold(&in, &out, source, fixed, &st);
    assert_true(st.folded_before >= 2);
    assert_int_equal(st.folded_after, 0);
    assert_true(st.moved > 0);
    size_t flipped = 1;
    SRM_ASSERT_OK(srm_count_flipped_faces(&out, &in, 1, &flipped, NULL, NULL));
    assert_int_equal(flipped, 0);
    for (size_t v = 0; v < out.vertex_count; v++) {
        const double *p = out.positions + 3 * v, *q = before + 3 * v;
        assert_true(fabs(p[2]) < 1e-15); /* on the input surface */
        bool boundary = q[0] == 0.0 || q[0] == 1.0 || q[1] == 0.0 || q[1] == 1.0;
        if (v < fixed || boundary) assert_memory_equal(p, q, 3 * sizeof *p);
    }
    free(before);
    free(source);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

/* The unit square bent down by 90° along x = 1/2: (s, y) goes to (s, y, 0) for s <= 1/2, else
 * to (1/2, y, 1/2 - s); a convex crease in the middle. */
static void bent_point(double s, double y, double p[3])
{
    p[0] = fmin(s, 0.5);
    p[1] = y;
    p[2] = s <= 0.5 ? 0.0 : 0.5 - s;
}

static void bend(srm_mesh *m)
{
    for (size_t v = 0; v < m->vertex_count; v++) {
        double *p = m->positions + 3 * v;
        bent_point(p[0], p[1], p);
    }
}

/* The input face under each output vertex of the bent grid. */
static void bent_sources(const srm_mesh *in, const srm_mesh *out, uint32_t *source)
{
    srm_mesh flat = *out;
    flat.positions = malloc(3 * out->vertex_count * sizeof *flat.positions);
    for (size_t v = 0; v < out->vertex_count; v++) {
        const double *p = out->positions + 3 * v;
        double *q = flat.positions + 3 * v;
        q[0] = p[0] - p[2], q[1] = p[1], q[2] = 0.0; /* s = x - z on both sides */
    }
    sources(in, &flat, source);
    free(flat.positions);
}

/* The crease vertex at row 5 pushed 1.9 columns onto the top: its two faces towards the crease
 * fold. Moving it back to its neighbours' centroid's closest point is refused (seen from the
 * faces around it, folded as they are, that crosses the crease: it would cut off the surface),
 * and so are the patch relaxations; without the search around the vertex both folds stayed. */
static void test_opens_fold_at_crease(void **state)
{
    (void)state;
    srm_mesh in, out;
    grid(&in);
    grid(&out);
    bend(&in);
    bend(&out);
    const uint32_t pushed = 5 * (N + 1) + N / 2;
    bent_point(0.5 - 1.9 / N, 5.0 / N, out.positions + 3 * (size_t)pushed);
    uint32_t *source = malloc(out.vertex_count * sizeof *source);
    bent_sources(&in, &out, source);
    srm_unfold_stats st;
    double *before = unfold(&in, &out, source, 0, &st);
    assert_true(st.folded_before >= 2);
    assert_int_equal(st.folded_after, 0);
    size_t flipped = 1;
    SRM_ASSERT_OK(srm_count_flipped_faces(&out, &in, 1, &flipped, NULL, NULL));
    assert_int_equal(flipped, 0);
    for (size_t v = 0; v < out.vertex_count; v++) {
        const double *p = out.positions + 3 * v, *q = before + 3 * v;
        /* on the input: the top (z = 0, x <= 1/2) or the side (x = 1/2, z <= 0) */
        const bool top = fabs(p[2]) < 1e-15 && p[0] <= 0.5 + 1e-15;
        const bool side = fabs(p[0] - 0.5) < 1e-15 && p[2] <= 1e-15;
        assert_true(top || side);
        const double s = q[0] - q[2];
        if (s == 0.0 || s == 1.0 || q[1] == 0.0 || q[1] == 1.0) assert_memory_equal(p, q, 3 * sizeof *p);
    }
    free(before);
    free(source);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

/* A fin on the grid: the vertices of column N/2, rows 3..N-3, raised to FIN_HEIGHT; its two
 * sides meet at its ridge at about 143°. */
#define FIN_HEIGHT 0.25
static bool on_fin(int i, int j)
{
    return i == N / 2 && j >= 3 && j <= N - 3;
}

/* The output is the input itself, each vertex sampled from its closest input face: on the
 * ridge that face is on one side, and the faces of the other side count as folded against it.
 * Such a fold follows the input's; moving the ridge's vertices to open it (down the fin's
 * side: the search around a vertex, where the input does not fold, would) would shave the fin. */
static void test_keeps_fin(void **state)
{
    (void)state;
    srm_mesh in, out;
    grid(&in);
    for (int j = 0; j <= N; j++)
        for (int i = 0; i <= N; i++)
            if (on_fin(i, j)) in.positions[3 * (size_t)(j * (N + 1) + i) + 2] = FIN_HEIGHT;
    SRM_ASSERT_OK(srm_mesh_init(&out, in.vertex_count, in.face_count));
    memcpy(out.positions, in.positions, 3 * in.vertex_count * sizeof *in.positions);
    memcpy(out.triangles, in.triangles, 3 * in.face_count * sizeof *in.triangles);
    srm_bvh3 bvh;
    SRM_ASSERT_OK(srm_bvh3_build(&bvh, in.positions, in.vertex_count, in.triangles, in.face_count, NULL, 0, NULL));
    uint32_t *source = malloc(out.vertex_count * sizeof *source);
    for (size_t v = 0; v < out.vertex_count; v++) {
        srm_bvh3_hit hit;
        assert_true(srm_bvh3_closest(&bvh, out.positions + 3 * v, INFINITY, &hit));
        source[v] = hit.face;
    }
    srm_bvh3_free(&bvh);
    srm_unfold_stats st;
    free(unfold(&in, &out, source, 0, &st));
    assert_true(st.folded_before > 0);
    /* The ridge between the fin's ends keeps its height. The ends are corners, not folds of
     * the input, and may move; cuts_off bounds how far along the normal: half the mean edge
     * length around them (at most √2 / N on this grid), measured from where they were
     * sampled. */
    for (int j = 0; j <= N; j++)
        for (int i = 0; i <= N; i++) {
            if (!on_fin(i, j)) continue;
            const double z = out.positions[3 * (size_t)(j * (N + 1) + i) + 2];
            if (on_fin(i, j - 1) && on_fin(i, j + 1)) assert_true(z == FIN_HEIGHT);
            else assert_true(z > FIN_HEIGHT - 0.5 * sqrt(2.0) / N);
        }
    free(source);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

/* Two samples on one point (samples no chart covered fall back onto the nearest chart boundary):
 * the faces they share have zero area, no normal to be folded by, and would stay degenerate in
 * the output; they are repaired like folds. */
static void test_separates_coincident_samples(void **state)
{
    (void)state;
    srm_mesh in, out;
    grid(&in);
    grid(&out);
    const uint32_t v = 5 * (N + 1) + 5, w = v + 1;
    memcpy(out.positions + 3 * (size_t)v, out.positions + 3 * (size_t)w, 3 * sizeof(double));
    uint32_t *source = malloc(out.vertex_count * sizeof *source);
    sources(&in, &out, source);
    srm_unfold_stats st;
    free(unfold(&in, &out, source, 0, &st));
    assert_true(st.folded_before >= 2);
    assert_int_equal(st.folded_after, 0);
    for (size_t f = 0; f < out.face_count; f++) assert_false(srm_face_has_zero_area(out.positions, out.triangles + 3 * f));
    for (size_t u = 0; u < out.vertex_count; u++) assert_true(fabs(out.positions[3 * u + 2]) < 1e-15);
    free(source);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

static void test_no_fold_no_change(void **state)
{
    (void)state;
    srm_mesh in, out;
    grid(&in);
    grid(&out);
    for (size_t v = 0; v < out.vertex_count; v++) { /* a gentle, fold-free shear */
        double *p = out.positions + 3 * v;
        if (p[0] > 0.0 && p[0] < 1.0 && p[1] > 0.0 && p[1] < 1.0) p[0] += 0.2 / N * sin(6.0 * p[1]);
    }
    uint32_t *source = malloc(out.vertex_count * sizeof *source);
    sources(&in, &out, source);
    srm_unfold_stats st;
    double *before = unfold(&in, &out, source, 0, &st);
    assert_int_equal(st.folded_before, 0);
    assert_int_equal(st.moved, 0);
    assert_memory_equal(out.positions, before, 3 * out.vertex_count * sizeof *before);
    free(before);
    free(source);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

/* Swaps output vertices a and b (positions and every index), so that an interior vertex can be
 * vertex 0, the one fixed_count = 1 holds. */
static void swap_vertices(srm_mesh *m, uint32_t a, uint32_t b)
{
    for (int d = 0; d < 3; d++) {
        double t = m->positions[3 * (size_t)a + d];
        m->positions[3 * (size_t)a + d] = m->positions[3 * (size_t)b + d];
        m->positions[3 * (size_t)b + d] = t;
    }
    for (size_t i = 0; i < 3 * m->face_count; i++)
        m->triangles[i] = m->triangles[i] == a ? b : m->triangles[i] == b ? a : m->triangles[i];
}

/* Runs the unfolding with vertex 0 fixed (a base vertex) after pushing vertex `pushed`. */
static void unfold_with_fixed(uint32_t pushed, srm_mesh *in, srm_mesh *out, double fixed_before[3],
                              srm_unfold_stats *st)
{
    grid(in);
    grid(out);
    swap_vertices(out, 0, 5 * (N + 1) + 5); /* vertex 0 is now interior, at (5, 5) */
    memcpy(fixed_before, out->positions, 3 * sizeof(double));
    out->positions[3 * (size_t)pushed] += 1.6 / N;
    uint32_t *source = malloc(out->vertex_count * sizeof *source);
    sources(in, out, source);
    srm_topo topo;
    SRM_ASSERT_OK(srm_topo_build(&topo, in->triangles, in->face_count, in->vertex_count, NULL));
    SRM_ASSERT_OK(srm_unfold(in, &topo, out, source, 1, st, NULL));
    srm_topo_free(&topo);
    free(source);
    size_t flipped = 1;
    SRM_ASSERT_OK(srm_count_flipped_faces(out, in, 1, &flipped, NULL, NULL));
    assert_int_equal(flipped, 0);
}

/* A fold next to a base vertex is opened without moving it; a base vertex pushed over its own
 * neighbours is moved back by the last resort, since nothing else can open that fold. */
static void test_base_vertex_moves_only_as_last_resort(void **state)
{
    (void)state;
    srm_mesh in, out;
    double before[3];
    srm_unfold_stats st;
    unfold_with_fixed(5 * (N + 1) + 7, &in, &out, before, &st); /* two columns to its right */
    assert_true(st.folded_before > 0);
    assert_int_equal(st.folded_after, 0);
    assert_memory_equal(out.positions, before, sizeof before);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
    unfold_with_fixed(0, &in, &out, before, &st); /* the base vertex itself */
    assert_true(st.folded_before > 0);
    assert_int_equal(st.folded_after, 0);
    assert_true(memcmp(out.positions, before, sizeof before) != 0);
    assert_true(fabs(out.positions[2]) < 1e-15);
    srm_mesh_free(&in);
    srm_mesh_free(&out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unfolds_pushed_vertices),
        cmocka_unit_test(test_opens_fold_at_crease),
        cmocka_unit_test(test_keeps_fin),
        cmocka_unit_test(test_separates_coincident_samples),
        cmocka_unit_test(test_no_fold_no_change),
        cmocka_unit_test(test_base_vertex_moves_only_as_last_resort),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
