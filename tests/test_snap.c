/* Snapping output samples onto input vertices (src/sample/snap.c).
 *
 * On a planar square split into two base faces the parameterization is the identity, so the
 * output is its own domain (up to an affine map per base face, which keeps area ratios): every
 * claim of snap.h can be checked exactly. Moved vertices sit bit for bit on distinct input
 * vertices, within the radius of their grid point (equilateral metric), and a point on a base
 * edge only for an input vertex whose nearest grid point it is; every output triangle keeps a
 * third of its area; base vertices stay, boundary stays boundary; where input vertices crowd, one
 * whose nearest grid point is taken takes another; and the greedy choice is maximal: an input
 * vertex is left out only when its grid point or a neighbour of it has moved. End to end, a noisy
 * sphere's output passes through as many input vertices as were snapped, and is closer to the
 * input's vertices than without snapping. */
#include "testutil.h"

#include "remesh_check.h"
#include "sample/snap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double SQUARE[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
static const uint32_t SQUARE_TRI[6] = {0, 1, 2, 0, 2, 3};

static double hash01(uint32_t k)
{
    k ^= k >> 16, k *= 0x7feb352du, k ^= k >> 15, k *= 0x846ca68bu, k ^= k >> 16;
    return (k & 0xffffff) / 16777216.0;
}

static double signed_area(const double *P, const uint32_t *t)
{
    const double *a = P + 3 * (size_t)t[0], *b = P + 3 * (size_t)t[1], *c = P + 3 * (size_t)t[2];
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

/* An m x m grid of the unit square, interior vertices jittered by up to `jitter` cells and
 * boundary vertices along their side (corners fixed). */
static void jittered_grid(uint32_t m, double jitter, srm_mesh *in)
{
    SRM_ASSERT_OK(srm_mesh_init(in, (size_t)m * m, 2 * (size_t)(m - 1) * (m - 1)));
    for (uint32_t j = 0; j < m; j++)
        for (uint32_t i = 0; i < m; i++) {
            uint32_t v = j * m + i;
            double dx = (2 * hash01(2 * v) - 1) * jitter, dy = (2 * hash01(2 * v + 1) - 1) * jitter;
            if (i == 0 || i == m - 1) dx = 0;
            if (j == 0 || j == m - 1) dy = 0;
            double *p = in->positions + 3 * (size_t)v;
            p[0] = (i + dx) / (m - 1), p[1] = (j + dy) / (m - 1), p[2] = 0;
        }
    uint32_t *t = in->triangles;
    for (uint32_t j = 0; j + 1 < m; j++)
        for (uint32_t i = 0; i + 1 < m; i++) {
            uint32_t a = j * m + i, b = a + 1, c = a + m, d = c + 1;
            *t++ = a, *t++ = b, *t++ = d, *t++ = a, *t++ = d, *t++ = c;
        }
    for (size_t f = 0; f < in->face_count; f++) /* no input triangle turned over */
        assert_true(signed_area(in->positions, in->triangles + 3 * f) > 0);
}

/* Barycentric coordinates of (x, y) in base face f of the square. */
static void square_bary(uint32_t f, double x, double y, double b[3])
{
    if (f == 0)
        b[0] = 1 - x, b[1] = x - y, b[2] = y;
    else
        b[0] = 1 - y, b[1] = x, b[2] = y - x;
}

static srm_uv square_uv(double x, double y)
{
    srm_uv u = {y <= x ? 0u : 1u, {0, 0, 0}};
    square_bary(u.face, x, y, u.bary);
    return u;
}

static void site_position(const srm_refinement *ref, uint32_t w, double p[3])
{
    const srm_sample_site *s = &ref->site[w];
    double b[3] = {(double)(ref->n - s->i - s->j) / ref->n, (double)s->i / ref->n,
                   (double)s->j / ref->n};
    p[0] = p[1] = p[2] = 0;
    for (int k = 0; k < 3; k++) {
        const double *c = SQUARE[SQUARE_TRI[3 * s->face + k]];
        p[0] += b[k] * c[0], p[1] += b[k] * c[1];
    }
}

/* Grid-step distance in the equilateral metric of face f between two points of the plane. */
static double grid_distance(uint32_t f, uint32_t n, const double p[2], const double q[2])
{
    double bp[3], bq[3];
    square_bary(f, p[0], p[1], bp);
    square_bary(f, q[0], q[1], bq);
    double di = (bp[1] - bq[1]) * n, dj = (bp[2] - bq[2]) * n;
    return sqrt(di * di + di * dj + dj * dj);
}

static bool in_face(uint32_t f, const double p[2])
{
    double b[3];
    square_bary(f, p[0], p[1], b);
    return b[0] >= -1e-12 && b[1] >= -1e-12 && b[2] >= -1e-12;
}

static bool on_square_boundary(const double p[2])
{
    return p[0] == 0 || p[0] == 1 || p[1] == 0 || p[1] == 1;
}

typedef struct planar_case {
    srm_mesh in, out;
    srm_topo in_topo, base_topo;
    srm_refinement ref;
    srm_uv *uv;
    double *grid; /* output positions before snapping */
    uint32_t *source;
    srm_snap_stats stats;
} planar_case;

/* Everything but the snapping, for the input already in c->in. */
static void planar_build(planar_case *c, uint32_t level)
{
    SRM_ASSERT_OK(
        srm_topo_build(&c->in_topo, c->in.triangles, c->in.face_count, c->in.vertex_count, NULL));
    SRM_ASSERT_OK(srm_topo_build(&c->base_topo, SQUARE_TRI, 2, 4, NULL));
    SRM_ASSERT_OK(srm_refine_build(&c->ref, &c->base_topo, level, NULL));
    c->uv = malloc(c->in.vertex_count * sizeof *c->uv);
    for (size_t v = 0; v < c->in.vertex_count; v++)
        c->uv[v] = square_uv(c->in.positions[3 * v], c->in.positions[3 * v + 1]);
    SRM_ASSERT_OK(
        srm_mesh_init(&c->out, c->ref.vertex_count, srm_refine_face_count(&c->ref, level)));
    srm_refine_faces(&c->ref, level, c->out.triangles);
    for (uint32_t w = 0; w < c->ref.vertex_count; w++)
        site_position(&c->ref, w, c->out.positions + 3 * (size_t)w);
    c->grid = malloc(3 * c->out.vertex_count * sizeof *c->grid);
    memcpy(c->grid, c->out.positions, 3 * c->out.vertex_count * sizeof *c->grid);
    c->source = malloc(c->out.vertex_count * sizeof *c->source);
    for (size_t w = 0; w < c->out.vertex_count; w++)
        c->source[w] = SRM_NONE;
}

static void planar_snap_edges(planar_case *c, double radius, double edge_radius)
{
    SRM_ASSERT_OK(srm_snap_samples(&c->ref, &c->in, &c->in_topo, c->uv,
                                   (uint32_t)c->in.vertex_count, radius, edge_radius, &c->out,
                                   c->source, &c->stats, NULL));
}

static void planar_snap(planar_case *c, double radius)
{
    planar_snap_edges(c, radius, 0);
}

/* The input face under each output vertex, as resampling reports it (brute force). */
static void locate_sources(planar_case *c)
{
    for (uint32_t w = 0; w < c->out.vertex_count; w++) {
        const double *g = c->grid + 3 * (size_t)w;
        for (uint32_t f = 0; f < c->in.face_count && c->source[w] == SRM_NONE; f++) {
            const uint32_t *t = c->in.triangles + 3 * (size_t)f;
            double total = signed_area(c->in.positions, t), inside = 1;
            for (int k = 0; k < 3; k++) {
                double q[9];
                for (int m = 0; m < 3; m++)
                    memcpy(q + 3 * m, m == k ? g : c->in.positions + 3 * (size_t)t[m],
                           3 * sizeof(double));
                static const uint32_t local[3] = {0, 1, 2};
                inside = fmin(inside, signed_area(q, local) / total);
            }
            if (inside >= -1e-12) c->source[w] = f;
        }
    }
}

/* Distance from p to the nearest edge of input face f (in the plane). */
static double edge_distance(const srm_mesh *in, uint32_t f, const double p[3])
{
    double best = INFINITY;
    for (int k = 0; k < 3; k++) {
        const double *a = in->positions + 3 * (size_t)in->triangles[3 * f + k];
        const double *b = in->positions + 3 * (size_t)in->triangles[3 * f + (k + 1) % 3];
        double dx = b[0] - a[0], dy = b[1] - a[1],
               t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy);
        t = fmax(0, fmin(1, t));
        best = fmin(best, hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]));
    }
    return best;
}

