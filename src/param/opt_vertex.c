/* Vertex regions Λ'_b = {s : dist(s, b) < Δ0} (paper §4.3, DESIGN §5.5): inside Λ'_b the
 * paper takes w_b = 1 and the other weights as 0, so minimizing J there is the linear
 * mean-value system in the plane of R_b:
 *     ρ(v) − Σ_{v' free} a_{vv'} ρ(v') = Σ_{v' fixed} a_{vv'} ρ_b(v')
 * for the free vertices (in Λ'_b with their whole ring, not on the surface boundary), the rest
 * of u⁻¹(Λ'_b) fixed. The matrix I − A_ff is a non-singular M-matrix whenever every
 * connected group of free vertices touches a fixed one; it is solved by KLU (no BLAS, cheap
 * for the many small systems). Since the image of Λ'_b in R_b is a disk (a half disk for a
 * boundary b), which is convex, the convex-combination solution stays inside and R_b⁻¹ maps
 * it back. The weights of the neighbouring charts are not exactly zero (DESIGN §5.2) and the
 * terms centred outside the free set change too, so the step is checked against the exact J
 * like every other, and shortened (halved up to three times in the chart plane) when the full
 * step would raise J.
 *
 * Beyond the paper: a vertex whose ring reaches out of every closed diamond of its face's edges
 * and out of Λ'_c of every corner c (a long input edge, typically across a narrow tile neck)
 * is free in no region of the paper's schedule, and neither are its neighbours that the long
 * edge holds out of their regions: such distortions were never reduced and folded the
 * resampled surface. The region of b therefore also frees every such vertex of Ω_b whose ring
 * lies in Ω_b, solved in the plane of R_b with the same linear system (the rest of u⁻¹(Ω_b)
 * fixed). Ω_b's image is not convex in general, so a solution point may fall outside it;
 * R_b⁻¹ clamps it to the star and the step check refuses what that would flip. Measured at
 * level 3 (one pass): J 1.06e-4 → 8.3e-5 on 3holes and 3.96e-5 → 2.78e-5 on horse; output faces
 * folded against the input 2 → 1 and 10 → 5.
 *
 * Also beyond the paper: with stretch weights the solve's solution is refined by L-BFGS on the
 * mean-value residuals plus the stretch term of the faces around the free vertices (see the
 * refinement below and opt_vertex_stretch.c), which the J test then keeps or refuses like the
 * solve's. */
#include "param.h"

#include <math.h>
#include <string.h>

/* Members: the vertices of u⁻¹(Ω_b), found in the buckets of b's fan, with near[i] telling
 * those of Λ'_b; local ids in ws->local. */
static uint32_t collect(const srm_opt_problem *p, uint32_t b, srm_opt_workspace *ws,
                        uint32_t *vertex, uint8_t *near)
{
    const srm_atlas *a = p->atlas;
    uint32_t n = 0;
    for (uint32_t i = a->fan_start[b]; i < a->fan_start[b + 1]; i++) {
        uint32_t f = a->fan_he[i] / 3;
        for (uint32_t j = p->face_start[f]; j < p->face_start[f + 1]; j++) {
            uint32_t x = p->face_vertex[j];
            double d = srm_atlas_dist(a, &p->uv[x], b);
            if (!(d < INFINITY)) continue;
            ws->local[x] = n;
            near[n] = d < a->params.delta0;
            vertex[n++] = x;
        }
    }
    return n;
}

/* Whether v with its ring lies in the closed diamond of an edge of its face or in Λ'_c of a
 * corner c of it: the regions of the paper's schedule that can free v. */
static bool in_paper_region(const srm_opt_problem *p, uint32_t v)
{
    const srm_atlas *a = p->atlas;
    const srm_mvp *mvp = p->mvp;
    const uint32_t f = p->uv[v].face, st = mvp->start[v], en = mvp->start[v + 1];
    for (unsigned k = 0; k < 3; k++) {
        const uint32_t c = a->tri[3 * (size_t)f + k];
        bool inside = srm_atlas_dist(a, &p->uv[v], c) < a->params.delta0;
        for (uint32_t j = st; j < en && inside; j++)
            inside = srm_atlas_dist(a, &p->uv[mvp->nbr[j]], c) < a->params.delta0;
        if (inside) return true;
    }
    for (unsigned k = 0; k < 3; k++) {
        const uint32_t o = a->topo->twin[3 * (size_t)f + k], g = o == SRM_NONE ? SRM_NONE : o / 3;
        bool inside = true;
        for (uint32_t j = st; j < en && inside; j++) {
            srm_uv in;
            const srm_uv *x = &p->uv[mvp->nbr[j]];
            inside = srm_uv_in_face(a->tri, x, f, SRM_UV_TOL, &in) ||
                     (g != SRM_NONE && srm_uv_in_face(a->tri, x, g, SRM_UV_TOL, &in));
        }
        if (inside) return true;
    }
    return false;
}

