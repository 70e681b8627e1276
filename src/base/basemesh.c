/* The base mesh dual to a tiling (paper §2, "we construct the triangular base mesh by creating a
 * base vertex for each tile, and by connecting the base vertex pairs that correspond to adjacent
 * tiles"): a vertex per tile at its seed, a face per tile corner with the corner triangle's
 * orientation, an edge per tile-boundary curve; then verified (manifold, Euler characteristic,
 * boundary loops, no degenerate or doubled face) so that a bad tiling is an error, never a crash
 * later. See base.h for the data layout. */
#include "base.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void srm_base_free(srm_base *b)
{
    if (!b) return;
    srm_mesh_free(&b->mesh);
    srm_topo_free(&b->topo);
    srm_free(b->corner_face);
    srm_free(b->edge_tile);
    srm_free(b->curve_start);
    srm_free(b->curve_in);
    srm_free(b->curve_out);
    srm_free(b->curve_face);
    srm_free(b->boundary_node_in);
    srm_free(b->boundary_node_out);
    memset(b, 0, sizeof *b);
}

static bool is_corner(const uint32_t *label, const uint32_t *v)
{
    uint32_t a = label[v[0]], b = label[v[1]], c = label[v[2]];
    return a != b && b != c && c != a;
}

static srm_status build_mesh(const srm_mesh *mesh, const srm_topo *topo, const srm_tiling *t,
                             srm_base *b, uint32_t *face_to_corner, srm_error *err)
{
    uint32_t corners = 0;
    for (uint32_t f = 0; f < topo->face_count; f++) {
        face_to_corner[f] = SRM_NONE;
        if (is_corner(t->label, topo->tri + 3 * (size_t)f)) face_to_corner[f] = corners++;
    }
    if (srm_mesh_init(&b->mesh, t->tile_count, corners) != SRM_OK ||
        !(b->corner_face = srm_alloc_array((size_t)corners + 1, sizeof *b->corner_face)))
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory building the base mesh");
    for (uint32_t T = 0; T < t->tile_count; T++)
        memcpy(b->mesh.positions + 3 * (size_t)T, mesh->positions + 3 * (size_t)t->seed[T],
               3 * sizeof(double));
    for (uint32_t f = 0; f < topo->face_count; f++) {
        uint32_t F = face_to_corner[f];
        if (F == SRM_NONE) continue;
        b->corner_face[F] = f;
        for (int k = 0; k < 3; k++)
            b->mesh.triangles[3 * (size_t)F + k] = t->label[topo->tri[3 * (size_t)f + k]];
    }
    return SRM_OK;
}

static int compare_triple(const void *pa, const void *pb)
{
    const uint32_t *a = pa, *b = pb;
    for (int k = 0; k < 4; k++)
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    return 0;
}

static void sort3(uint32_t *v)
{
    uint32_t x;
    if (v[0] > v[1]) {
        x = v[0];
        v[0] = v[1];
        v[1] = x;
    }
    if (v[1] > v[2]) {
        x = v[1];
        v[1] = v[2];
        v[2] = x;
    }
    if (v[0] > v[1]) {
        x = v[0];
        v[0] = v[1];
        v[1] = x;
    }
}

/* Faces on the same three base vertices (a tile with only two neighbours). */
static srm_status check_doubled_faces(const srm_base *b, srm_error *err)
{
    size_t nf = b->mesh.face_count;
    uint32_t *keys = srm_alloc_array(nf + 1, 4 * sizeof *keys);
    if (!keys) return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    for (size_t f = 0; f < nf; f++) {
        memcpy(keys + 4 * f, b->mesh.triangles + 3 * f, 3 * sizeof *keys);
        sort3(keys + 4 * f);
        keys[4 * f + 3] = (uint32_t)f;
    }
    qsort(keys, nf, 4 * sizeof *keys, compare_triple);
    srm_status st = SRM_OK;
    for (size_t i = 1; i < nf && st == SRM_OK; i++)
        if (!memcmp(keys + 4 * i, keys + 4 * (i - 1), 3 * sizeof *keys))
            st = srm_fail(
                err, SRM_ERR_TOPOLOGY,
                "invalid base mesh: base faces %u and %u both join tiles %u, %u and %u (a tile "
                "with only two neighbours: SC)",
                keys[4 * (i - 1) + 3], keys[4 * i + 3], keys[4 * i], keys[4 * i + 1],
                keys[4 * i + 2]);
    srm_free(keys);
    return st;
}