/* The jittered m x m grid as input, everything built, nothing snapped yet. */
static void planar_prepare(planar_case *c, uint32_t m, double jitter, uint32_t level)
{
    memset(c, 0, sizeof *c);
    jittered_grid(m, jitter, &c->in);
    planar_build(c, level);
}

static void planar_setup(planar_case *c, uint32_t m, double jitter, uint32_t level, double radius)
{
    planar_prepare(c, m, jitter, level);
    planar_snap(c, radius);
}

/* The square's corners and a few interior vertices (x, y) with the given triangles, level 2
 * (grid step 1/4). */
static void crafted_build(planar_case *c, const double (*xy)[2], uint32_t interior,
                          const uint32_t *tri, uint32_t faces)
{
    memset(c, 0, sizeof *c);
    SRM_ASSERT_OK(srm_mesh_init(&c->in, 4 + interior, faces));
    for (uint32_t v = 0; v < 4 + interior; v++) {
        const double *p = v < 4 ? SQUARE[v] : xy[v - 4];
        c->in.positions[3 * v] = p[0], c->in.positions[3 * v + 1] = p[1],
                            c->in.positions[3 * v + 2] = 0;
    }
    memcpy(c->in.triangles, tri, 3 * faces * sizeof *tri);
    planar_build(c, 2);
}

static void crafted_setup(planar_case *c, const double (*xy)[2], uint32_t interior,
                          const uint32_t *tri, uint32_t faces)
{
    crafted_build(c, xy, interior, tri, faces);
    planar_snap(c, SRM_SNAP_ALL);
}

/* The output vertex at grid point (x, y) of the square. */
static uint32_t grid_vertex(const planar_case *c, double x, double y)
{
    for (uint32_t w = 0; w < c->out.vertex_count; w++)
        if (fabs(c->grid[3 * (size_t)w] - x) < 1e-12 &&
            fabs(c->grid[3 * (size_t)w + 1] - y) < 1e-12)
            return w;
    fail_msg("no grid point at (%g, %g)", x, y);
    return SRM_NONE;
}

static void planar_free(planar_case *c)
{
    srm_mesh_free(&c->in);
    srm_mesh_free(&c->out);
    srm_topo_free(&c->in_topo);
    srm_topo_free(&c->base_topo);
    srm_refine_free(&c->ref);
    free(c->uv);
    free(c->grid);
    free(c->source);
}

static bool moved(const planar_case *c, uint32_t w)
{
    return memcmp(c->out.positions + 3 * (size_t)w, c->grid + 3 * (size_t)w, 3 * sizeof(double)) !=
           0;
}

/* The input vertex an output vertex was moved onto (bitwise equal position), or SRM_NONE. */
static uint32_t snapped_input(const planar_case *c, uint32_t w)
{
    for (uint32_t v = 0; v < c->in.vertex_count; v++)
        if (!memcmp(c->out.positions + 3 * (size_t)w, c->in.positions + 3 * (size_t)v,
                    3 * sizeof(double)))
            return v;
    return SRM_NONE;
}

static bool neighbour_moved(const planar_case *c, uint32_t w)
{
    for (size_t f = 0; f < c->out.face_count; f++) {
        const uint32_t *t = c->out.triangles + 3 * f;
        if (t[0] != w && t[1] != w && t[2] != w) continue;
        for (int k = 0; k < 3; k++)
            if (t[k] != w && moved(c, t[k])) return true;
    }
    return false;
}

