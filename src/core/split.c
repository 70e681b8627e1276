/* Local conforming refinement at edge midpoints: of faces, or of edges (see split.h). */
#include "split.h"

#include <string.h>

/* The faces on the two sides of edge e (SRM_NONE across a boundary). */
static void edge_faces(const srm_topo *t, uint32_t e, uint32_t face[2])
{
    const uint32_t h = t->edge_he[e], o = t->twin[h];
    face[0] = h / 3;
    face[1] = o == SRM_NONE ? SRM_NONE : o / 3;
}

/* How many of face f's edges are split. */
static unsigned split_edges_of(const srm_topo *t, const uint8_t *split, uint32_t f)
{
    const uint32_t *e = t->edge_of + 3 * (size_t)f;
    return split[e[0]] + split[e[1]] + split[e[2]];
}

/* Marks the edges of the marked faces, then closes the set: a face with exactly two marked
 * edges, or a halved face with any, gets all three. A worklist (`stack`, 2E + F entries)
 * revisits only the faces next to a newly marked edge, so the closure costs O(F + E) however
 * far it spreads. */
static void mark_edges(const srm_topo *t, const uint8_t *marked, const uint8_t *halved,
                       uint8_t *split, uint32_t *stack)
{
    size_t top = 0;
    for (uint32_t f = 0; f < t->face_count; f++) {
        if (marked[f])
            for (unsigned k = 0; k < 3; k++)
                split[t->edge_of[3 * f + k]] = 1;
        stack[top++] = f;
    }
    while (top) {
        const uint32_t f = stack[--top], *e = t->edge_of + 3 * (size_t)f;
        const unsigned n = split_edges_of(t, split, f);
        if (n == 3 || n == 0 || (n == 1 && !(halved && halved[f]))) continue;
        for (unsigned k = 0; k < 3; k++) {
            if (split[e[k]]) continue;
            split[e[k]] = 1;
            uint32_t next[2];
            edge_faces(t, e[k], next);
            for (unsigned i = 0; i < 2; i++)
                if (next[i] != SRM_NONE && next[i] != f) stack[top++] = next[i];
        }
    }
}

static void midpoint(const double *x, uint32_t a, uint32_t b, double *m)
{
    for (unsigned d = 0; d < 3; d++)
        m[d] = 0.5 * (x[3 * (size_t)a + d] + x[3 * (size_t)b + d]);
}

/* Squared, not srm_distance3: on a symmetric strip the two diagonals tie, and their square
 * roots may tie where the squares do not, which would flip the choice. */
static double squared_distance(const double *x, uint32_t a, uint32_t b)
{
    double s = 0.0;
    for (unsigned d = 0; d < 3; d++) {
        const double t = x[3 * (size_t)a + d] - x[3 * (size_t)b + d];
        s += t * t;
    }
    return s;
}

/* Face f with two split edges (only srm_split_marked_edges makes these): the corner between them is
 * cut off at the two midpoints, and the quadrilateral left is split along its shorter diagonal,
 * which is then at most as long as the longer of the face's own edges. */
static void split_two_edges(const srm_topo *t, const double *x, uint32_t f, const uint8_t *split,
                            const uint32_t *mid, uint32_t *tri, size_t *next)
{
    const uint32_t *c = t->tri + 3 * (size_t)f, *e = t->edge_of + 3 * (size_t)f;
    unsigned j = !split[e[0]] ? 0 : !split[e[1]] ? 1 : 2; /* the edge kept, corner j to j + 1 */
    const uint32_t a = c[j], b = c[(j + 1) % 3], o = c[(j + 2) % 3];
    const uint32_t mb = mid[e[(j + 1) % 3]], ma = mid[e[(j + 2) % 3]]; /* on b-o and o-a */
    uint32_t *own = tri + 3 * (size_t)f, *more = tri + 3 * *next;
    const uint32_t corner[3] = {ma, mb, o};
    memcpy(own, corner, sizeof corner);
    if (squared_distance(x, a, mb) <= squared_distance(x, b, ma)) {
        const uint32_t p1[3] = {a, b, mb}, p2[3] = {a, mb, ma};
        memcpy(more, p1, sizeof p1);
        memcpy(more + 3, p2, sizeof p2);
    } else {
        const uint32_t p1[3] = {a, b, ma}, p2[3] = {b, mb, ma};
        memcpy(more, p1, sizeof p1);
        memcpy(more + 3, p2, sizeof p2);
    }
    *next += 2;
}

/* Writes the pieces of face f: the first over f's own slot, the others at *next; flags the
 * pieces of a halving in halved_out (nullable). */
