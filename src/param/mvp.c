/* Mean-value weights (Floater, "Mean value coordinates", CAGD 2003; paper §4.1–4.2, DESIGN §5.3)
 * and vertex areas σ(v).
 *
 * For an interior vertex v with ring v_1 … v_d and angles α_j at v between x(v_j) − x(v) and
 * x(v_{j+1}) − x(v): w_j = (tan(α_{j−1}/2) + tan(α_j/2)) / |x(v_j) − x(v)|, a_{v v_j} = w_j / Σ w.
 * tan(α/2) is evaluated from sine and cosine without calling an inverse trigonometric function:
 * s / (1 + c) for α ≤ π/2 and (1 − c) / s beyond (each accurate where the other cancels). Near
 * α = π it is capped at SRM_MVP_TAN_MAX; rings with a zero-length edge fall back to uniform
 * weights. Both are counted, so degenerate input is visible but never produces NaN.
 *
 * srm_mvp_solve is the one sparse solve (KLU) of the mean-value systems: a tile's in the
 * initialization, a vertex region's and an untangling region's. */
#include "param.h"

#include <klu.h>
#include <math.h>
#include <string.h>

static void sub3(const double *a, const double *b, double *out)
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double cross_norm3(const double *a, const double *b)
{
    double c0 = a[1] * b[2] - a[2] * b[1];
    double c1 = a[2] * b[0] - a[0] * b[2];
    double c2 = a[0] * b[1] - a[1] * b[0];
    return sqrt(c0 * c0 + c1 * c1 + c2 * c2);
}

/* tan(α/2) for the angle α between a and b (lengths la, lb > 0); *capped set near α = π. */
static double half_angle_tan(const double *a, const double *b, double la, double lb, bool *capped)
{
    double ll = la * lb;
    double c = dot3(a, b) / ll, s = cross_norm3(a, b) / ll;
    if (c >= 0.0) return s / (1.0 + c);
    if (s * SRM_MVP_TAN_MAX <= 1.0 - c) {
        *capped = true;
        return SRM_MVP_TAN_MAX;
    }
    return (1.0 - c) / s;
}

static void uniform_weights(uint32_t d, double *w)
{
    for (uint32_t j = 0; j < d; j++)
        w[j] = 1.0 / (double)d;
}

static double ring_edge(const double *ring, uint32_t j, const double x[3], double e[3])
{
    sub3(ring + 3 * (size_t)j, x, e);
    return sqrt(dot3(e, e));
}

uint32_t srm_mvp_ring_weights(const double x[3], const double *ring, uint32_t d, double *w,
                              bool *uniform)
{
    if (uniform) *uniform = false;
    if (d == 0) return 0;
    double e[3], lmin = INFINITY, lmax = 0.0;
    for (uint32_t j = 0; j < d; j++) {
        double l = ring_edge(ring, j, x, e);
        lmin = l < lmin ? l : lmin;
        lmax = l > lmax ? l : lmax;
    }
    if (!(lmin > 1e-14 * lmax) || !isfinite(lmax)) { /* a (near) coincident neighbour */
        uniform_weights(d, w);
        if (uniform) *uniform = true;
        return 0;
    }
    /* angle α_j between e_j and e_{j+1} contributes tan(α_j/2) / |e| to both w_j and w_{j+1} */
    uint32_t guarded = 0;
    for (uint32_t j = 0; j < d; j++)
        w[j] = 0.0;
    double e_cur[3], e_next[3], l_cur = ring_edge(ring, 0, x, e_cur);
    for (uint32_t j = 0; j < d; j++) {
        uint32_t j1 = j + 1 < d ? j + 1 : 0;
        double l_next = ring_edge(ring, j1, x, e_next);
        bool capped = false;
        double tn = half_angle_tan(e_cur, e_next, l_cur, l_next, &capped);
        guarded += capped;
        w[j] += tn / l_cur;
        w[j1] += tn / l_next;
        memcpy(e_cur, e_next, sizeof e_cur);
        l_cur = l_next;
    }
    double sum = 0.0;
    for (uint32_t j = 0; j < d; j++)
        sum += w[j];
    if (!(sum > 0.0) || !isfinite(sum)) { /* every angle zero: a flat, folded ring */
        uniform_weights(d, w);
        if (uniform) *uniform = true;
        return guarded;
    }
    for (uint32_t j = 0; j < d; j++)
        w[j] /= sum;
    return guarded;
}

void srm_mvp_free(srm_mvp *mvp)
{
    if (!mvp) return;
    srm_free(mvp->start);
    srm_free(mvp->nbr);
    srm_free(mvp->weight);
    srm_free(mvp->area);
    memset(mvp, 0, sizeof *mvp);
}