static uint32_t bucket_capacity(const srm_opt_problem *p, uint32_t b)
{
    const srm_atlas *a = p->atlas;
    uint32_t cap = 0;
    for (uint32_t i = a->fan_start[b]; i < a->fan_start[b + 1]; i++) {
        uint32_t f = a->fan_he[i] / 3;
        cap += p->face_start[f + 1] - p->face_start[f];
    }
    return cap;
}

typedef struct vsystem {
    uint32_t b;       /* the region's base vertex */
    uint32_t n;       /* free vertices */
    uint32_t *vertex; /* member vertices, then var[] maps members to unknowns */
    uint8_t *near;    /* member in Λ'_b */
    uint32_t *var;
    uint32_t *free_vertex;
    int *rp, *ci; /* CSR of I − A_ff = CSC of its transpose */
    double *val;
    double *rhs;   /* 2 columns of n: the fixed neighbours' part, then the solution */
    double *fixed; /* a copy of the fixed part, kept for the stretch refinement */
} vsystem;

static void vsystem_free(vsystem *s)
{
    srm_free(s->vertex);
    srm_free(s->near);
    srm_free(s->var);
    srm_free(s->free_vertex);
    srm_free(s->rp);
    srm_free(s->ci);
    srm_free(s->val);
    srm_free(s->rhs);
    srm_free(s->fixed);
}

/* Free: an MVP row (not on the surface boundary) and the whole ring in Λ'_b (the paper), or
 * the whole ring in Ω_b for a vertex no region of the paper's schedule frees. */
static uint32_t mark_free(const srm_opt_problem *p, const srm_opt_workspace *ws, vsystem *s,
                          uint32_t count, size_t *nnz)
{
    const srm_mvp *mvp = p->mvp;
    uint32_t n = 0;
    *nnz = 0;
    for (uint32_t i = 0; i < count; i++) {
        uint32_t v = s->vertex[i], st = mvp->start[v], en = mvp->start[v + 1];
        bool in_star = st < en, near = s->near[i];
        for (uint32_t j = st; j < en && in_star; j++) {
            uint32_t l = ws->local[mvp->nbr[j]];
            in_star = l != SRM_NONE;
            near = near && in_star && s->near[l];
        }
        s->var[i] = SRM_NONE;
        if (!in_star || !(near || !in_paper_region(p, v))) continue;
        s->var[i] = n;
        s->free_vertex[n++] = v;
        *nnz += 1 + en - st;
    }
    return n;
}

/* Fills the rows; fixed neighbours go to the right-hand side. */
static void fill_system(const srm_opt_problem *p, uint32_t b, const srm_opt_workspace *ws,
                        vsystem *s)
{
    const srm_mvp *mvp = p->mvp;
    uint32_t n = s->n, k = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t v = s->free_vertex[i];
        s->rp[i] = (int)k;
        s->ci[k] = (int)i;
        s->val[k++] = 1.0;
        s->rhs[i] = s->rhs[n + i] = 0.0;
        for (uint32_t j = mvp->start[v]; j < mvp->start[v + 1]; j++) {
            uint32_t x = mvp->nbr[j], l = s->var[ws->local[x]];
            if (l != SRM_NONE) {
                s->ci[k] = (int)l;
                s->val[k++] = -mvp->weight[j];
                continue;
            }
            double r[2] = {0.0, 0.0};
            srm_chart_map(p->atlas, b, &p->uv[x], r); /* x ∈ Ω_b */
            s->rhs[i] += mvp->weight[j] * r[0];
            s->rhs[n + i] += mvp->weight[j] * r[1];
        }
    }
    s->rp[n] = (int)k;
}

/* Solves (I − A_ff) ρ = rhs in place; false when KLU fails (singular or out of memory). */
static bool solve(vsystem *s)
{
    return srm_mvp_solve((int)s->n, s->rp, s->ci, s->val, s->rhs) == SRM_OK;
}

/* ---- the stretch refinement (beyond the paper, opt_vertex_stretch.c) ---- */