static srm_status check_geometry(const srm_base *b, srm_error *err)
{
    const double *p = b->mesh.positions;
    for (size_t f = 0; f < b->mesh.face_count; f++) {
        const uint32_t *v = b->mesh.triangles + 3 * f;
        const double *x = p + 3 * (size_t)v[0], *y = p + 3 * (size_t)v[1],
                     *z = p + 3 * (size_t)v[2];
        double u[3], w[3], q[3], n[3], longest = 0;
        for (int k = 0; k < 3; k++) {
            u[k] = y[k] - x[k];
            w[k] = z[k] - x[k];
            q[k] = z[k] - y[k];
        }
        n[0] = u[1] * w[2] - u[2] * w[1];
        n[1] = u[2] * w[0] - u[0] * w[2];
        n[2] = u[0] * w[1] - u[1] * w[0];
        double lu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2],
               lw = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        double lq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
        longest = fmax(lu, fmax(lw, lq));
        if (!(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) > 1e-12 * longest))
            return srm_fail(
                err, SRM_ERR_TOPOLOGY,
                "invalid base mesh: base face %zu (tiles %u, %u, %u) is degenerate: its seeds are "
                "collinear",
                f, v[0], v[1], v[2]);
    }
    return SRM_OK;
}

static uint32_t count_loops(const srm_topo *t, srm_status *st)
{
    uint32_t *ls = NULL, *he = NULL, n = 0;
    *st = srm_topo_boundary_loops(t, &ls, &he, &n);
    srm_free(ls);
    srm_free(he);
    return n;
}

/* Manifold, Euler characteristic, boundary loops, every tile a used base vertex. */
static srm_status validate(const srm_topo *in, srm_base *b, srm_error *err)
{
    srm_error sub;
    srm_error_clear(&sub);
    srm_status built = srm_topo_build(&b->topo, b->mesh.triangles, b->mesh.face_count,
                                      b->mesh.vertex_count, &sub);
    if (built == SRM_ERR_NOMEM) return srm_fail(err, built, "out of memory validating the base mesh");
    if (built != SRM_OK)
        return srm_fail(err, SRM_ERR_TOPOLOGY, "invalid base mesh: not a manifold: %s",
                        sub.message);
    for (uint32_t T = 0; T < b->mesh.vertex_count; T++)
        if (b->topo.out[T] == SRM_NONE)
            return srm_fail(err, SRM_ERR_TOPOLOGY,
                            "invalid base mesh: tile %u has no corner (no base face uses it)", T);
    long used = 0;
    for (uint32_t v = 0; v < in->vertex_count; v++)
        used += in->out[v] != SRM_NONE;
    long chi_in = used - (long)in->edge_count + (long)in->face_count;
    b->euler = (long)b->topo.vertex_count - (long)b->topo.edge_count + (long)b->topo.face_count;
    if (b->euler != chi_in)
        return srm_fail(
            err, SRM_ERR_TOPOLOGY,
            "invalid base mesh: Euler characteristic %ld (V %u, E %u, F %u), the input's is %ld",
            b->euler, b->topo.vertex_count, b->topo.edge_count, b->topo.face_count, chi_in);
    srm_status s1, s2;
    uint32_t loops_in = count_loops(in, &s1);
    b->boundary_loop_count = count_loops(&b->topo, &s2);
    if (s1 != SRM_OK || s2 != SRM_OK) return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    if (loops_in != b->boundary_loop_count)
        return srm_fail(err, SRM_ERR_TOPOLOGY,
                        "invalid base mesh: %u boundary loops, the input has %u",
                        b->boundary_loop_count, loops_in);
    srm_status st = check_doubled_faces(b, err);
    return st == SRM_OK ? check_geometry(b, err) : st;
}