/* The grid point nearest to input vertex v in its base face, by brute force. */
static uint32_t nearest_grid(const planar_case *c, uint32_t v, double *dist)
{
    const double *p = c->in.positions + 3 * (size_t)v;
    uint32_t best = SRM_NONE, f = c->uv[v].face;
    *dist = INFINITY;
    for (uint32_t w = 0; w < c->out.vertex_count; w++) {
        const double *g = c->grid + 3 * (size_t)w;
        if (!in_face(f, g)) continue;
        double d = grid_distance(f, c->ref.n, p, g);
        if (d < *dist - 1e-12) *dist = d, best = w;
    }
    return best;
}

static bool on_base_edge(const srm_refinement *ref, uint32_t w)
{
    const srm_sample_site *s = &ref->site[w];
    return s->i == 0 || s->j == 0 || s->i + s->j == ref->n;
}

typedef struct planar_counts {
    uint32_t not_nearest;      /* moves onto an input vertex whose nearest grid point it is not */
    uint32_t moved_neighbours; /* output edges whose two ends both moved */
} planar_counts;

static planar_counts check_planar(uint32_t m, double jitter, uint32_t level, double radius)
{
    planar_case c;
    planar_setup(&c, m, jitter, level, radius);
    uint32_t count = 0;
    planar_counts k = {0, 0};
    double min_area = INFINITY;
    uint8_t *owns = calloc(c.in.vertex_count, 1);
    for (size_t f = 0; f < c.out.face_count; f++) {
        double before = signed_area(c.grid, c.out.triangles + 3 * f);
        double after = signed_area(c.out.positions, c.out.triangles + 3 * f);
        min_area = fmin(min_area, after / before);
    }
    assert_true(min_area >= 1.0 / 3.0 - 1e-9); /* nothing turned over or squashed */
    for (uint32_t w = 0; w < c.out.vertex_count; w++) {
        if (!moved(&c, w)) continue;
        count++;
        assert_true(w >= c.ref.base_vertex_count);
        uint32_t v = snapped_input(&c, w);
        assert_int_not_equal(v, SRM_NONE);
        assert_false(owns[v]);
        owns[v] = 1;
        const double *g = c.grid + 3 * (size_t)w, *p = c.in.positions + 3 * (size_t)v;
        assert_true(in_face(c.uv[v].face, g));
        assert_true(grid_distance(c.uv[v].face, c.ref.n, p, g) <= radius + 1e-9);
        double d;
        bool nearest = nearest_grid(&c, v, &d) == w;
        if (on_base_edge(&c.ref, w)) assert_true(nearest);
        k.not_nearest += !nearest;
        assert_int_equal(on_square_boundary(c.grid + 3 * (size_t)w),
                         on_square_boundary(c.in.positions + 3 * (size_t)v));
        const uint32_t *t = c.in.triangles + 3 * (size_t)c.source[w];
        assert_true(t[0] == v || t[1] == v || t[2] == v);
    }
    assert_int_equal(count, c.stats.snapped);
    assert_true(c.stats.snapped <= c.stats.candidates && c.stats.snapped > 0);
    /* maximal: an input vertex is left out only for a taken grid point or neighbour */
    for (uint32_t v = 0; v < c.in.vertex_count; v++) {
        if (owns[v]) continue;
        double d;
        uint32_t w = nearest_grid(&c, v, &d);
        const double *p = c.in.positions + 3 * (size_t)v;
        if (d > radius || w < c.ref.base_vertex_count ||
            on_square_boundary(c.grid + 3 * (size_t)w) != on_square_boundary(p))
            continue;
        assert_true(moved(&c, w) || neighbour_moved(&c, w));
    }
    for (size_t e = 0; e < 3 * c.out.face_count; e++)
        k.moved_neighbours +=
            moved(&c, c.out.triangles[e]) && moved(&c, c.out.triangles[e / 3 * 3 + (e + 1) % 3]);
    free(owns);
    planar_free(&c);
    return k;
}

/* About 1.7 input vertices per grid point: some lose their nearest grid point to a nearer one
 * and take the next. */
static void test_planar_crowded(void **state)
{
    (void)state;
    assert_true(check_planar(21, 0.3, 4, SRM_SNAP_ALL).not_nearest > 0);
}

/* Grid coarser than the input, similar, and finer: several input vertices per grid point,
 * about one, and several grid points per input vertex. */
static void test_planar_coarse_grid(void **state)
{
    (void)state;
    check_planar(17, 0.3, 2, SRM_SNAP_ALL);
}

static void test_planar_similar_grid(void **state)
{
    (void)state;
    planar_counts k = check_planar(17, 0.3, 4, SRM_SNAP_ALL);
    assert_true(k.moved_neighbours > 0); /* the area rule, not a ban on moved neighbours */
}

static void test_planar_fine_grid(void **state)
{
    (void)state;
    check_planar(9, 0.3, 5, SRM_SNAP_ALL);
}

/* A smaller radius takes only the input vertices that close to their grid point, all of them
 * that it can (the same maximality). */
static void test_planar_radius(void **state)
{
    (void)state;
    check_planar(17, 0.3, 4, 0.25);
}

/* An interior input vertex next to the boundary does not pull a boundary grid point inside (it
 * would notch the boundary): the square's four corners and one vertex 0.02 above the bottom side,
 * whose nearest grid point is on that side. */
static void test_boundary_kept(void **state)
{
    (void)state;
    static const double inner[1][2] = {{0.3, 0.02}};
    static const uint32_t T[12] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    planar_case c;
    crafted_setup(&c, inner, 1, T, 4);
    assert_int_equal(c.stats.snapped, 0);
    assert_memory_equal(c.grid, c.out.positions, 3 * c.out.vertex_count * sizeof(double));
    planar_free(&c);
    /* moved up to 0.2, its nearest grid point is interior and it is taken */
    static const double up[1][2] = {{0.3, 0.2}};
    crafted_setup(&c, up, 1, T, 4);
    assert_int_equal(c.stats.snapped, 1);
    planar_free(&c);
}

