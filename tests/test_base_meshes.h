/* Small base meshes with their atlases for the differential-structure tests (test_diffstruct.c,
 * test_diamond.c): closed fans and bipyramids of every valence, open fans, an icosahedron and a
 * grid. */
#ifndef SRM_TEST_BASE_MESHES_H
#define SRM_TEST_BASE_MESHES_H

#include "testutil.h"

#include <math.h>

#include "param/param.h"

static const double PI = 3.14159265358979323846;

/* ---- small base meshes ---- */

typedef struct base {
    srm_mesh mesh;
    srm_topo topo;
    srm_atlas atlas;
    const char *name;
} base;

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double rnd(void) /* uniform in [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}
static void rnd_bary(double b[3])
{
    double u = rnd(), v = rnd();
    if (u + v > 1.0) {
        u = 1.0 - u;
        v = 1.0 - v;
    }
    b[0] = 1.0 - u - v;
    b[1] = u;
    b[2] = v;
}

static void base_alloc(base *b, uint32_t nv, uint32_t nf, const char *name)
{
    SRM_ASSERT_OK(srm_mesh_init(&b->mesh, nv, nf));
    b->name = name;
}
static void base_finish(base *b, double h)
{
    srm_chart_params p;
    srm_chart_params_default(&p);
    p.h = h;
    SRM_ASSERT_OK(srm_topo_build(&b->topo, b->mesh.triangles, b->mesh.face_count,
                                 b->mesh.vertex_count, NULL));
    SRM_ASSERT_OK(srm_atlas_build(&b->atlas, &b->topo, &p, NULL));
}
static void base_free(base *b)
{
    srm_atlas_free(&b->atlas);
    srm_topo_free(&b->topo);
    srm_mesh_free(&b->mesh);
}
static void set_pos(base *b, uint32_t v, double x, double y, double z)
{
    b->mesh.positions[3 * v] = x;
    b->mesh.positions[3 * v + 1] = y;
    b->mesh.positions[3 * v + 2] = z;
}
static void set_tri(base *b, uint32_t f, uint32_t a, uint32_t c, uint32_t d)
{
    b->mesh.triangles[3 * f] = a;
    b->mesh.triangles[3 * f + 1] = c;
    b->mesh.triangles[3 * f + 2] = d;
}

/* Centre 0 with k faces to rim vertices 1..; closed: the rim is a full circle (centre
 * interior of valence k); open: a half circle (centre on the boundary, k faces). */
static void make_fan(base *b, uint32_t k, bool closed, double h)
{
    uint32_t rim = closed ? k : k + 1;
    base_alloc(b, rim + 1, k, closed ? "closed fan" : "open fan");
    set_pos(b, 0, 0, 0, 0);
    for (uint32_t i = 0; i < rim; i++) {
        double a = closed ? 2 * PI * i / k : PI * i / k;
        set_pos(b, 1 + i, cos(a), sin(a), 0);
    }
    for (uint32_t i = 0; i < k; i++)
        set_tri(b, i, 0, 1 + i, 1 + (i + 1) % rim);
    base_finish(b, h);
}

/* Equator 0..n−1, apexes n (top) and n+1 (bottom): apexes have valence n, equator 4. */
static void make_bipyramid(base *b, uint32_t n, double h)
{
    base_alloc(b, n + 2, 2 * n, "bipyramid");
    for (uint32_t i = 0; i < n; i++)
        set_pos(b, i, cos(2 * PI * i / n), sin(2 * PI * i / n), 0);
    set_pos(b, n, 0, 0, 1);
    set_pos(b, n + 1, 0, 0, -1);
    for (uint32_t i = 0; i < n; i++) {
        set_tri(b, 2 * i, i, (i + 1) % n, n);
        set_tri(b, 2 * i + 1, (i + 1) % n, i, n + 1);
    }
    base_finish(b, h);
}

static void make_icosahedron(base *b, double h)
{
    base_alloc(b, 12, 20, "icosahedron");
    set_pos(b, 0, 0, 0, 1);
    set_pos(b, 11, 0, 0, -1);
    for (uint32_t i = 0; i < 5; i++) {
        double z = 1.0 / sqrt(5.0), r = 2.0 / sqrt(5.0);
        set_pos(b, 1 + i, r * cos(2 * PI * i / 5), r * sin(2 * PI * i / 5), z);
        set_pos(b, 6 + i, r * cos(2 * PI * (i + 0.5) / 5), r * sin(2 * PI * (i + 0.5) / 5), -z);
    }
    for (uint32_t i = 0; i < 5; i++) {
        uint32_t u0 = 1 + i, u1 = 1 + (i + 1) % 5, l0 = 6 + i, l1 = 6 + (i + 1) % 5;
        set_tri(b, 4 * i, 0, u0, u1);
        set_tri(b, 4 * i + 1, u0, l0, u1);
        set_tri(b, 4 * i + 2, u1, l0, l1);
        set_tri(b, 4 * i + 3, l0, 11, l1);
    }
    base_finish(b, h);
}

/* (k+1)² grid split along one diagonal: interior vertices have valence 6, corners 2 or 3. */
static void make_grid(base *b, uint32_t k, double h)
{
    base_alloc(b, (k + 1) * (k + 1), 2 * k * k, "grid");
    for (uint32_t j = 0; j <= k; j++)
        for (uint32_t i = 0; i <= k; i++)
            set_pos(b, j * (k + 1) + i, i, j, 0);
    uint32_t f = 0;
    for (uint32_t j = 0; j < k; j++)
        for (uint32_t i = 0; i < k; i++) {
            uint32_t v00 = j * (k + 1) + i, v10 = v00 + 1, v01 = v00 + k + 1, v11 = v01 + 1;
            set_tri(b, f++, v00, v10, v11);
            set_tri(b, f++, v00, v11, v01);
        }
    base_finish(b, h);
}

/* Every test base mesh for parameter h: fans of valence 3..10 (closed and open), bipyramids
 * with apexes of valence 3..10, the icosahedron, a grid. Returns the count. */
#define MAX_BASES 32
static uint32_t make_all(base *bs, double h)
{
    uint32_t c = 0;
    for (uint32_t n = 3; n <= 10; n++)
        make_fan(&bs[c++], n, true, h);
    for (uint32_t n = 1; n <= 6; n++)
        make_fan(&bs[c++], n, false, h);
    for (uint32_t n = 3; n <= 10; n++)
        make_bipyramid(&bs[c++], n, h);
    make_icosahedron(&bs[c++], h);
    make_grid(&bs[c++], 3, h);
    return c;
}
static void free_all(base *bs, uint32_t c)
{
    for (uint32_t i = 0; i < c; i++)
        base_free(&bs[i]);
}

static const double H_VALUES[] = {0.0, 0.5, 1.0};

#endif
