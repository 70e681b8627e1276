/* Edge-diamond regions Λ_e (paper §4.3, eq. (2) and Appendix A; DESIGN §5.5): the part of the
 * global energy J that depends on the vertices free in the diamond, expressed in the hinge-map
 * plane y = ξ(u), its analytic gradient, and its minimization with L-BFGS (liblbfgs).
 *
 * F(y) = Σ_{terms (c, k)} σ(c) w_{b_k}(y_c) |ζ_k(y_c) − Σ_{v'} a_{cv'} ζ_k(y_{v'})|²
 * over the centres c that are free or neighbour a free vertex, and the corners k whose chart
 * holds c and its ring (see srm_edge_term in param.h). Writing r = ζ_k(y_c) − Σ a ζ_k(y_{v'})
 * and J_v for the real 2×2 Jacobian of ζ_k at y_v (srm_diamond_zeta; κ is not holomorphic for
 * h ≠ 0), one term's gradient is
 *     ∂/∂y_c  = σ (|r|² ∇w + 2 w J_cᵀ r)           (c free),
 *     ∂/∂y_v' = −2 σ w a_{cv'} J_v'ᵀ r             (v' a free ring member).
 * (The appendix writes the ring sums with the ring of v̄ instead of that of the centre; the
 * formula above is the derivative of eq. (2).) The activity of a term (all its vertices in
 * Ω_{b_k}) is piecewise constant in y; where it changes, w_{b_k} is usually already 0 (b3 and
 * b4 are √3/2 > Δ1 from the edge e), elsewhere F jumps and the line search copes.
 *
 * The free vertices are kept in the closed diamond: F is +∞ outside, so the backtracking line
 * search shortens any step that leaves it. With stretch weights (beyond the paper) the
 * objective is F + S − floor, S the stretch term of stretch.c over the input faces around the
 * free vertices; the step is still kept or undone on the change of J alone. L-BFGS sees the
 * objective scaled by 1/its value at y0, so its stopping tests are relative whatever the
 * mesh's size.
 *
 * Preconditioning (beyond the paper): F is close to a bilaplacian of the free vertices (ζ_k is
 * affine at valence 6), whose condition number grows with the region's size, and L-BFGS's
 * iteration count with it. L-BFGS therefore runs over z, y = y0 + T z, with T from the
 * factorization of F's Gauss–Newton matrix at y0 (precond.c), where that matrix is about the
 * identity: on the horse at 179 base vertices the median region needs 25 iterations instead
 * of 57, and 12 regions instead of 62 stop at the cap. */
#include "param.h"

#include <lbfgs.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void srm_edge_region_free(srm_edge_region *r)
{
    if (!r) return;
    srm_free(r->free_vertex);
    srm_free(r->y0);
    srm_free(r->term);
    srm_free(r->ring_var);
    srm_free(r->ring_a);
    srm_free(r->in_chart);
    srm_free(r->zeta);
    srm_free(r->jac);
    srm_free(r->stretch);
    memset(r, 0, sizeof *r);
}

static int cmp_u32(const void *x, const void *y)
{
    uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
    return (a > b) - (a < b);
}

/* The base faces whose bucket can hold a point of the closed diamond: the stars of its
 * corners (a point of the closure is stored in a face containing its carrier simplex). */
static uint32_t diamond_faces(const srm_diamond *d, const srm_atlas *a, uint32_t *faces)
{
    uint32_t n = 0;
    for (unsigned k = 0; k < 4; k++) {
        if (d->b[k] == SRM_NONE) continue;
        for (uint32_t i = a->fan_start[d->b[k]]; i < a->fan_start[d->b[k] + 1]; i++)
            faces[n++] = a->fan_he[i] / 3;
    }
    qsort(faces, n, sizeof *faces, cmp_u32);
    uint32_t m = n ? 1 : 0;
    for (uint32_t i = 1; i < n; i++)
        if (faces[i] != faces[m - 1]) faces[m++] = faces[i];
    return m;
}

/* The region's vertices u⁻¹(closed Λ_e), their y and local indices in ws->local. */
typedef struct members {
    uint32_t count;
    uint32_t *vertex;
    double *y;
    uint32_t *var; /* free variable, or SRM_NONE */
} members;