/* A grid point on a base edge (here the square's diagonal) moves only for an input vertex whose
 * nearest grid point it is, and only while its neighbours stay: then it stays in its Voronoi
 * cell. */
static void test_base_edge_rules(void **state)
{
    (void)state;
    static const uint32_t T1[12] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    static const uint32_t T2[18] = {0, 1, 4, 1, 2, 4, 2, 3, 5, 3, 0, 5, 0, 4, 5, 4, 2, 5};
    planar_case c;
    /* on the diagonal, 0.48 steps from the base vertex (0, 0) and 0.52 from the diagonal's
     * next grid point (1/4, 1/4), which is not its nearest: nothing moves */
    static const double near_corner[1][2] = {{0.12, 0.12}};
    crafted_setup(&c, near_corner, 1, T1, 4);
    assert_int_equal(c.stats.snapped, 0);
    planar_free(&c);
    /* next to the interior grid point (3/4, 1/2), which it takes first; the second is nearest to
     * the diagonal's (1/2, 1/2), a neighbour of it, which therefore stays */
    static const double pair[2][2] = {{0.74, 0.5}, {0.52, 0.48}};
    crafted_setup(&c, pair, 2, T2, 6);
    assert_true(moved(&c, grid_vertex(&c, 0.75, 0.5)));
    assert_false(moved(&c, grid_vertex(&c, 0.5, 0.5)));
    planar_free(&c);
}

/* Where the map bends, input vertices in a line on the surface can sit at the three corners of a
 * grid triangle in the domain: the domain rule lets all three snap, the surface rule keeps the
 * sliver out. Here u places a, b, c exactly on the grid points (1/2, 1/4), (3/4, 1/4), (3/4, 1/2)
 * while c lies between a and b on the surface. */
static void test_surface_sliver_refused(void **state)
{
    (void)state;
    static const double xy[3][2] = {{0.5, 0.25}, {0.75, 0.25}, {0.625, 0.25}};
    static const uint32_t T[24] = {0, 1, 4, 1, 5, 4, 1, 2, 5, 4, 5, 6,
                                   5, 2, 6, 6, 2, 3, 6, 3, 4, 4, 3, 0};
    planar_case c;
    crafted_build(&c, xy, 3, T, 8);
    c.uv[6] = square_uv(0.75, 0.5); /* the bent map */
    planar_snap(&c, SRM_SNAP_ALL);
    assert_int_equal(c.stats.snapped, 2);
    assert_false(moved(&c, grid_vertex(&c, 0.75, 0.5)));
    planar_free(&c);
}

/* A move that keeps every area but turns output triangles over against the input is refused:
 * u puts v on the grid point (1/2, 1/4), but on the surface v lies at (1/2, -1/4), below the
 * star's lower edge, where the two triangles on that edge would face down. */
static void test_surface_turn_refused(void **state)
{
    (void)state;
    static const double xy[1][2] = {{0.5, -0.25}};
    static const uint32_t T[12] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    planar_case c;
    crafted_build(&c, xy, 1, T, 4);
    c.uv[4] = square_uv(0.5, 0.25);
    for (size_t w = 0; w < c.out.vertex_count; w++)
        c.source[w] = 1; /* faces up */
    planar_snap(&c, SRM_SNAP_ALL);
    assert_int_equal(c.stats.snapped, 0);
    assert_memory_equal(c.grid, c.out.positions, 3 * c.out.vertex_count * sizeof(double));
    planar_free(&c);
}

/* Snapping onto edges as well: each output vertex moved but not onto an input vertex lies on an
 * edge of the input face under it, within the edge radius of its grid point and in its grid
 * point's base face, or for a point on the base edge (the diagonal) in either face, as many as
 * the stats count (some, also from the diagonal, some of those across it, and for input faces
 * across it, never from the boundary); every output triangle still keeps a third of its area
 * (the output is its own domain: across the diagonal too). */
static void check_planar_edges(double edge_radius)
{
    planar_case c;
    planar_prepare(&c, 9, 0.3, 5);
    locate_sources(&c);
    planar_snap_edges(&c, SRM_SNAP_ALL, edge_radius);
    uint32_t on_edges = 0, across = 0, on_base = 0, over_base = 0;
    for (size_t f = 0; f < c.out.face_count; f++)
        assert_true(signed_area(c.out.positions, c.out.triangles + 3 * f) >=
                    (1.0 / 3.0 - 1e-9) * signed_area(c.grid, c.out.triangles + 3 * f));
    for (uint32_t w = 0; w < c.out.vertex_count; w++) {
        if (!moved(&c, w) || snapped_input(&c, w) != SRM_NONE) continue;
        on_edges++;
        on_base += on_base_edge(&c.ref, w); /* the diagonal, never the boundary */
        assert_false(on_square_boundary(c.grid + 3 * (size_t)w));
        const double *p = c.out.positions + 3 * (size_t)w;
        assert_true(edge_distance(&c.in, c.source[w], p) < 1e-12);
        assert_true(grid_distance(c.ref.site[w].face, c.ref.n, p, c.grid + 3 * (size_t)w) <=
                    edge_radius + 1e-9);
        const uint32_t f = c.ref.site[w].face;
        if (!in_face(f, p)) { /* only a diagonal point goes into the face across */
            assert_true(on_base_edge(&c.ref, w));
            assert_true(in_face(1 - f, p));
            over_base++;
        }
        const uint32_t *t = c.in.triangles + 3 * (size_t)c.source[w];
        across += c.uv[t[0]].face != c.uv[t[1]].face || c.uv[t[0]].face != c.uv[t[2]].face;
    }
    assert_int_equal(on_edges, c.stats.snapped_to_edges);
    assert_true(on_edges > 0);
    assert_true(across > 0); /* input faces over the base edge (the diagonal) count too */
    assert_true(on_base > 0);
    if (edge_radius == SRM_SNAP_ALL) assert_true(over_base > 0);
    planar_free(&c);
}