/* With stretch weights the region minimizes Q + S − floor from the solve's solution, where
 * Q(ρ) = Σ_i σ_i |((I − A_ff) ρ)_i − fixed_i|² are the free vertices' mean-value residuals,
 * whose minimum 0 is that solution, and S the stretch term measured in the domain: the edge
 * regions' objective with w_b = 1. The unknowns stay in R_b's image of the star. */
typedef struct vrefine {
    const srm_opt_problem *p;
    vsystem *s;
    srm_vertex_stretch vs;
    double scale; /* 1 / the objective at the start, so that L-BFGS's tests are relative */
} vrefine;

static double refine_energy(vrefine *r, const double *x, double *grad)
{
    const vsystem *s = r->s;
    if (grad) memset(grad, 0, 2 * (size_t)s->n * sizeof *grad);
    for (uint32_t i = 0; i < s->n; i++) {
        srm_uv in;
        if (srm_chart_unmap(r->p->atlas, s->b, x + 2 * (size_t)i, &in)) return INFINITY;
    }
    double f = 0.0;
    for (uint32_t i = 0; i < s->n; i++) {
        double res[2] = {-s->fixed[i], -s->fixed[s->n + i]};
        for (int k = s->rp[i]; k < s->rp[i + 1]; k++) {
            res[0] += s->val[k] * x[2 * (size_t)s->ci[k]];
            res[1] += s->val[k] * x[2 * (size_t)s->ci[k] + 1];
        }
        double sigma = r->p->mvp->area[s->free_vertex[i]];
        f += sigma * (res[0] * res[0] + res[1] * res[1]);
        if (grad)
            for (int k = s->rp[i]; k < s->rp[i + 1]; k++) {
                grad[2 * (size_t)s->ci[k]] += 2.0 * sigma * s->val[k] * res[0];
                grad[2 * (size_t)s->ci[k] + 1] += 2.0 * sigma * s->val[k] * res[1];
            }
    }
    return f + srm_vertex_stretch_energy(&r->vs, x, grad);
}

static lbfgsfloatval_t refine_evaluate(void *instance, const lbfgsfloatval_t *x, lbfgsfloatval_t *g,
                                       const int n, const lbfgsfloatval_t step)
{
    (void)step;
    vrefine *r = instance;
    double f = refine_energy(r, x, g);
    if (!isfinite(f)) {
        memset(g, 0, (size_t)n * sizeof *g);
        return INFINITY;
    }
    for (int i = 0; i < n; i++)
        g[i] *= r->scale;
    return f * r->scale;
}

/* Minimizes Q + S − floor from the solution in s->rhs (from the old values old, 2 per unknown,
 * when the solution leaves the star or turns a face over) and writes the result to s->rhs;
 * false when out of memory. */
static bool refine(vrefine *r, const double *old)
{
    vsystem *s = r->s;
    uint32_t n = s->n;
    double *x = srm_alloc_array(n, 2 * sizeof *x);
    if (!x) return false;
    for (uint32_t i = 0; i < n; i++) {
        x[2 * (size_t)i] = s->rhs[i];
        x[2 * (size_t)i + 1] = s->rhs[n + i];
    }
    double f0 = refine_energy(r, x, NULL);
    if (!isfinite(f0)) {
        memcpy(x, old, 2 * (size_t)n * sizeof *x);
        f0 = refine_energy(r, x, NULL);
    }
    int ret = 0;
    if (isfinite(f0)) {
        r->scale = f0 > 0.0 ? 1.0 / f0 : 1.0;
        ret = srm_opt_lbfgs((int)(2 * n), x, refine_evaluate, NULL, r);
        if (ret != LBFGSERR_OUTOFMEMORY && refine_energy(r, x, NULL) < f0)
            for (uint32_t i = 0; i < n; i++) {
                s->rhs[i] = x[2 * (size_t)i];
                s->rhs[n + i] = x[2 * (size_t)i + 1];
            }
    }
    srm_free(x);
    return ret != LBFGSERR_OUTOFMEMORY;
}

/* Tries the MVP solution, then points closer to the old values (the step shortened to
 * 1/2, 1/4, 1/8 in the plane of R_b): the solve ignores the other charts' terms of J, so the
 * full step can raise J where a shorter one lowers it. */
enum { VERTEX_STEP_HALVINGS = 3 };