static void members_free(members *m, srm_opt_workspace *ws)
{
    if (m->vertex)
        for (uint32_t i = 0; i < m->count; i++)
            ws->local[m->vertex[i]] = SRM_NONE;
    srm_free(m->vertex);
    srm_free(m->y);
    srm_free(m->var);
    memset(m, 0, sizeof *m);
}

static bool collect_members(const srm_opt_problem *p, const srm_diamond *d, srm_opt_workspace *ws,
                            members *m)
{
    const srm_atlas *a = p->atlas;
    memset(m, 0, sizeof *m);
    uint32_t nfan = 0;
    for (unsigned k = 0; k < 4; k++)
        if (d->b[k] != SRM_NONE) nfan += srm_atlas_fan_size(a, d->b[k]);
    uint32_t *faces = srm_alloc_array(nfan, sizeof *faces);
    if (!faces) return false;
    uint32_t nf = diamond_faces(d, a, faces);
    size_t cap = 0;
    for (uint32_t i = 0; i < nf; i++)
        cap += p->face_start[faces[i] + 1] - p->face_start[faces[i]];
    m->vertex = srm_alloc_array(cap, sizeof *m->vertex);
    m->y = srm_alloc_array(cap, 2 * sizeof *m->y);
    m->var = srm_alloc_array(cap, sizeof *m->var);
    if (!m->vertex || !m->y || !m->var) {
        srm_free(faces);
        return false;
    }
    for (uint32_t i = 0; i < nf; i++)
        for (uint32_t j = p->face_start[faces[i]]; j < p->face_start[faces[i] + 1]; j++) {
            uint32_t x = p->face_vertex[j];
            if (!srm_diamond_to_y(d, a, &p->uv[x], m->y + 2 * (size_t)m->count)) continue;
            ws->local[x] = m->count;
            m->var[m->count] = SRM_NONE;
            m->vertex[m->count++] = x;
        }
    srm_free(faces);
    return true;
}

/* Free: an MVP row (not on the surface boundary) and the whole ring in the region. */
static uint32_t mark_free(const srm_opt_problem *p, const srm_opt_workspace *ws, members *m)
{
    const srm_mvp *mvp = p->mvp;
    uint32_t n = 0;
    for (uint32_t i = 0; i < m->count; i++) {
        uint32_t v = m->vertex[i];
        uint32_t s = mvp->start[v], e = mvp->start[v + 1];
        bool free_v = s < e;
        for (uint32_t j = s; j < e && free_v; j++)
            free_v = ws->local[mvp->nbr[j]] != SRM_NONE;
        if (free_v) m->var[i] = n++;
    }
    return n;
}

static bool is_centre(const srm_opt_problem *p, const srm_opt_workspace *ws, const members *m,
                      uint32_t i)
{
    const srm_mvp *mvp = p->mvp;
    uint32_t v = m->vertex[i];
    if (mvp->start[v] == mvp->start[v + 1]) return false;
    if (m->var[i] != SRM_NONE) return true;
    for (uint32_t j = mvp->start[v]; j < mvp->start[v + 1]; j++) {
        uint32_t l = ws->local[mvp->nbr[j]];
        if (l != SRM_NONE && m->var[l] != SRM_NONE) return true;
    }
    return false;
}

/* R_b(u) of a fixed vertex when u ∈ Ω_b. */
static bool fixed_image(const srm_atlas *a, uint32_t b, const srm_uv *s, double r[2])
{
    return srm_uv_in_chart(a->tri, s, b) && srm_chart_map(a, b, s, r);
}