/* A warp of the square that keeps its sides, wavy at the scale of the level-4 grid (period
 * two grid steps, the Jacobian's diagonal between 0.2 and 1.8): the map u of the warped test
 * below. A map nearly affine over a grid star keeps area ratios, so the domain and the surface
 * rule would agree; this one makes them differ. */
static void warp(const double p[3], double out[3])
{
    const double a = 0.016, k = 16 * 3.14159265358979324, pi = 3.14159265358979324;
    out[0] = p[0] + a * sin(k * p[0]) * sin(pi * p[1]);
    out[1] = p[1] + a * sin(k * p[1]) * sin(pi * p[0]);
    out[2] = 0;
}

/* The point the warp takes to q (Newton's method; the warp is close to the identity). */
static void unwarp(const double q[3], double p[3])
{
    memcpy(p, q, 3 * sizeof(double));
    for (int it = 0; it < 50; it++) {
        double f[3], fx[3], fy[3], h = 1e-7, e[3] = {p[0] + h, p[1], 0}, g[3] = {p[0], p[1] + h, 0};
        warp(p, f), warp(e, fx), warp(g, fy);
        double a = (fx[0] - f[0]) / h, b = (fy[0] - f[0]) / h, c = (fx[1] - f[1]) / h,
               d = (fy[1] - f[1]) / h;
        double rx = q[0] - f[0], ry = q[1] - f[1], det = a * d - b * c;
        p[0] += (d * rx - b * ry) / det, p[1] += (a * ry - c * rx) / det;
    }
}

/* Where output vertex w sits in the domain: its grid point, u of the input vertex it moved
 * onto, or u interpolated along the input edge it moved onto. */
static void domain_position(const planar_case *c, uint32_t w, double d[3])
{
    const double *p = c->out.positions + 3 * (size_t)w;
    if (!moved(c, w)) {
        site_position(&c->ref, w, d);
        return;
    }
    uint32_t v = snapped_input(c, w);
    if (v != SRM_NONE) {
        warp(p, d);
        return;
    }
    const uint32_t *t = c->in.triangles + 3 * (size_t)c->source[w];
    for (int k = 0; k < 3; k++) {
        const double *a = c->in.positions + 3 * (size_t)t[k],
                     *b = c->in.positions + 3 * (size_t)t[(k + 1) % 3];
        double ab = hypot(b[0] - a[0], b[1] - a[1]), ap = hypot(p[0] - a[0], p[1] - a[1]),
               pb = hypot(b[0] - p[0], b[1] - p[1]);
        if (ap + pb > ab * (1 + 1e-12)) continue;
        double wa[3], wb[3], x = ap / ab;
        warp(a, wa), warp(b, wb);
        for (int m = 0; m < 3; m++)
            d[m] = (1 - x) * wa[m] + x * wb[m];
        return;
    }
    fail_msg("output vertex %u moved off its input face's edges", w);
}

/* With u warped against the surface (the plane), the domain rule and the surface rule differ:
 * each must hold on its own, for moves onto vertices and onto edges. */
static void test_warped_rules(void **state)
{
    (void)state;
    planar_case c;
    planar_prepare(&c, 17, 0.3, 4);
    for (size_t v = 0; v < c.in.vertex_count; v++) {
        double q[3];
        warp(c.in.positions + 3 * v, q);
        c.uv[v] = square_uv(q[0], q[1]);
    }
    /* resampled: the surface point whose u is the grid point */
    for (uint32_t w = 0; w < c.out.vertex_count; w++) {
        double g[3];
        site_position(&c.ref, w, g);
        unwarp(g, c.grid + 3 * (size_t)w);
        memcpy(c.out.positions + 3 * (size_t)w, c.grid + 3 * (size_t)w, 3 * sizeof(double));
    }
    locate_sources(&c);
    planar_snap_edges(&c, SRM_SNAP_ALL, 1.0);
    assert_true(c.stats.snapped > 0 && c.stats.snapped_to_edges > 0);
    double *dom = malloc(3 * c.out.vertex_count * sizeof *dom);
    for (uint32_t w = 0; w < c.out.vertex_count; w++)
        domain_position(&c, w, dom + 3 * (size_t)w);
    double *sites = malloc(3 * c.out.vertex_count * sizeof *sites);
    for (uint32_t w = 0; w < c.out.vertex_count; w++)
        site_position(&c.ref, w, sites + 3 * (size_t)w);
    for (size_t f = 0; f < c.out.face_count; f++) {
        const uint32_t *t = c.out.triangles + 3 * f;
        assert_true(signed_area(dom, t) >= (1.0 / 3.0 - 1e-9) * signed_area(sites, t));
        assert_true(signed_area(c.out.positions, t) >= (1.0 / 3.0 - 1e-9) * signed_area(c.grid, t));
    }
    free(sites);
    free(dom);
    planar_free(&c);
}

static void test_planar_edges(void **state)
{
    (void)state;
    check_planar_edges(0.25);
    check_planar_edges(SRM_SNAP_ALL);
}

/* ---- a flat hexagon of six base faces around base vertex 0 ---- */

static const double HEX_PI = 3.14159265358979323846;

/* Base vertex 0 at the centre, 1..6 at angles (k − 1)·60° on the unit circle. */
static void hexagon_point(uint32_t k, double p[2])
{
    const double a = (double)(k - 1) * HEX_PI / 3.0;
    p[0] = k ? cos(a) : 0.0, p[1] = k ? sin(a) : 0.0;
}

/* u of plane point (x, y) of the hexagon: base face k = (0, k + 1, (k + 1) % 6 + 1) by its angle. */
static srm_uv hexagon_uv(double x, double y)
{
    double t = atan2(y, x);
    if (t < 0) t += 2 * HEX_PI;
    uint32_t k = (uint32_t)(t / (HEX_PI / 3.0));
    if (k > 5) k = 5;
    double b[2], c[2];
    hexagon_point(k + 1, b), hexagon_point((k + 1) % 6 + 1, c);
    double det = b[0] * c[1] - b[1] * c[0], u = (x * c[1] - y * c[0]) / det,
           v = (b[0] * y - b[1] * x) / det;
    return (srm_uv){k, {1 - u - v, u, v}};
}