static bool is_interior(const srm_topo *t, uint32_t v)
{
    return t->out[v] != SRM_NONE && !srm_topo_is_boundary_vertex(t, v);
}

static void vertex_areas(const srm_topo *t, const double *pos, double *area)
{
    memset(area, 0, (size_t)t->vertex_count * sizeof *area);
    for (uint32_t f = 0; f < t->face_count; f++) {
        const uint32_t *c = t->tri + 3 * (size_t)f;
        double e1[3], e2[3];
        sub3(pos + 3 * (size_t)c[1], pos + 3 * (size_t)c[0], e1);
        sub3(pos + 3 * (size_t)c[2], pos + 3 * (size_t)c[0], e2);
        double third = cross_norm3(e1, e2) / 6.0; /* area / 3 */
        for (int k = 0; k < 3; k++)
            area[c[k]] += third;
    }
}

/* Fills row v (rings of interior vertices); scratch holds 3·d ring positions. */
static void fill_row(srm_mvp *mvp, const srm_topo *t, const double *pos, uint32_t v,
                     double *scratch)
{
    uint32_t s = mvp->start[v], d = mvp->start[v + 1] - s;
    srm_topo_ring(t, v, mvp->nbr + s, d);
    for (uint32_t j = 0; j < d; j++)
        memcpy(scratch + 3 * (size_t)j, pos + 3 * (size_t)mvp->nbr[s + j], 3 * sizeof(double));
    bool uniform = false;
    mvp->guarded_angles +=
        srm_mvp_ring_weights(pos + 3 * (size_t)v, scratch, d, mvp->weight + s, &uniform);
    mvp->guarded_vertices += uniform;
}

srm_status srm_mvp_build(srm_mvp *mvp, const srm_topo *t, const double *pos, srm_error *err)
{
    memset(mvp, 0, sizeof *mvp);
    const uint32_t nv = t->vertex_count;
    mvp->vertex_count = nv;
    mvp->start = srm_alloc_array((size_t)nv + 1, sizeof *mvp->start);
    mvp->area = srm_alloc_array(nv, sizeof *mvp->area);
    if (!mvp->start || !mvp->area) goto nomem;
    uint32_t total = 0, dmax = 0;
    for (uint32_t v = 0; v < nv; v++) {
        mvp->start[v] = total;
        uint32_t d = is_interior(t, v) ? srm_topo_valence(t, v) : 0;
        if (d > dmax) dmax = d;
        total += d; /* ≤ 3F half-edges: no overflow */
    }
    mvp->start[nv] = total;
    mvp->nbr = srm_alloc_array(total, sizeof *mvp->nbr);
    mvp->weight = srm_alloc_array(total, sizeof *mvp->weight);
    double *scratch = srm_alloc_array((size_t)dmax, 3 * sizeof(double));
    if (!mvp->nbr || !mvp->weight || !scratch) {
        srm_free(scratch);
        goto nomem;
    }
    for (uint32_t v = 0; v < nv; v++)
        if (mvp->start[v + 1] > mvp->start[v]) fill_row(mvp, t, pos, v, scratch);
    srm_free(scratch);
    vertex_areas(t, pos, mvp->area);
    return SRM_OK;
nomem:
    srm_mvp_free(mvp);
    return srm_fail(err, SRM_ERR_NOMEM, "out of memory building the mean-value weights");
}

srm_status srm_mvp_solve(int n, const int *rp, const int *ci, const double *val, double *rhs)
{
    klu_common common;
    klu_defaults(&common);
    /* KLU takes columns: the rows given are the columns of the transpose, so klu_tsolve solves
     * the system itself */
    klu_symbolic *sym = klu_analyze(n, (int *)rp, (int *)ci, &common);
    if (!sym) return common.status == KLU_OUT_OF_MEMORY ? SRM_ERR_NOMEM : SRM_ERR_NUMERIC;
    klu_numeric *num = klu_factor((int *)rp, (int *)ci, (double *)val, sym, &common);
    srm_status st = SRM_OK;
    if (!num || common.status != KLU_OK)
        st = common.status == KLU_OUT_OF_MEMORY ? SRM_ERR_NOMEM : SRM_ERR_NUMERIC;
    else if (!klu_tsolve(sym, num, n, 2, rhs, &common) || common.status != KLU_OK)
        st = SRM_ERR_NUMERIC;
    if (num) klu_free_numeric(&num, &common);
    klu_free_symbolic(&sym, &common);
    return st;
}