/* Fills the term centred at member i; false when no chart can hold it. */
static bool build_term(srm_edge_region *r, const srm_opt_problem *p, const srm_opt_workspace *ws,
                       const members *m, uint32_t i, srm_edge_term *t)
{
    const srm_atlas *a = p->atlas;
    const srm_mvp *mvp = p->mvp;
    uint32_t c = m->vertex[i];
    memset(t, 0, sizeof *t);
    t->centre_var = m->var[i];
    t->sigma = mvp->area[c];
    for (unsigned k = 0; k < 4; k++)
        if (r->d.b[k] != SRM_NONE) t->fixed_ok |= (uint8_t)(1u << k);
    if (t->centre_var == SRM_NONE)
        for (unsigned k = 0; k < 4; k++) {
            if (!(t->fixed_ok >> k & 1u)) continue;
            if (fixed_image(a, r->d.b[k], &p->uv[c], t->zc[k]))
                t->w[k] = srm_atlas_weight(a, &p->uv[c], r->d.b[k]);
            if (t->w[k] == 0.0) t->fixed_ok &= (uint8_t) ~(1u << k);
        }
    t->ring_start = t->ring_end = r->ring_count;
    for (uint32_t j = mvp->start[c]; j < mvp->start[c + 1] && t->fixed_ok; j++) {
        uint32_t x = mvp->nbr[j], l = ws->local[x];
        double aw = mvp->weight[j];
        if (l != SRM_NONE && m->var[l] != SRM_NONE) {
            r->ring_var[t->ring_end] = m->var[l];
            r->ring_a[t->ring_end++] = aw;
            continue;
        }
        for (unsigned k = 0; k < 4; k++) {
            double img[2];
            if (!(t->fixed_ok >> k & 1u)) continue;
            if (!fixed_image(a, r->d.b[k], &p->uv[x], img)) {
                t->fixed_ok &= (uint8_t) ~(1u << k);
                continue;
            }
            t->fixed_sum[k][0] += aw * img[0];
            t->fixed_sum[k][1] += aw * img[1];
        }
    }
    if (!t->fixed_ok) return false;
    r->ring_count = t->ring_end;
    return true;
}

static srm_status build_terms(srm_edge_region *r, const srm_opt_problem *p,
                              const srm_opt_workspace *ws, const members *m)
{
    const srm_mvp *mvp = p->mvp;
    size_t nring = 0;
    for (uint32_t i = 0; i < m->count; i++)
        nring += mvp->start[m->vertex[i] + 1] - mvp->start[m->vertex[i]];
    r->term = srm_alloc_array(m->count, sizeof *r->term);
    r->ring_var = srm_alloc_array(nring, sizeof *r->ring_var);
    r->ring_a = srm_alloc_array(nring, sizeof *r->ring_a);
    if (!r->term || !r->ring_var || !r->ring_a) return SRM_ERR_NOMEM;
    r->ring_count = 0;
    for (uint32_t i = 0; i < m->count; i++)
        if (is_centre(p, ws, m, i) && build_term(r, p, ws, m, i, &r->term[r->term_count]))
            r->term_count++;
    return SRM_OK;
}

/* The stretch term's faces (stretch.c): the input faces around free vertices whose corners
 * are all members, except those already turned over in the y plane at the start (the flip
 * check of the step owns them). */
static bool build_stretch(srm_edge_region *r, const srm_opt_problem *p,
                          const srm_opt_workspace *ws, const members *m)
{
    const srm_topo *mt = p->mesh_topo;
    size_t cap = 0;
    for (uint32_t i = 0; i < r->free_count; i++)
        cap += srm_topo_face_degree(mt, r->free_vertex[i]);
    r->stretch = srm_alloc_array(cap ? cap : 1, sizeof *r->stretch);
    if (!r->stretch) return false;
    for (uint32_t i = 0; i < r->free_count; i++) {
        uint32_t v = r->free_vertex[i], h0 = mt->out[v];
        for (uint32_t h = h0; h != SRM_NONE;) {
            uint32_t f = h / 3;
            const uint32_t *c = mt->tri + 3 * (size_t)f;
            uint32_t l[3] = {ws->local[c[0]], ws->local[c[1]], ws->local[c[2]]};
            /* once per face: at its free corner of the smallest variable index */
            bool mine = l[0] != SRM_NONE && l[1] != SRM_NONE && l[2] != SRM_NONE;
            for (int k = 0; k < 3 && mine; k++)
                if (m->var[l[k]] != SRM_NONE && m->var[l[k]] < i) mine = false;
            if (mine) {
                srm_stretch_face *sf = &r->stretch[r->stretch_count];
                for (int k = 0; k < 3; k++) {
                    sf->var[k] = m->var[l[k]];
                    sf->y[k][0] = m->y[2 * (size_t)l[k]];
                    sf->y[k][1] = m->y[2 * (size_t)l[k] + 1];
                }
                srm_stretch_face_set(sf, p->stretch_c[f], p->stretch_x, c);
                double tmp[3][2];
                if (srm_stretch_area2(sf, r->y0, tmp) > 0.0) r->stretch_count++;
            }
            h = srm_topo_ccw(mt, h);
            if (h == h0) break;
        }
    }
    r->stretch_floor = srm_stretch_floor(r->stretch, r->stretch_count, r->y0);
    return true;
}

