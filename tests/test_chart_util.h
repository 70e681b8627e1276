/* Shared checks of the chartification tests: an independent count of a mesh's Euler
 * characteristic (V − E + F by sorting edge keys) and boundary loops (by walking boundary edges),
 * the verification of a base mesh against its input, and a sphere with a tiny tunnel.
 * Header-only, included by the test_chart*.c, test_basemesh.c, test_models_chart.c and
 * test_squeezed.c executables. */
#ifndef TEST_CHART_UTIL_H
#define TEST_CHART_UTIL_H

#include "testutil.h"

#include "core/core.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline int tcu_cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* χ = used vertices − unique edges + faces, and the number of boundary loops (edges used by
 * one face, chained at their vertices; every vertex of a manifold mesh starts at most one). */
static inline void tcu_topology(const srm_mesh *m, long *euler, long *loops)
{
    size_t nf = m->face_count, nv = m->vertex_count;
    uint64_t *keys = malloc((3 * nf + 1) * sizeof *keys);
    uint64_t *dir = malloc((3 * nf + 1) * sizeof *dir);
    char *used = calloc(nv + 1, 1);
    assert_non_null(keys);
    assert_non_null(dir);
    assert_non_null(used);
    for (size_t f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++) {
            uint64_t a = m->triangles[3 * f + k], b = m->triangles[3 * f + (k + 1) % 3];
            used[a] = 1;
            keys[3 * f + k] = a < b ? (a << 32 | b) : (b << 32 | a);
            dir[3 * f + k] = a << 32 | b;
        }
    qsort(keys, 3 * nf, sizeof *keys, tcu_cmp_u64);
    qsort(dir, 3 * nf, sizeof *dir, tcu_cmp_u64);
    long edges = 0, nused = 0;
    uint32_t *next = malloc((nv + 1) * sizeof *next);
    assert_non_null(next);
    for (size_t v = 0; v < nv; v++) {
        next[v] = UINT32_MAX;
        nused += used[v];
    }
    for (size_t i = 0; i < 3 * nf;) {
        size_t j = i;
        while (j < 3 * nf && keys[j] == keys[i])
            j++;
        edges++;
        i = j;
    }
    /* boundary half-edges: a→b present but b→a absent */
    long bcount = 0;
    for (size_t i = 0; i < 3 * nf; i++) {
        uint64_t a = dir[i] >> 32, b = dir[i] & 0xffffffffu, rev = b << 32 | a;
        if (!bsearch(&rev, dir, 3 * nf, sizeof *dir, tcu_cmp_u64)) {
            next[a] = (uint32_t)b;
            bcount++;
        }
    }
    long nloops = 0;
    for (size_t v = 0; v < nv; v++) {
        if (next[v] == UINT32_MAX) continue;
        nloops++;
        uint32_t w = (uint32_t)v;
        while (next[w] != UINT32_MAX) {
            uint32_t n = next[w];
            next[w] = UINT32_MAX;
            w = n;
        }
    }
    *euler = nused - edges + (long)nf;
    *loops = nloops;
    free(keys);
    free(dir);
    free(used);
    free(next);
}

/* A procedural or file mesh, cleaned. */
static inline void tcu_load(const char *spec, srm_mesh *m)
{
    srm_error err;
    if (srm_load_mesh(spec, m, NULL, &err) != SRM_OK) fail_msg("loading %s: %s", spec, err.message);
    if (srm_mesh_clean(m, NULL, NULL, &err) != SRM_OK)
        fail_msg("cleaning %s: %s", spec, err.message);
}

static inline void tcu_face_centroid(const srm_mesh *m, uint32_t f, double c[3])
{
    const uint32_t *t = m->triangles + 3 * (size_t)f;
    for (int k = 0; k < 3; k++)
        c[k] = (m->positions[3 * (size_t)t[0] + k] + m->positions[3 * (size_t)t[1] + k] +
                m->positions[3 * (size_t)t[2] + k]) /
               3;
}

/* A sphere (@icosphere:4) with a tiny handle: two triangles a few edges apart replaced by a
 * three-sided tube between them (genus 1, closed). */