/* One input face reaches over three base faces around the centre: P0 in face 0, P1 in face 1
 * and P3 in face 3, which shares no edge with faces 0 and 1. Grid points of faces 0 and 1 near
 * its edge P0–P1 lay out both ends of that edge, though not P3: the edge counts, and some of
 * them move onto it (in the plane every move pays). */
static void test_edge_of_a_face_over_three_base_faces(void **state)
{
    (void)state;
    uint32_t base_tri[18];
    for (uint32_t k = 0; k < 6; k++)
        base_tri[3 * k] = 0, base_tri[3 * k + 1] = k + 1, base_tri[3 * k + 2] = (k + 1) % 6 + 1;
    srm_topo base_topo, in_topo;
    SRM_ASSERT_OK(srm_topo_build(&base_topo, base_tri, 6, 7, NULL));
    /* input: P0, P1, P3 (vertices 0-2), then the hexagon's corners (3-8) */
    const double ang[3] = {30, 90, 220};
    srm_mesh in;
    SRM_ASSERT_OK(srm_mesh_init(&in, 9, 10));
    for (int i = 0; i < 3; i++) {
        double *p = in.positions + 3 * i;
        p[0] = 0.3 * cos(ang[i] * HEX_PI / 180);
        p[1] = 0.3 * sin(ang[i] * HEX_PI / 180);
        p[2] = 0;
    }
    for (uint32_t k = 1; k <= 6; k++) {
        double *p = in.positions + 3 * (2 + k), q[2];
        hexagon_point(k, q);
        p[0] = q[0], p[1] = q[1], p[2] = 0;
    }
    static const uint32_t tri[30] = {0, 1, 2, 0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 6,
                                     1, 6, 2, 2, 6, 7, 2, 7, 8, 2, 8, 3, 2, 3, 0};
    memcpy(in.triangles, tri, sizeof tri);
    double area = 0;
    for (size_t f = 0; f < in.face_count; f++) {
        assert_true(signed_area(in.positions, in.triangles + 3 * f) > 0);
        area += signed_area(in.positions, in.triangles + 3 * f);
    }
    SRM_ASSERT_NEAR(area, 1.5 * sqrt(3.0), 1e-12); /* the input tiles the hexagon */
    SRM_ASSERT_OK(srm_topo_build(&in_topo, in.triangles, 10, 9, NULL));
    srm_uv uv[9];
    for (int v = 0; v < 9; v++) uv[v] = hexagon_uv(in.positions[3 * v], in.positions[3 * v + 1]);
    assert_true(uv[0].face == 0 && uv[1].face == 1 && uv[2].face == 3);
    srm_refinement ref;
    SRM_ASSERT_OK(srm_refine_build(&ref, &base_topo, 4, NULL));
    srm_mesh out;
    SRM_ASSERT_OK(srm_mesh_init(&out, ref.vertex_count, srm_refine_face_count(&ref, 4)));
    srm_refine_faces(&ref, 4, out.triangles);
    uint32_t *source = malloc(out.vertex_count * sizeof *source);
    for (uint32_t w = 0; w < ref.vertex_count; w++) {
        const srm_sample_site *s = &ref.site[w];
        double b[3] = {(double)(ref.n - s->i - s->j) / ref.n, (double)s->i / ref.n,
                       (double)s->j / ref.n}, *p = out.positions + 3 * (size_t)w;
        p[0] = p[1] = p[2] = 0;
        for (int k = 0; k < 3; k++) {
            double q[2];
            hexagon_point(base_tri[3 * s->face + k], q);
            p[0] += b[k] * q[0], p[1] += b[k] * q[1];
        }
        source[w] = SRM_NONE;
        for (uint32_t f = 0; f < 10 && source[w] == SRM_NONE; f++) {
            const uint32_t *t = in.triangles + 3 * f;
            bool inside = true;
            for (int k = 0; k < 3; k++) {
                const double *a = in.positions + 3 * t[k], *c = in.positions + 3 * t[(k + 1) % 3];
                inside = inside && (c[0] - a[0]) * (p[1] - a[1]) - (c[1] - a[1]) * (p[0] - a[0]) >=
                                       -1e-12;
            }
            if (inside) source[w] = f;
        }
        assert_true(source[w] != SRM_NONE);
    }
    srm_snap_stats stats;
    SRM_ASSERT_OK(srm_snap_samples(&ref, &in, &in_topo, uv, 9, SRM_SNAP_ALL, SRM_SNAP_ALL, &out,
                                   source, &stats, NULL));
    uint32_t onto = 0; /* moved from face 0 or 1 onto the edge P0-P1 of the face over three */
    for (uint32_t w = 0; w < ref.vertex_count; w++) {
        if (source[w] != 0 || ref.site[w].face > 1) continue;
        const double *p = out.positions + 3 * (size_t)w, *a = in.positions, *b = in.positions + 3;
        double cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        onto += fabs(cross) < 1e-12 && (p[0] - a[0]) * (b[0] - p[0]) + (p[1] - a[1]) * (b[1] - p[1]) > 0;
    }
    assert_true(stats.snapped_to_edges > 0);
    assert_true(onto > 0);
    free(source);
    srm_mesh_free(&out);
    srm_refine_free(&ref);
    srm_topo_free(&in_topo);
    srm_topo_free(&base_topo);
    srm_mesh_free(&in);
}

/* A roof over the square: z = 0.3 |x - 4/9|, creased along x = 4/9, where the 10 x 10 input
 * grid has a line of edges and the level-5 grid (steps of 1/32) none; the input is planar on
 * either side, so every point of it is lifted exactly. */
#define CREASE (4.0 / 9.0)
static double roof(double x)
{
    return 0.3 * fabs(x - CREASE);
}

/* Grid steps (in the metric of grid point w's face) from w to the edges of input face f on the
 * crease (crease) or off it (!crease); INFINITY when f has none. */