srm_status srm_edge_region_build(srm_edge_region *r, const srm_opt_problem *p, uint32_t edge,
                                 srm_opt_workspace *ws, srm_error *err)
{
    memset(r, 0, sizeof *r);
    srm_status st = srm_diamond_init_edge(&r->d, p->atlas, edge, err);
    if (st != SRM_OK) return st;
    members m;
    if (!collect_members(p, &r->d, ws, &m)) goto nomem;
    uint32_t n = mark_free(p, ws, &m);
    r->free_count = n;
    r->free_vertex = srm_alloc_array(n, sizeof *r->free_vertex);
    r->y0 = srm_alloc_array(n, 2 * sizeof *r->y0);
    r->in_chart = srm_alloc_array(n, 4 * sizeof *r->in_chart);
    r->zeta = srm_alloc_array(n, 8 * sizeof *r->zeta);
    r->jac = srm_alloc_array(n, 16 * sizeof *r->jac);
    if (!r->free_vertex || !r->y0 || !r->in_chart || !r->zeta || !r->jac) goto nomem;
    for (uint32_t i = 0; i < m.count; i++) {
        uint32_t x = m.var[i];
        if (x == SRM_NONE) continue;
        r->free_vertex[x] = m.vertex[i];
        r->y0[2 * x] = m.y[2 * i];
        r->y0[2 * x + 1] = m.y[2 * i + 1];
    }
    if (n > 0 && build_terms(r, p, ws, &m) != SRM_OK) goto nomem;
    if (n > 0 && p->stretch_c && !build_stretch(r, p, ws, &m)) goto nomem;
    members_free(&m, ws);
    r->f0 = n > 0 ? srm_edge_region_energy(r, r->y0, NULL) : 0.0;
    r->scale = r->f0 > 0.0 && isfinite(r->f0) ? 1.0 / r->f0 : 1.0;
    return SRM_OK;
nomem:
    members_free(&m, ws);
    srm_edge_region_free(r);
    return srm_fail(err, SRM_ERR_NOMEM, "out of memory building the region of base edge %u", edge);
}

/* ---- F and its gradient ---- */

/* The chart flags of every free vertex; false when one is outside the closed diamond. ζ_k and
 * its Jacobian are computed on first use only (zeta_of): a free vertex far from b_k takes
 * part only in terms of weight 0 in chart k, which are skipped before their ring is read. */
static bool evaluate_charts(srm_edge_region *r, const double *y)
{
    for (uint32_t i = 0; i < r->free_count; i++) {
        const double *yi = y + 2 * (size_t)i;
        if (!srm_diamond_contains(&r->d, yi, 0.0)) return false;
        for (unsigned k = 0; k < 4; k++)
            r->in_chart[4 * (size_t)i + k] = srm_diamond_in_chart(&r->d, k, yi) ? 1 : 0;
    }
    return true;
}

/* ζ_k at free variable i (in_chart must be set): value at zeta + 8i + 2k, Jacobian at
 * jac + 16i + 4k, computed once per evaluation (in_chart becomes 2). */
static const double *zeta_of(srm_edge_region *r, const double *y, uint32_t i, unsigned k)
{
    uint8_t *flag = &r->in_chart[4 * (size_t)i + k];
    double *z = r->zeta + 8 * (size_t)i + 2 * k;
    if (*flag == 1) {
        srm_diamond_zeta(&r->d, k, y + 2 * (size_t)i, z,
                         (double(*)[2])(r->jac + 16 * (size_t)i + 4 * k));
        *flag = 2;
    }
    return z;
}