static inline void tcu_tiny_tunnel(srm_mesh *m)
{
    srm_mesh s;
    tcu_load("@icosphere:4", &s);
    /* f1: the face whose centroid is closest to (0, 0, 1); f2: the closest face 0.25 away that
     * shares no vertex with it (edges are ~0.08: no edge joins the two) */
    uint32_t f1 = 0, f2 = SRM_NONE;
    double best = INFINITY, c1[3], c[3];
    for (uint32_t f = 0; f < s.face_count; f++) {
        tcu_face_centroid(&s, f, c);
        if (1 - c[2] < best) best = 1 - c[2], f1 = f;
    }
    const uint32_t *a = s.triangles + 3 * (size_t)f1;
    tcu_face_centroid(&s, f1, c1);
    best = INFINITY;
    for (uint32_t f = 0; f < s.face_count; f++) {
        const uint32_t *t = s.triangles + 3 * (size_t)f;
        bool shares = false;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                shares |= t[i] == a[j];
        if (shares) continue;
        tcu_face_centroid(&s, f, c);
        double d = (c[0] - c1[0]) * (c[0] - c1[0]) + (c[1] - c1[1]) * (c[1] - c1[1]) +
                   (c[2] - c1[2]) * (c[2] - c1[2]);
        if (d > 0.25 * 0.25 && d < best) best = d, f2 = f;
    }
    SRM_ASSERT_OK(srm_mesh_init(m, s.vertex_count, s.face_count - 2 + 6));
    memcpy(m->positions, s.positions, 3 * s.vertex_count * sizeof(double));
    size_t nf = 0;
    for (uint32_t f = 0; f < s.face_count; f++)
        if (f != f1 && f != f2)
            memcpy(m->triangles + 3 * nf++, s.triangles + 3 * (size_t)f, 3 * sizeof(uint32_t));
    /* tube: (a0 a1 a2) against (d e f) with a0-e, a1-d, a2-f, quads (a0 a1 d e) (a1 a2 f d)
     * (a2 a0 e f) */
    const uint32_t *b = s.triangles + 3 * (size_t)f2;
    uint32_t A0 = a[0], A1 = a[1], A2 = a[2], D = b[0], E = b[1], F = b[2];
    uint32_t quads[3][4] = {{A0, A1, D, E}, {A1, A2, F, D}, {A2, A0, E, F}};
    for (int q = 0; q < 3; q++) {
        uint32_t t1[3] = {quads[q][0], quads[q][1], quads[q][2]},
                 t2[3] = {quads[q][0], quads[q][2], quads[q][3]};
        memcpy(m->triangles + 3 * nf++, t1, sizeof t1);
        memcpy(m->triangles + 3 * nf++, t2, sizeof t2);
    }
    long chi, loops;
    tcu_topology(m, &chi, &loops);
    assert_int_equal(chi, 0); /* genus 1 */
    assert_int_equal(loops, 0);
    srm_mesh_free(&s);
}

/* The base mesh is valid for its input: same χ and boundary loops, every base vertex used and
 * placed at a vertex of its own tile, no face repeating a vertex, labels in range. */
static inline void tcu_check_base(const srm_mesh *in, const srm_mesh *base, const uint32_t *label)
{
    long chi_in, loops_in, chi_b, loops_b;
    tcu_topology(in, &chi_in, &loops_in);
    tcu_topology(base, &chi_b, &loops_b);
    if (chi_b != chi_in || loops_b != loops_in)
        fail_msg("base: chi %ld, %ld boundary loops; input: chi %ld, %ld loops", chi_b, loops_b,
                 chi_in, loops_in);
    srm_mesh_report rep;
    SRM_ASSERT_OK(srm_mesh_analyze(base, &rep, NULL));
    assert_int_equal(rep.manifold, 1);
    assert_int_equal(rep.oriented, 1);
    assert_int_equal(rep.degenerate_face_count, 0);
    assert_int_equal(rep.duplicate_face_count, 0);
    assert_int_equal(rep.unreferenced_vertex_count, 0);
    srm_mesh_report_free(&rep);
    char *placed = calloc(base->vertex_count + 1, 1);
    assert_non_null(placed);
    for (size_t v = 0; v < in->vertex_count; v++) {
        assert_true(label[v] < base->vertex_count);
        const double *p = in->positions + 3 * v, *q = base->positions + 3 * (size_t)label[v];
        if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) placed[label[v]] = 1;
    }
    for (size_t b = 0; b < base->vertex_count; b++)
        if (!placed[b]) fail_msg("base vertex %zu is not at a vertex of its tile", b);
    free(placed);
}

#endif