static srm_status apply_solution(const srm_opt_problem *p, const vsystem *s, const double *old,
                                 srm_region_result *res, srm_error *err)
{
    srm_uv *nu = srm_alloc_array(s->n, sizeof *nu);
    if (!nu) return srm_fail(err, SRM_ERR_NOMEM, "out of memory in a vertex region");
    srm_status st = SRM_OK;
    double t = 1.0;
    for (int halving = 0; halving <= VERTEX_STEP_HALVINGS && st == SRM_OK; halving++, t *= 0.5) {
        for (uint32_t i = 0; i < s->n; i++) {
            const double *o = old + 2 * (size_t)i;
            double r[2] = {o[0] + t * (s->rhs[i] - o[0]), o[1] + t * (s->rhs[s->n + i] - o[1])};
            srm_chart_unmap(p->atlas, s->b, r, &nu[i]);
            srm_uv_normalize(&nu[i]);
        }
        st = srm_opt_apply_step(p, s->free_vertex, nu, s->n, res, NULL, err);
        if (res->accepted) break;
    }
    srm_free(nu);
    return st;
}

/* Solves the system, refines the solution with the stretch term and tries it. */
static srm_status step(const srm_opt_problem *p, vsystem *s, vrefine *r, srm_region_result *res,
                       srm_error *err)
{
    double *old = srm_alloc_array(s->n, 2 * sizeof *old);
    if (!old) return srm_fail(err, SRM_ERR_NOMEM, "out of memory in a vertex region");
    for (uint32_t i = 0; i < s->n; i++)
        srm_chart_map(p->atlas, s->b, &p->uv[s->free_vertex[i]], old + 2 * (size_t)i);
    srm_status st = SRM_OK;
    res->improved = true; /* a step is due; when it cannot be made it counts as rejected */
    res->accepted = false;
    if (solve(s)) {
        if (r && !refine(r, old))
            st = srm_fail(err, SRM_ERR_NOMEM, "out of memory refining base vertex %u", s->b);
        else
            st = apply_solution(p, s, old, res, err);
    }
    srm_free(old);
    return st;
}

srm_status srm_opt_vertex_region(const srm_opt_problem *p, uint32_t b, srm_opt_workspace *ws,
                                 srm_region_result *res, srm_error *err)
{
    memset(res, 0, sizeof *res);
    if (b >= p->atlas->vertex_count || srm_atlas_fan_size(p->atlas, b) == 0) return SRM_OK;
    vsystem s;
    memset(&s, 0, sizeof s);
    s.b = b;
    vrefine r = {.p = p, .s = &s, .scale = 1.0};
    uint32_t cap = bucket_capacity(p, b), count = 0;
    s.vertex = srm_alloc_array(cap, sizeof *s.vertex);
    s.near = srm_alloc_array(cap, sizeof *s.near);
    s.var = srm_alloc_array(cap, sizeof *s.var);
    s.free_vertex = srm_alloc_array(cap, sizeof *s.free_vertex);
    srm_status st = SRM_OK;
    if (!s.vertex || !s.near || !s.var || !s.free_vertex) goto nomem;
    count = collect(p, b, ws, s.vertex, s.near);
    size_t nnz;
    s.n = mark_free(p, ws, &s, count, &nnz);
    res->free_count = s.n;
    if (s.n > 0) {
        s.rp = srm_alloc_array((size_t)s.n + 1, sizeof *s.rp);
        s.ci = srm_alloc_array(nnz, sizeof *s.ci);
        s.val = srm_alloc_array(nnz, sizeof *s.val);
        s.rhs = srm_alloc_array(s.n, 2 * sizeof *s.rhs);
        s.fixed = srm_alloc_array(s.n, 2 * sizeof *s.fixed);
        if (!s.rp || !s.ci || !s.val || !s.rhs || !s.fixed) goto nomem;
        fill_system(p, b, ws, &s);
        memcpy(s.fixed, s.rhs, 2 * (size_t)s.n * sizeof *s.fixed);
        if (p->stretch_c &&
            !srm_vertex_stretch_build(&r.vs, p, b, ws->local, s.var, s.free_vertex, s.n))
            goto nomem;
    }
    for (uint32_t i = 0; i < count; i++)
        ws->local[s.vertex[i]] = SRM_NONE;
    count = 0;
    if (s.n > 0) st = step(p, &s, p->stretch_c && r.vs.count ? &r : NULL, res, err);
    srm_vertex_stretch_free(&r.vs);
    vsystem_free(&s);
    return st;
nomem:
    for (uint32_t i = 0; i < count; i++)
        ws->local[s.vertex[i]] = SRM_NONE;
    srm_vertex_stretch_free(&r.vs);
    vsystem_free(&s);
    return srm_fail(err, SRM_ERR_NOMEM, "out of memory in the region of base vertex %u", b);
}