/* g += s · Jᵀ r for the Jacobian of free variable i in chart k. */
static void add_jt(const srm_edge_region *r, uint32_t i, unsigned k, double s, const double res[2],
                   double *g)
{
    const double *J = r->jac + 16 * (size_t)i + 4 * k; /* J[row][col] row-major */
    g[2 * (size_t)i] += s * (J[0] * res[0] + J[2] * res[1]);
    g[2 * (size_t)i + 1] += s * (J[1] * res[0] + J[3] * res[1]);
}

/* One term in chart k; adds to f and grad. */
static double term_energy(srm_edge_region *r, const srm_edge_term *t, unsigned k, const double *y,
                          double *grad)
{
    uint32_t c = t->centre_var;
    double w, gw[2] = {0.0, 0.0}, res[2];
    if (c != SRM_NONE) {
        if (!r->in_chart[4 * (size_t)c + k]) return 0.0;
        w = srm_diamond_weight(&r->d, k, y + 2 * (size_t)c, grad ? gw : NULL);
        if (w == 0.0 && gw[0] == 0.0 && gw[1] == 0.0) return 0.0;
    } else {
        w = t->w[k];
    }
    for (uint32_t j = t->ring_start; j < t->ring_end; j++)
        if (!r->in_chart[4 * (size_t)r->ring_var[j] + k]) return 0.0;
    if (c != SRM_NONE) {
        const double *z = zeta_of(r, y, c, k);
        res[0] = z[0] - t->fixed_sum[k][0];
        res[1] = z[1] - t->fixed_sum[k][1];
    } else {
        res[0] = t->zc[k][0] - t->fixed_sum[k][0];
        res[1] = t->zc[k][1] - t->fixed_sum[k][1];
    }
    for (uint32_t j = t->ring_start; j < t->ring_end; j++) {
        const double *z = zeta_of(r, y, r->ring_var[j], k);
        res[0] -= r->ring_a[j] * z[0];
        res[1] -= r->ring_a[j] * z[1];
    }
    double sq = res[0] * res[0] + res[1] * res[1];
    if (grad) {
        if (c != SRM_NONE) {
            grad[2 * (size_t)c] += t->sigma * sq * gw[0];
            grad[2 * (size_t)c + 1] += t->sigma * sq * gw[1];
            add_jt(r, c, k, 2.0 * t->sigma * w, res, grad);
        }
        for (uint32_t j = t->ring_start; j < t->ring_end; j++)
            add_jt(r, r->ring_var[j], k, -2.0 * t->sigma * w * r->ring_a[j], res, grad);
    }
    return t->sigma * w * sq;
}

double srm_edge_region_energy(srm_edge_region *r, const double *y, double *grad)
{
    if (grad) memset(grad, 0, 2 * (size_t)r->free_count * sizeof *grad);
    if (!evaluate_charts(r, y)) return INFINITY;
    double f = 0.0;
    for (uint32_t i = 0; i < r->term_count; i++) {
        const srm_edge_term *t = &r->term[i];
        for (unsigned k = 0; k < 4; k++)
            if (t->fixed_ok >> k & 1u) f += term_energy(r, t, k, y, grad);
    }
    if (r->stretch_count)
        f += srm_stretch_energy(r->stretch, r->stretch_count, r->stretch_floor, y, grad);
    return f;
}

/* ---- the preconditioner (beyond the paper) ---- */

/* Whether the term's residual in chart k is active at y0, and then its weight. It reads the
 * chart flags and Jacobians that the evaluation at y0 in srm_edge_region_build left in the
 * scratch: that evaluation computes ζ_k and its Jacobian for every member of every term of
 * non-zero weight whose ring is in chart k, which are exactly the active ones. */