static void split_face(const srm_topo *t, const double *x, uint32_t f, const uint8_t *split,
                       const uint32_t *mid, const uint8_t *halved, uint32_t *tri,
                       uint8_t *halved_out, size_t *next)
{
    const uint32_t *c = t->tri + 3 * (size_t)f, *e = t->edge_of + 3 * (size_t)f;
    uint32_t *own = tri + 3 * (size_t)f;
    const unsigned n = split_edges_of(t, split, f);
    /* the pieces of a halving, and every piece of a face that came out of one (similar to it),
     * are never halved again */
    const uint8_t was = halved ? halved[f] : 0;
    if (halved_out) halved_out[f] = n == 1 ? 1 : was;
    if (n == 0) {
        memcpy(own, c, 3 * sizeof *c);
        return;
    }
    if (n == 3) { /* edge k runs from corner k to corner k + 1 */
        const uint32_t m0 = mid[e[0]], m1 = mid[e[1]], m2 = mid[e[2]];
        const uint32_t pieces[4][3] = {
            {m0, m1, m2}, {c[0], m0, m2}, {m0, c[1], m1}, {m2, m1, c[2]}};
        memcpy(own, pieces[0], sizeof pieces[0]);
        memcpy(tri + 3 * *next, pieces[1], 3 * sizeof pieces[1]);
        if (halved_out) memset(halved_out + *next, was, 3);
        *next += 3;
        return;
    }
    if (n == 2) {
        split_two_edges(t, x, f, split, mid, tri, next);
        return;
    }
    unsigned j = split[e[0]] ? 0 : split[e[1]] ? 1 : 2; /* n == 1: halve across edge j */
    const uint32_t a = c[j], b = c[(j + 1) % 3], o = c[(j + 2) % 3], m = mid[e[j]];
    const uint32_t pieces[2][3] = {{a, m, o}, {m, b, o}};
    memcpy(own, pieces[0], sizeof pieces[0]);
    memcpy(tri + 3 * *next, pieces[1], sizeof pieces[1]);
    if (halved_out) halved_out[*next] = 1;
    *next += 1;
}

/* Splits the edges flagged in `split` at their midpoints, each face by the template for its
 * number of split edges; see srm_split_marked_faces for the layout. */
static srm_status split_at_edges(const srm_topo *topo, const double *positions,
                                 const double *shape, const uint8_t *split, const uint8_t *halved,
                                 srm_mesh *out, double **shape_out, uint8_t **halved_out,
                                 srm_error *err)
{
    const uint32_t nv = topo->vertex_count, nf = topo->face_count, ne = topo->edge_count;
    uint32_t *mid = srm_alloc_array((size_t)ne + 1, sizeof *mid);
    if (!mid) goto nomem;
    size_t mids = 0, faces = nf;
    for (uint32_t e = 0; e < ne; e++)
        mid[e] = split[e] ? nv + (uint32_t)mids++ : SRM_NONE;
    for (uint32_t f = 0; f < nf; f++) {
        const unsigned n = split_edges_of(topo, split, f);
        faces += n == 3 ? 3 : n;
    }
    if ((size_t)nv + mids >= SRM_NONE || faces >= SRM_NONE / 3) {
        srm_free(mid);
        return srm_fail(err, SRM_ERR_INVALID,
                        "refining the mesh would exceed 2^32 vertices or faces");
    }
    if (srm_mesh_init(out, (size_t)nv + mids, faces) != SRM_OK) goto nomem;
    if (shape && shape_out &&
        !(*shape_out = srm_alloc_array((size_t)nv + mids, 3 * sizeof(double))))
        goto nomem;
    if (halved_out && !(*halved_out = srm_alloc_array(faces + 1, 1))) goto nomem;
    memcpy(out->positions, positions, 3 * sizeof(double) * nv);
    if (shape && shape_out) memcpy(*shape_out, shape, 3 * sizeof(double) * nv);
    for (uint32_t e = 0; e < ne; e++) {
        if (mid[e] == SRM_NONE) continue;
        const uint32_t h = topo->edge_he[e], a = topo->tri[h], b = topo->tri[srm_he_next(h)];
        midpoint(positions, a, b, out->positions + 3 * (size_t)mid[e]);
        if (shape && shape_out) midpoint(shape, a, b, *shape_out + 3 * (size_t)mid[e]);
    }
    size_t next = nf;
    for (uint32_t f = 0; f < nf; f++)
        split_face(topo, out->positions, f, split, mid, halved, out->triangles,
                   halved_out ? *halved_out : NULL, &next);
    srm_free(mid);
    return SRM_OK;
nomem:
    srm_free(mid);
    srm_mesh_free(out);
    if (shape_out) {
        srm_free(*shape_out);
        *shape_out = NULL;
    }
    if (halved_out) {
        srm_free(*halved_out);
        *halved_out = NULL;
    }
    return srm_fail(err, SRM_ERR_NOMEM, "out of memory refining the mesh");
}

srm_status srm_split_marked_faces(const srm_topo *topo, const double *positions,
                                  const double *shape, const uint8_t *marked, const uint8_t *halved,
                                  srm_mesh *out, double **shape_out, uint8_t **halved_out,
                                  srm_error *err)
{
    memset(out, 0, sizeof *out);
    if (shape_out) *shape_out = NULL;
    if (halved_out) *halved_out = NULL;
    const uint32_t nf = topo->face_count, ne = topo->edge_count;
    uint8_t *split = srm_calloc((size_t)ne + 1, 1);
    uint32_t *stack = srm_alloc_array(2 * (size_t)ne + nf + 1, sizeof *stack);
    srm_status st;
    if (!split || !stack) {
        st = srm_fail(err, SRM_ERR_NOMEM, "out of memory refining the mesh");
    } else {
        mark_edges(topo, marked, halved, split, stack);
        srm_free(stack);
        stack = NULL;
        st = split_at_edges(topo, positions, shape, split, halved, out, shape_out, halved_out, err);
    }
    srm_free(split);
    srm_free(stack);
    return st;
}

srm_status srm_split_marked_edges(const srm_topo *topo, const double *positions,
                                  const uint8_t *split, srm_mesh *out, srm_error *err)
{
    memset(out, 0, sizeof *out);
    return split_at_edges(topo, positions, NULL, split, NULL, out, NULL, NULL, err);
}