static double edge_reach(const planar_case *c, uint32_t w, uint32_t f, bool crease)
{
    const uint32_t *t = c->in.triangles + 3 * (size_t)f;
    double best = INFINITY;
    for (int k = 0; k < 3; k++) {
        const double *a = c->in.positions + 3 * (size_t)t[k],
                     *b = c->in.positions + 3 * (size_t)t[(k + 1) % 3];
        if ((fabs(a[0] - CREASE) < 1e-12 && fabs(b[0] - CREASE) < 1e-12) != crease) continue;
        for (int s = 0; s <= 1000; s++) {
            double q[2] = {a[0] + (b[0] - a[0]) * s / 1000.0, a[1] + (b[1] - a[1]) * s / 1000.0};
            best = fmin(best,
                        grid_distance(c->ref.site[w].face, c->ref.n, c->grid + 3 * (size_t)w, q));
        }
    }
    return best;
}

/* Near a face's corner an output vertex may be within reach of several of its edges; it takes
 * the one whose move gains most, the crease, not the nearest. Every output vertex moved onto an
 * edge whose resampled star spans the crease, and whose input face has the crease within reach,
 * sits on it, and some do (also some that were nearer another edge). */
static void test_edges_prefer_the_crease(void **state)
{
    (void)state;
    planar_case c;
    memset(&c, 0, sizeof c);
    jittered_grid(10, 0, &c.in);
    for (size_t v = 0; v < c.in.vertex_count; v++) { /* thin strips on either side of the crease */
        double *p = c.in.positions + 3 * v;
        if (fabs(p[0] - 3.0 / 9) < 1e-9) p[0] = CREASE - 0.01;
        if (fabs(p[0] - 5.0 / 9) < 1e-9) p[0] = CREASE + 0.01;
        p[2] = roof(p[0]);
    }
    planar_build(&c, 5);
    for (size_t w = 0; w < c.out.vertex_count; w++)
        c.grid[3 * w + 2] = c.out.positions[3 * w + 2] = roof(c.grid[3 * w]);
    locate_sources(&c);
    planar_snap_edges(&c, SRM_SNAP_ALL, SRM_SNAP_ALL);
    uint32_t on_crease = 0, nearer_other = 0;
    for (uint32_t w = 0; w < c.out.vertex_count; w++) {
        if (!moved(&c, w) || snapped_input(&c, w) != SRM_NONE) continue;
        bool left = false, right = false;
        for (size_t f = 0; f < c.out.face_count; f++) {
            const uint32_t *t = c.out.triangles + 3 * f;
            if (t[0] != w && t[1] != w && t[2] != w) continue;
            for (int k = 0; k < 3; k++) {
                left = left || c.grid[3 * (size_t)t[k]] < CREASE;
                right = right || c.grid[3 * (size_t)t[k]] > CREASE;
            }
        }
        const double reach = edge_reach(&c, w, c.source[w], true);
        if (!left || !right || !(reach <= SRM_SNAP_ALL - 1e-6)) continue;
        assert_true(fabs(c.out.positions[3 * (size_t)w] - CREASE) < 1e-12);
        on_crease++;
        nearer_other += edge_reach(&c, w, c.source[w], false) < reach - 1e-3;
    }
    assert_true(on_crease > 0);
    assert_true(nearer_other > 0);
    planar_free(&c);
}

/* The square rolled isometrically onto a cylinder of radius 0.3 (about the x axis). */
static void roll(double *p)
{
    const double radius = 0.3;
    double y = p[1];
    p[1] = radius * sin(y / radius), p[2] = radius * (1 - cos(y / radius));
}

/* On a curved surface a move must remove a deeper tip than the sagitta it adds by lengthening
 * output edges; on the plane every move pays. The same input rolled onto a cylinder (the
 * parameterization unchanged) therefore snaps fewer of its vertices, and those it snaps sit
 * bit for bit on input vertices. */
static void test_curved_moves_pay_off(void **state)
{
    (void)state;
    uint32_t snapped[2];
    for (int rolled = 0; rolled < 2; rolled++) {
        planar_case c;
        planar_prepare(&c, 17, 0.3, 4);
        if (rolled) {
            for (size_t v = 0; v < c.in.vertex_count; v++)
                roll(c.in.positions + 3 * v);
            for (size_t w = 0; w < c.out.vertex_count; w++)
                roll(c.out.positions + 3 * w), roll(c.grid + 3 * w);
        }
        planar_snap(&c, SRM_SNAP_ALL);
        snapped[rolled] = c.stats.snapped;
        for (uint32_t w = 0; w < c.out.vertex_count; w++)
            if (moved(&c, w)) assert_int_not_equal(snapped_input(&c, w), SRM_NONE);
        planar_free(&c);
    }
    assert_true(snapped[1] > 0);
    assert_true(snapped[1] < snapped[0]);
}

/* Each allocation of the snapping fails once in turn: the call ends in SRM_ERR_NOMEM with a
 * message and the output untouched, or succeeds; no block is left either way. */
static void test_allocation_failures(void **state)
{
    (void)state;
    planar_case c;
    planar_prepare(&c, 9, 0.3, 3);
    locate_sources(&c);
    size_t nomem = 0;
    for (size_t n = 1;; n++) {
        srm_test_counting_hooks f = {0, n, 0, 0};
        srm_allocator a = srm_test_counting_allocator(&f);
        srm_set_allocator(&a);
        srm_error err;
        srm_error_clear(&err);
        memcpy(c.out.positions, c.grid, 3 * c.out.vertex_count * sizeof(double));
        srm_status st =
            srm_snap_samples(&c.ref, &c.in, &c.in_topo, c.uv, (uint32_t)c.in.vertex_count,
                             SRM_SNAP_ALL, SRM_SNAP_ALL, &c.out, c.source, &c.stats, &err);
        srm_set_allocator(NULL);
        if (f.live != 0) fail_msg("allocation %zu failing leaks %ld blocks", n, f.live);
        if (st == SRM_OK && f.failed == 0) break;
        assert_int_equal(st, SRM_ERR_NOMEM);
        assert_true(err.message[0] != '\0');
        assert_memory_equal(c.out.positions, c.grid, 3 * c.out.vertex_count * sizeof(double));
        nomem++;
    }
    assert_true(nomem >= 6); /* candidates, owners, resampled copy, edge points, the CSR pair */
    planar_free(&c);
}