static bool term_active(const srm_edge_region *r, const srm_edge_term *term, unsigned k, double *w)
{
    uint32_t c = term->centre_var;
    if (!(term->fixed_ok >> k & 1u)) return false;
    if (c == SRM_NONE) {
        *w = term->w[k];
    } else {
        if (r->in_chart[4 * (size_t)c + k] != 2) return false;
        *w = srm_diamond_weight(&r->d, k, r->y0 + 2 * (size_t)c, NULL);
    }
    if (!(*w > 0.0)) return false;
    for (uint32_t j = term->ring_start; j < term->ring_end; j++)
        if (r->in_chart[4 * (size_t)r->ring_var[j] + k] != 2) return false;
    return true;
}

/* The Gauss–Newton matrix of the smoothness terms at y0, Σ 2 σ w Jᵣᵀ Jᵣ over the active
 * residuals r = ζ_k(y_c) − Σ a ζ_k(y_v') (Jᵣ their Jacobian; the weight's derivative left out),
 * scaled like the objective L-BFGS sees, as srm_precond_rows: one group per residual, its
 * centre and free ring members, each with the 4 entries of its block M (J_k at the centre,
 * −a J_k on the ring) times √(σ w). Σ_e M_i[e] M_j[e] is twice the isotropic part of the block
 * M_iᵀ M_j (all of it where ζ_k is conformal): one matrix serves both coordinates. */
static bool precond_rows(const srm_edge_region *r, srm_precond_rows *a)
{
    memset(a, 0, sizeof *a);
    size_t groups = 4 * (size_t)r->term_count, entries = 0;
    for (uint32_t i = 0; i < r->term_count; i++) {
        const srm_edge_term *t = &r->term[i];
        entries += 4 * ((t->centre_var != SRM_NONE) + (size_t)(t->ring_end - t->ring_start));
    }
    a->n = r->free_count;
    a->width = 4;
    a->start = srm_alloc_array(groups + 1, sizeof *a->start);
    a->var = srm_alloc_array(entries ? entries : 1, sizeof *a->var);
    a->value = srm_alloc_array(entries ? entries : 1, 4 * sizeof *a->value);
    if (!a->start || !a->var || !a->value) return false;
    size_t e = 0;
    a->start[0] = 0;
    for (uint32_t i = 0; i < r->term_count; i++) {
        const srm_edge_term *t = &r->term[i];
        for (unsigned k = 0; k < 4; k++) {
            double w;
            if (!term_active(r, t, k, &w)) continue;
            double root = sqrt(t->sigma * w * r->scale);
            /* member 0 is the centre (when free), member j ≥ 1 ring entry j − 1 */
            for (uint32_t j = t->centre_var != SRM_NONE ? 0 : 1; j <= t->ring_end - t->ring_start;
                 j++) {
                uint32_t ring = t->ring_start + j - 1;
                uint32_t v = j == 0 ? t->centre_var : r->ring_var[ring];
                double coef = j == 0 ? root : -root * r->ring_a[ring];
                const double *J = r->jac + 16 * (size_t)v + 4 * k;
                a->var[e] = v;
                for (unsigned q = 0; q < 4; q++)
                    a->value[4 * e + q] = coef * J[q];
                e++;
            }
            a->start[++a->count] = e;
        }
    }
    return true;
}

static void precond_rows_free(srm_precond_rows *a)
{
    srm_free(a->start);
    srm_free(a->var);
    srm_free(a->value);
    memset(a, 0, sizeof *a);
}

/* Factors that matrix, with SRM_OPT_PRECOND_DAMPING of its mean diagonal added (a variable no
 * active term sees would make it singular). SRM_ERR_NUMERIC when that fails: the region is
 * then minimized without (a preconditioner changes the path, not the problem). The stretch
 * term is left out: its curvature at y0 comes from faces far from their optimum, and
 * including it (its Hessian at y0 made positive semidefinite) tripled the regions that ran out
 * of iterations on the horse. */
static srm_status build_precond(const srm_edge_region *r, srm_precond *pc)
{
    srm_precond_rows a;
    srm_status st = precond_rows(r, &a) ? srm_precond_factor(pc, &a, SRM_OPT_PRECOND_DAMPING)
                                        : SRM_ERR_NOMEM;
    precond_rows_free(&a);
    return st;
}

/* ---- minimization ---- */