/* The curve of each base edge, from the traced tile boundaries. */
static srm_status attach_curves(const srm_topo *in, const srm_tiling *t, const srm_tile_curves *c,
                                const uint32_t *face_to_corner, srm_base *b, srm_error *err)
{
    const uint32_t ne = b->topo.edge_count, nh = 3 * b->topo.face_count;
    uint32_t *curve_of = srm_alloc_array((size_t)nh + 1, sizeof *curve_of);
    b->edge_tile = srm_alloc_array(2 * (size_t)ne + 1, sizeof *b->edge_tile);
    b->curve_start = srm_calloc((size_t)ne + 1, sizeof *b->curve_start);
    b->boundary_node_in = srm_alloc_array((size_t)ne + 1, sizeof *b->boundary_node_in);
    b->boundary_node_out = srm_alloc_array((size_t)ne + 1, sizeof *b->boundary_node_out);
    if (!curve_of || !b->edge_tile || !b->curve_start || !b->boundary_node_in ||
        !b->boundary_node_out) {
        srm_free(curve_of);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    }
    for (uint32_t h = 0; h < nh; h++)
        curve_of[h] = SRM_NONE;
    for (uint32_t k = 0; k < c->curve_count; k++) {
        uint32_t f = c->end_corner[k];
        if (f == SRM_NONE) continue;
        const uint32_t *v = in->tri + 3 * (size_t)f;
        for (uint32_t j = 0; j < 3; j++)
            if (t->label[v[j]] == c->tile[k]) curve_of[3 * face_to_corner[f] + j] = k;
    }
    srm_status st = SRM_OK;
    uint32_t items = 0;
    for (uint32_t e = 0; e < ne && st == SRM_OK; e++) {
        uint32_t h = b->topo.edge_he[e], k = curve_of[h];
        b->edge_tile[2 * e] = srm_he_src(&b->topo, h);
        b->edge_tile[2 * e + 1] = srm_he_dst(&b->topo, h);
        if (k == SRM_NONE || c->neighbour[k] != b->edge_tile[2 * e + 1])
            st = srm_fail(err, SRM_ERR_INTERNAL,
                          "base edge %u (tiles %u, %u) has no matching tile-boundary curve", e,
                          b->edge_tile[2 * e], b->edge_tile[2 * e + 1]);
        else
            items += c->item_start[k + 1] - c->item_start[k];
        b->curve_start[e + 1] = items;
    }
    if (st == SRM_OK) {
        b->curve_in = srm_alloc_array((size_t)items + 1, sizeof *b->curve_in);
        b->curve_out = srm_alloc_array((size_t)items + 1, sizeof *b->curve_out);
        b->curve_face = srm_alloc_array((size_t)items + 1, sizeof *b->curve_face);
        if (!b->curve_in || !b->curve_out || !b->curve_face)
            st = srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    }
    for (uint32_t e = 0; e < ne && st == SRM_OK; e++) {
        uint32_t h = b->topo.edge_he[e], k = curve_of[h],
                 n = c->item_start[k + 1] - c->item_start[k];
        uint32_t first = c->item_start[k], at = b->curve_start[e];
        memcpy(b->curve_in + at, c->item_in + first, n * sizeof *b->curve_in);
        memcpy(b->curve_out + at, c->item_out + first, n * sizeof *b->curve_out);
        memcpy(b->curve_face + at, c->item_face + first, n * sizeof *b->curve_face);
        bool boundary = b->topo.twin[h] == SRM_NONE;
        b->boundary_node_in[e] = boundary ? c->item_in[first] : SRM_NONE;
        b->boundary_node_out[e] = boundary ? c->item_out[first] : SRM_NONE;
        if (boundary && c->begin_corner[k] != SRM_NONE)
            st = srm_fail(err, SRM_ERR_INTERNAL,
                          "base boundary edge %u does not start on the surface boundary", e);
    }
    srm_free(curve_of);
    return st;
}

srm_status srm_base_build(const srm_mesh *mesh, const srm_topo *topo, const srm_tiling *t,
                          srm_base *b, srm_error *err)
{
    memset(b, 0, sizeof *b);
    if (t->vertex_count != topo->vertex_count || t->tile_count == 0)
        return srm_fail(err, SRM_ERR_INVALID,
                        "srm_base_build: the tiling (%u vertices, %u tiles) does not fit the mesh "
                        "(%u vertices)",
                        t->vertex_count, t->tile_count, topo->vertex_count);
    for (uint32_t v = 0; v < topo->vertex_count; v++)
        if (topo->out[v] != SRM_NONE && t->label[v] >= t->tile_count)
            return srm_fail(err, SRM_ERR_INVALID,
                            "srm_base_build: vertex %u has no tile (label %u of %u tiles)", v,
                            t->label[v], t->tile_count);
    for (uint32_t T = 0; T < t->tile_count; T++)
        if (t->seed[T] >= topo->vertex_count || t->label[t->seed[T]] != T)
            return srm_fail(err, SRM_ERR_INVALID,
                            "srm_base_build: the seed of tile %u is not in the tile", T);
    srm_tile_curves curves;
    memset(&curves, 0, sizeof curves);
    uint32_t *face_to_corner =
        srm_alloc_array((size_t)topo->face_count + 1, sizeof *face_to_corner);
    if (!face_to_corner)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory building the base mesh");
    srm_status st = build_mesh(mesh, topo, t, b, face_to_corner, err);
    if (st == SRM_OK) st = validate(topo, b, err);
    if (st == SRM_OK) {
        st = srm_tile_curves_build(topo, mesh->positions, t->label, t->tile_count, &curves);
        if (st != SRM_OK)
            st = srm_fail(err, st, "cannot trace the tile boundaries for the base mesh");
    }
    if (st == SRM_OK) st = attach_curves(topo, t, &curves, face_to_corner, b, err);
    srm_tile_curves_free(&curves);
    srm_free(face_to_corner);
    if (st != SRM_OK) srm_base_free(b);
    return st;
}