/* Snapping twice gives the same positions (the second pass takes the same grid points). */
static void test_idempotent(void **state)
{
    (void)state;
    planar_case c;
    planar_setup(&c, 13, 0.3, 4, SRM_SNAP_ALL);
    double *once = malloc(3 * c.out.vertex_count * sizeof *once);
    memcpy(once, c.out.positions, 3 * c.out.vertex_count * sizeof *once);
    srm_snap_stats again;
    SRM_ASSERT_OK(srm_snap_samples(&c.ref, &c.in, &c.in_topo, c.uv, (uint32_t)c.in.vertex_count,
                                   SRM_SNAP_ALL, 0, &c.out, c.source, &again, NULL));
    assert_memory_equal(once, c.out.positions, 3 * c.out.vertex_count * sizeof *once);
    free(once);
    planar_free(&c);
}

/* An icosphere with every vertex pushed radially by up to ±1 %: noise the output would cut. */
static void noisy_sphere(srm_mesh *m)
{
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", m, NULL));
    for (size_t v = 0; v < m->vertex_count; v++) {
        double s = 1 + 0.01 * (2 * hash01((uint32_t)v + 7u) - 1);
        for (int k = 0; k < 3; k++)
            m->positions[3 * v + k] *= s;
    }
}

static double rms_at_input_vertices(const srm_mesh *in, const srm_mesh *out, uint32_t *exact,
                                    double tol)
{
    double *d = malloc(in->vertex_count * sizeof *d), sum = 0;
    SRM_ASSERT_OK(srm_vertex_distances(in, out, 1, d, NULL));
    *exact = 0;
    for (size_t v = 0; v < in->vertex_count; v++) {
        sum += d[v] * d[v];
        if (d[v] <= tol) (*exact)++;
    }
    free(d);
    return sqrt(sum / in->vertex_count);
}

static void test_remesh_passes_through_input(void **state)
{
    (void)state;
    srm_mesh in = {0};
    noisy_sphere(&in);
    srm_options opt;
    srm_options_default(&opt);
    opt.chart.base_vertices = 60;
    opt.level = 4; /* ~4x the input's vertices */
    opt.fit = 0;   /* the output on the input: snapped vertices exactly on theirs */
    assert_true(opt.snap == SRM_SNAP_ALL && opt.snap_edges == SRM_SNAP_ALL); /* the defaults */
    opt.snap_edges = 0; /* first onto vertices only */
    srm_result *with = NULL, *without = NULL;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &with, NULL));
    opt.snap = 0;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &without, NULL));
    srm_result *bad = NULL;
    srm_error err;
    srm_error_clear(&err);
    opt.snap = 1.5; /* beyond any grid point's neighbours */
    assert_int_equal(srm_remesh(&in, &opt, &bad, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "snapping radius"));
    assert_null(bad);
    check_remesh_invariants(&in, with);
    assert_int_equal(without->stats.output.snapped_vertices, 0);
    assert_true(with->stats.output.snapped_vertices > in.vertex_count / 2);
    uint32_t exact_with, exact_without;
    double rms_with = rms_at_input_vertices(&in, &with->mesh, &exact_with, 1e-12);
    double rms_without = rms_at_input_vertices(&in, &without->mesh, &exact_without, 1e-12);
    /* each snapped output vertex lies on its own input vertex (the unfolding may move a few) */
    assert_true(exact_with + with->stats.output.unfolded_vertices >=
                with->stats.output.snapped_vertices);
    assert_true(exact_with > exact_without + with->stats.output.snapped_vertices / 2);
    assert_true(rms_with < 0.5 * rms_without);
    /* onto edges as well (the default): closer to the input again, on both sides */
    srm_result *edges = NULL;
    srm_options_default(&opt);
    opt.chart.base_vertices = 60;
    opt.level = 4;
    SRM_ASSERT_OK(srm_remesh(&in, &opt, &edges, NULL));
    check_remesh_invariants(&in, edges);
    assert_true(edges->stats.output.snapped_to_edges > 0);
    assert_int_equal(with->stats.output.snapped_to_edges, 0);
    srm_distance_result d_with, d_edges;
    SRM_ASSERT_OK(srm_mesh_distance(&in, &with->mesh, NULL, &d_with, NULL));
    SRM_ASSERT_OK(srm_mesh_distance(&in, &edges->mesh, NULL, &d_edges, NULL));
    assert_true(d_edges.both.rms < d_with.both.rms);
    opt.snap_edges = -1;
    assert_int_equal(srm_remesh(&in, &opt, &bad, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "edge snapping radius"));
    assert_null(bad);
    srm_result_free(edges);
    srm_result_free(with);
    srm_result_free(without);
    srm_mesh_free(&in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planar_coarse_grid),
        cmocka_unit_test(test_planar_similar_grid),
        cmocka_unit_test(test_planar_fine_grid),
        cmocka_unit_test(test_planar_crowded),
        cmocka_unit_test(test_planar_radius),
        cmocka_unit_test(test_boundary_kept),
        cmocka_unit_test(test_base_edge_rules),
        cmocka_unit_test(test_surface_sliver_refused),
        cmocka_unit_test(test_surface_turn_refused),
        cmocka_unit_test(test_planar_edges),
        cmocka_unit_test(test_edges_prefer_the_crease),
        cmocka_unit_test(test_edge_of_a_face_over_three_base_faces),
        cmocka_unit_test(test_warped_rules),
        cmocka_unit_test(test_curved_moves_pay_off),
        cmocka_unit_test(test_allocation_failures),
        cmocka_unit_test(test_idempotent),
        cmocka_unit_test(test_remesh_passes_through_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