typedef struct lbfgs_ctx {
    srm_edge_region *r;
    const srm_precond *pc; /* nullable: L-BFGS runs over z, y = y0 + Pᵀ L⁻ᵀ D^{−½} z */
    double *y, *gy;        /* with pc: y and the gradient in y */
    int iterations;
} lbfgs_ctx;

static double scaled_energy(srm_edge_region *r, const double *y, double *g, int n)
{
    double f = srm_edge_region_energy(r, y, g);
    if (!isfinite(f)) {
        memset(g, 0, (size_t)n * sizeof *g);
        return INFINITY;
    }
    for (int i = 0; i < n; i++)
        g[i] *= r->scale;
    return f * r->scale;
}

static lbfgsfloatval_t lbfgs_evaluate(void *instance, const lbfgsfloatval_t *x, lbfgsfloatval_t *g,
                                      const int n, const lbfgsfloatval_t step)
{
    (void)step;
    lbfgs_ctx *ctx = instance;
    if (!ctx->pc) return scaled_energy(ctx->r, x, g, n);
    srm_precond_to_y(ctx->pc, ctx->r->y0, x, ctx->y);
    double f = scaled_energy(ctx->r, ctx->y, ctx->gy, n);
    srm_precond_gradient(ctx->pc, ctx->gy, g);
    return f;
}

static int lbfgs_progress(void *instance, const lbfgsfloatval_t *x, const lbfgsfloatval_t *g,
                          const lbfgsfloatval_t fx, const lbfgsfloatval_t xnorm,
                          const lbfgsfloatval_t gnorm, const lbfgsfloatval_t step, int n, int k,
                          int ls)
{
    (void)x, (void)g, (void)fx, (void)xnorm, (void)gnorm, (void)step, (void)n, (void)ls;
    ((lbfgs_ctx *)instance)->iterations = k;
    return 0;
}

int srm_opt_lbfgs(int n, double *x, lbfgs_evaluate_t evaluate, lbfgs_progress_t progress,
                  void *instance)
{
    lbfgs_parameter_t prm;
    lbfgs_parameter_init(&prm);
    prm.m = 6;
    prm.epsilon = SRM_OPT_LBFGS_EPSILON;
    prm.past = SRM_OPT_LBFGS_PAST;
    prm.delta = SRM_OPT_LBFGS_DELTA;
    prm.max_iterations = SRM_OPT_LBFGS_MAX_ITERATIONS;
    prm.linesearch = LBFGS_LINESEARCH_BACKTRACKING_WOLFE;
    prm.max_linesearch = 40;
    lbfgsfloatval_t fx;
    return lbfgs(n, x, &fx, evaluate, progress, instance, &prm);
}

/* Minimizes the objective from y0 into y, preconditioned unless the problem says otherwise
 * (it must run right after srm_edge_region_build: see term_active); returns liblbfgs'
 * status, LBFGSERR_OUTOFMEMORY also for the preconditioner. */
static int minimize(const srm_opt_problem *p, srm_edge_region *r, double *y, int *iterations)
{
    int n = (int)(2 * r->free_count), ret;
    lbfgs_ctx ctx = {r, NULL, NULL, NULL, 0};
    srm_precond pc;
    memset(&pc, 0, sizeof pc);
    double *z = NULL;
    srm_status st = p->plain_lbfgs ? SRM_ERR_NUMERIC : build_precond(r, &pc);
    if (st == SRM_OK) {
        z = srm_calloc((size_t)n, sizeof *z);
        ctx.y = srm_alloc_array((size_t)n, sizeof *ctx.y);
        ctx.gy = srm_alloc_array((size_t)n, sizeof *ctx.gy);
        if (!z || !ctx.y || !ctx.gy) st = SRM_ERR_NOMEM;
        ctx.pc = &pc;
    }
    if (st == SRM_ERR_NOMEM) {
        memcpy(y, r->y0, (size_t)n * sizeof *y);
        ret = LBFGSERR_OUTOFMEMORY;
    } else if (st == SRM_OK) {
        ret = srm_opt_lbfgs(n, z, lbfgs_evaluate, lbfgs_progress, &ctx);
        srm_precond_to_y(&pc, r->y0, z, y);
    } else {
        memcpy(y, r->y0, (size_t)n * sizeof *y);
        ret = srm_opt_lbfgs(n, y, lbfgs_evaluate, lbfgs_progress, &ctx);
    }
    *iterations = ctx.iterations;
    srm_free(z);
    srm_free(ctx.y);
    srm_free(ctx.gy);
    srm_precond_free(&pc);
    return ret;
}

