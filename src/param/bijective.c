/* Bijectivity checks of a parameterization (paper §4: "the parameterization must stay a
 * bijection"; DESIGN §5.4–5.5): input triangles whose image ρ_b = R_b∘u in a chart b is flipped
 * or degenerate, and vertices whose u is not a valid base point. Every stage that changes u
 * (initialization, optimization) calls these to report and test the invariant. */
#include "param.h"

#include <math.h>

/* Signed doubled area of the triangle (p, q, r) in the plane and its longest squared edge. */
static double signed_area2(const double p[2], const double q[2], const double r[2],
                           double *longest2)
{
    double e[3][2] = {
        {q[0] - p[0], q[1] - p[1]}, {r[0] - q[0], r[1] - q[1]}, {p[0] - r[0], p[1] - r[1]}};
    double l = 0.0;
    for (int k = 0; k < 3; k++) {
        double s = e[k][0] * e[k][0] + e[k][1] * e[k][1];
        if (s > l) l = s;
    }
    *longest2 = l;
    return e[0][0] * (r[1] - p[1]) - e[0][1] * (r[0] - p[0]);
}

/* 0 fine, 1 flipped, 2 degenerate. */
static int classify_in_chart(const srm_atlas *atlas, uint32_t b, const srm_uv *uv,
                             const uint32_t *v)
{
    double r[3][2];
    for (int k = 0; k < 3; k++)
        if (!srm_chart_map(atlas, b, uv + v[k], r[k])) return 1;
    double longest2, a2 = signed_area2(r[0], r[1], r[2], &longest2);
    if (!(longest2 > 0.0) || fabs(a2) <= SRM_FLIP_REL_EPS * longest2) return 2;
    return a2 < 0.0 ? 1 : 0;
}

static bool all_in_chart(const srm_atlas *atlas, const srm_uv *uv, const uint32_t *v, uint32_t b)
{
    for (int k = 0; k < 3; k++)
        if (!srm_uv_in_chart(atlas->tri, uv + v[k], b)) return false;
    return true;
}

static void tally(int c, uint32_t b, srm_flip_count *total, uint32_t *pf, uint32_t *pd)
{
    total->triangles++;
    if (c == 1) {
        total->flipped++;
        if (pf) pf[b]++;
    } else if (c == 2) {
        total->degenerate++;
        if (pd) pd[b]++;
    }
}

/* Point s of b's star in the domain laid out about b: with gm, gp its coordinates at b_m and
 * b_{m+1} in fan face τ_m, it sits at (gm + gp e^{iπ/3}) e^{imπ/3}; m is taken modulo the fan
 * of an interior b as the representative nearest m0 (the corner 0's), so that a face across the
 * fan's seam is laid out in one piece. False when s is not in b's star. */
static bool fan_layout(const srm_atlas *a, uint32_t b, const srm_uv *s, const int *m0, double d[2],
                       int *m)
{
    static const double C[6] = {1.0, 0.5, -0.5, -1.0, -0.5, 0.5};
    static const double S[6] = {0.0, 0.86602540378443865, 0.86602540378443865,
                                0.0, -0.86602540378443865, -0.86602540378443865};
    srm_uv in;
    if (!srm_atlas_uv_in_star(a, b, s, SRM_UV_TOL, &in)) return false;
    unsigned k = srm_face_corner(a->tri, in.face, b);
    const int F = (int)srm_atlas_fan_size(a, b);
    *m = (int)a->fan_index[3 * (size_t)in.face + k];
    if (m0 && !a->boundary[b]) {
        while (*m - *m0 > F / 2) *m -= F;
        while (*m0 - *m > F / 2) *m += F;
    }
    const double gm = in.bary[(k + 1) % 3], gp = in.bary[(k + 2) % 3];
    const double z[2] = {gm + 0.5 * gp, 0.86602540378443865 * gp};
    const int t = ((*m % 6) + 6) % 6;
    d[0] = C[t] * z[0] - S[t] * z[1];
    d[1] = S[t] * z[0] + C[t] * z[1];
    return true;
}

bool srm_domain_triangle(const srm_atlas *a, const srm_uv *uv, const uint32_t v[3], double *area2,
                         double *longest2)
{
    const srm_uv *s = uv + v[0];
    for (int k = 0; k < 3; k++) {
        if (!(s->bary[k] > 0.0)) continue;
        uint32_t b = a->tri[3 * (size_t)s->face + k];
        double d[3][2];
        int m[3];
        bool ok = true;
        for (int i = 0; i < 3 && ok; i++)
            ok = srm_uv_in_chart(a->tri, uv + v[i], b) &&
                 fan_layout(a, b, uv + v[i], i ? &m[0] : NULL, d[i], &m[i]);
        if (!ok) continue;
        if (srm_holds_origin((const double(*)[2])d)) continue; /* no layout about b */
        *area2 = signed_area2(d[0], d[1], d[2], longest2);
        return true;
    }
    return false;
}

void srm_param_count_flips(const srm_topo *mesh_topo, const srm_atlas *atlas, const srm_uv *uv,
                           const uint32_t *tile, srm_flip_count *total, uint32_t *per_chart_flipped,
                           uint32_t *per_chart_degenerate)
{
    srm_flip_count t = {0, 0, 0};
    if (per_chart_flipped)
        for (uint32_t b = 0; b < atlas->vertex_count; b++)
            per_chart_flipped[b] = 0;
    if (per_chart_degenerate)
        for (uint32_t b = 0; b < atlas->vertex_count; b++)
            per_chart_degenerate[b] = 0;
    for (uint32_t f = 0; f < mesh_topo->face_count; f++) {
        const uint32_t *v = mesh_topo->tri + 3 * (size_t)f;
        if (tile) {
            uint32_t b = tile[v[0]];
            if (b == SRM_NONE || tile[v[1]] != b || tile[v[2]] != b) continue;
            int c = all_in_chart(atlas, uv, v, b) ? classify_in_chart(atlas, b, uv, v) : 1;
            tally(c, b, &t, per_chart_flipped, per_chart_degenerate);
            continue;
        }
        /* the charts holding v0 are the corners of its face with a positive coordinate */
        const srm_uv *s = uv + v[0];
        for (int k = 0; k < 3; k++) {
            if (!(s->bary[k] > 0.0)) continue;
            uint32_t b = atlas->tri[3 * (size_t)s->face + k];
            if (!all_in_chart(atlas, uv, v, b)) continue;
            tally(classify_in_chart(atlas, b, uv, v), b, &t, per_chart_flipped,
                  per_chart_degenerate);
        }
    }
    if (total) *total = t;
}

uint32_t srm_param_count_invalid(const srm_topo *mesh_topo, uint32_t face_count, const srm_uv *uv,
                                 double tol, uint32_t *first_invalid)
{
    uint32_t bad = 0, first = SRM_NONE;
    for (uint32_t v = 0; v < mesh_topo->vertex_count; v++) {
        if (mesh_topo->out[v] == SRM_NONE) continue;
        const srm_uv *s = uv + v;
        bool ok = s->face < face_count;
        double sum = 0.0;
        for (int k = 0; k < 3 && ok; k++) {
            ok = isfinite(s->bary[k]) && s->bary[k] >= -tol;
            sum += s->bary[k];
        }
        if (ok) ok = fabs(sum - 1.0) <= tol;
        if (!ok) {
            if (first == SRM_NONE) first = v;
            bad++;
        }
    }
    if (first_invalid) *first_invalid = first;
    return bad;
}