/* Maps y back to u (a vertex may change face) and lets the step check keep or undo it. A step
 * refused for new flips is retried with the moved vertices of the flipped triangles kept at
 * their old values (a flip is local: a few vertices overshoot, the rest of the region's
 * progress is good), repeatedly while that finds new culprits; a step refused otherwise (J
 * rising through a jump of a term's activity or rounding) is shortened to y0 + t (y − y0),
 * t = 1/2, 1/4, 1/8. */
enum { EDGE_STEP_HALVINGS = 3, EDGE_STEP_ATTEMPTS = 12 };

static srm_status try_step(const srm_opt_problem *p, const srm_edge_region *r, const double *y,
                           srm_region_result *res, srm_error *err)
{
    uint32_t n = r->free_count;
    srm_uv *s = srm_alloc_array(n, sizeof *s);
    uint8_t *culprit = srm_alloc_array(n, 1), *frozen = srm_calloc(n, 1);
    srm_status st = SRM_OK;
    if (!s || !culprit || !frozen) {
        st = srm_fail(err, SRM_ERR_NOMEM, "out of memory in a region step");
        goto done;
    }
    double t = 1.0;
    int halvings = 0;
    for (int attempt = 0; attempt < EDGE_STEP_ATTEMPTS && st == SRM_OK; attempt++) {
        for (uint32_t i = 0; i < n; i++) {
            if (frozen[i]) {
                s[i] = p->uv[r->free_vertex[i]];
                continue;
            }
            const double *a = r->y0 + 2 * (size_t)i, *b = y + 2 * (size_t)i;
            double yt[2] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
            srm_diamond_from_y(&r->d, yt, &s[i]);
            srm_uv_normalize(&s[i]);
        }
        memset(culprit, 0, n);
        st = srm_opt_apply_step(p, r->free_vertex, s, n, res, culprit, err);
        if (st != SRM_OK || res->accepted) break;
        bool more = false;
        for (uint32_t i = 0; i < n; i++)
            if (culprit[i] && !frozen[i]) frozen[i] = 1, more = true;
        if (more) continue;
        if (halvings++ == EDGE_STEP_HALVINGS) break;
        t *= 0.5;
    }
done:
    srm_free(s);
    srm_free(culprit);
    srm_free(frozen);
    return st;
}

srm_status srm_opt_edge_region(const srm_opt_problem *p, uint32_t edge, srm_opt_workspace *ws,
                               srm_region_result *res, srm_error *err)
{
    memset(res, 0, sizeof *res);
    srm_edge_region r;
    srm_status st = srm_edge_region_build(&r, p, edge, ws, err);
    if (st == SRM_ERR_TOPOLOGY) { /* no diamond (t1, t2 on the same three vertices): no region */
        srm_error_clear(err);
        return SRM_OK;
    }
    if (st != SRM_OK) return st;
    res->free_count = r.free_count;
    if (r.free_count == 0 || r.term_count == 0) {
        srm_edge_region_free(&r);
        return SRM_OK;
    }
    double *y = srm_alloc_array(r.free_count, 2 * sizeof *y);
    if (!y) {
        srm_edge_region_free(&r);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory optimizing base edge %u", edge);
    }
    res->lbfgs_status = minimize(p, &r, y, &res->iterations);
    double f1 = srm_edge_region_energy(&r, y, NULL);
    res->improved = res->lbfgs_status != LBFGSERR_OUTOFMEMORY && f1 < r.f0;
    if (res->lbfgs_status == LBFGSERR_OUTOFMEMORY)
        st = srm_fail(err, SRM_ERR_NOMEM, "out of memory in L-BFGS for base edge %u", edge);
    else if (res->improved)
        st = try_step(p, &r, y, res, err);
    srm_free(y);
    srm_edge_region_free(&r);
    return st;
}
