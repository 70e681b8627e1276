/* Implicit mean-curvature flow (Desbrun, Meyer, Schröder, Barr 1999), the smoothing that the
 * anisotropic extension of the paper (§5) extrapolates away from.
 *
 * Each step solves (M - dt L) X' = M X for the free vertices, with L the cotangent Laplacian
 * (L_ij = w_ij = (cot α_ij + cot β_ij) / 2, L_ii = -Σ w_ij) and M the lumped mixed-Voronoi mass,
 * both recomputed from the current positions. M X' - M X = dt L X' is implicit Euler on
 * M dX/dt = L X, i.e. dX/dt = ΔX = -2 H n, so a round sphere obeys r² = r0² - 4t.
 *
 * Scale: the flow runs on a copy scaled to unit bounding-box diagonal (centred on the box), so
 * `time` is scale-free; results are scaled back. Vertices that do not move are never touched
 * (no round trip through the scaling), so fixed and unused vertices keep their exact bits.
 *
 * Step schedule: K equal steps, K = 20 by default whatever the time. Why a fixed count: a mode
 * of the surface with Laplacian eigenvalue λ is damped by (1 + λt/K)^-K instead of e^-λt, and
 * max over λ of that difference is about 0.27/K (1.3 % for K = 20) independently of t: the
 * modes that matter at time t are those with λt ~ 1, and a fixed K resolves them equally well
 * for every t. (A bound on dt instead would spend hundreds of factorizations on large times
 * where only smooth modes are left.) The geometric nonlinearity (L changes as the surface
 * moves) is followed at the same relative resolution.
 *
 * Solver: the cotangent stiffness -L is a sum over triangles of each triangle's Dirichlet
 * energy matrix, positive semi-definite for every real triangle (cot α cot β + cot β cot γ +
 * cot γ cot α = 1), and M is positive, so M - dt L is symmetric positive definite even where an
 * edge's weight is negative (non-Delaunay edges, obtuse triangles). Those weights are exact and
 * kept: clamping them would break the linear precision of L (a flat mesh would start to slide
 * in its plane). Only slivers are clamped: a triangle with a corner whose |cot| reaches
 * max_cot_weight (angles below ~0.006 or above ~179.994 degrees at the default 1e4) or with a
 * zero-length side gets its three cotangents clamped to [0, max_cot_weight], a non-negative
 * (hence again semi-definite) stand-in; its edges are counted in the report. The mass gets a
 * tiny floor so that a vertex whose triangles all collapsed keeps a non-singular row. CHOLMOD
 * analyzes the (fixed) pattern once and refactorizes every step; one solve handles the three
 * coordinate columns. CHOLMOD's own scratch memory comes from SuiteSparse's allocator, not from
 * srm_set_allocator's hooks (CHOLMOD 3 has no per-call hook).
 *
 * Boundary: surface-boundary vertices are held fixed (Dirichlet), so they stay exactly on the
 * boundary curve and the exaggerated mesh has the original boundary. */
#include "aniso.h"

#include <cholmod.h>
#include <math.h>
#include <string.h>

/* Mass floor relative to the mean vertex mass: keeps the row of a vertex whose triangles all
 * have zero area from losing its diagonal mass term. */
#define MASS_FLOOR 1e-10

void srm_flow_options_default(srm_flow_options *opt)
{
    opt->steps = 0;
    opt->max_cot_weight = 1e4;
    opt->preserve_volume = 0;
    opt->time_scale = 1e-3;
}

static void sub3(const double *a, const double *b, double *out)
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double cross_norm(const double *a, const double *b)
{
    double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
    return sqrt(c0 * c0 + c1 * c1 + c2 * c2);
}

/* cot of the angle between a and b; false when |cot| >= max or it is undefined (a side of
 * length zero, non-finite input): the triangle is then treated as degenerate. */
static bool safe_cot(const double *a, const double *b, double max, double *cot)
{
    double d = dot3(a, b), c = cross_norm(a, b);
    if (!(c * max > fabs(d))) { /* |cot| >= max, or 0/0, or NaN */
        *cot = d > 0 ? max : 0.0; /* its clamp to [0, max] */
        return false;
    }
    *cot = d / c;
    return true;
}

size_t srm_cot_weights(const srm_topo *t, const double *positions, double max_weight,
                       double *weight, uint8_t *clamped)
{
    memset(weight, 0, (size_t)t->edge_count * sizeof *weight);
    memset(clamped, 0, t->edge_count);
    for (uint32_t f = 0; f < t->face_count; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        double cot[3];
        bool ok = true;
        for (uint32_t k = 0; k < 3; k++) {
            /* half-edge 3f + k runs v[k] -> v[k+1]; the corner opposite it is v[k+2] */
            const double *o = positions + 3 * (size_t)v[(k + 2) % 3];
            double a[3], b[3];
            sub3(positions + 3 * (size_t)v[k], o, a);
            sub3(positions + 3 * (size_t)v[(k + 1) % 3], o, b);
            ok &= safe_cot(a, b, max_weight, &cot[k]);
        }
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t e = t->edge_of[3 * f + k];
            if (!ok) {
                /* A sliver: clamp its cotangents to [0, max]; non-negative weights keep this
                 * triangle's stiffness positive semi-definite, like the exact ones do. */
                cot[k] = cot[k] < 0 ? 0 : cot[k] > max_weight ? max_weight : cot[k];
                clamped[e] = 1;
            }
            weight[e] += 0.5 * cot[k];
        }
    }
    size_t count = 0;
    for (uint32_t e = 0; e < t->edge_count; e++) count += clamped[e];
    return count;
}

void srm_mixed_voronoi_mass(const srm_topo *t, const double *positions, double *mass)
{
    memset(mass, 0, (size_t)t->vertex_count * sizeof *mass);
    for (uint32_t f = 0; f < t->face_count; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        const double *p[3] = {positions + 3 * (size_t)v[0], positions + 3 * (size_t)v[1],
                              positions + 3 * (size_t)v[2]};
        double e[3][3], len2[3], d[3]; /* e[k]: side opposite corner k; d[k]: dot at corner k */
        for (int k = 0; k < 3; k++) {
            sub3(p[(k + 2) % 3], p[(k + 1) % 3], e[k]);
            len2[k] = dot3(e[k], e[k]);
        }
        for (int k = 0; k < 3; k++) {
            /* sides leaving corner k: e[(k+2)%3] (to k+1) and -e[(k+1)%3] (to k+2) */
            d[k] = -dot3(e[(k + 2) % 3], e[(k + 1) % 3]);
        }
        double twice_area = cross_norm(e[1], e[2]);
        double area = 0.5 * twice_area;
        if (!(twice_area > 0.0) || !isfinite(twice_area)) continue; /* degenerate: no area */
        int obtuse = d[0] < 0 ? 0 : d[1] < 0 ? 1 : d[2] < 0 ? 2 : -1;
        if (obtuse >= 0) {
            for (int k = 0; k < 3; k++) mass[v[k]] += k == obtuse ? 0.5 * area : 0.25 * area;
            continue;
        }
        /* Voronoi part of corner k: (|side to k+1|² cot(k+2) + |side to k+2|² cot(k+1)) / 8,
         * with cot(j) = d[j] / (2 area). */
        for (int k = 0; k < 3; k++) {
            int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            mass[v[k]] += (len2[k2] * d[k2] + len2[k1] * d[k1]) / (8.0 * twice_area);
        }
    }
}

/* The linear system of one flow: unknowns are the free vertices, the sparsity pattern of the
 * upper triangle of M - dt L is fixed, CHOLMOD's analysis is kept across steps. */
typedef struct flow_system {
    uint32_t n;                   /* free vertices */
    uint32_t *index;              /* V: unknown of each vertex, SRM_NONE when fixed or unused */
    uint32_t *vertex;             /* n: vertex of each unknown */
    SuiteSparse_long *edge_slot;  /* E: entry of A for an edge between two free vertices, or -1 */
    SuiteSparse_long *diag_slot;  /* n */
    cholmod_common cc;
    bool started;
    cholmod_sparse *A;
    cholmod_factor *L;
    cholmod_dense *B;
} flow_system;

static void system_free(flow_system *s)
{
    if (s->started) {
        cholmod_l_free_sparse(&s->A, &s->cc);
        cholmod_l_free_factor(&s->L, &s->cc);
        cholmod_l_free_dense(&s->B, &s->cc);
        cholmod_l_finish(&s->cc);
    }
    srm_free(s->index);
    srm_free(s->vertex);
    srm_free(s->edge_slot);
    srm_free(s->diag_slot);
    memset(s, 0, sizeof *s);
}

static srm_status cholmod_failure(flow_system *s, const char *what, srm_error *err)
{
    if (s->cc.status == CHOLMOD_OUT_OF_MEMORY)
        return srm_fail(err, SRM_ERR_NOMEM, "mean-curvature flow: CHOLMOD ran out of memory in %s", what);
    return srm_fail(err, SRM_ERR_NUMERIC, "mean-curvature flow: CHOLMOD %s failed (status %d)", what, s->cc.status);
}

/* Numbers the free vertices (used, not on the boundary). */
static srm_status number_unknowns(flow_system *s, const srm_topo *t, size_t *fixed)
{
    s->index = srm_alloc_array(t->vertex_count, sizeof *s->index);
    s->vertex = srm_alloc_array(t->vertex_count, sizeof *s->vertex);
    if (!s->index || !s->vertex) return SRM_ERR_NOMEM;
    *fixed = 0;
    for (uint32_t v = 0; v < t->vertex_count; v++) {
        s->index[v] = SRM_NONE;
        if (t->out[v] == SRM_NONE) continue;
        if (srm_topo_is_boundary_vertex(t, v)) {
            (*fixed)++;
            continue;
        }
        s->vertex[s->n] = v;
        s->index[v] = s->n++;
    }
    return SRM_OK;
}

/* Upper-triangular CSC pattern of A: column j holds the free neighbours with a smaller index
 * (sorted) and then the diagonal. Records where each edge's and each diagonal's value goes. */
static srm_status build_pattern(flow_system *s, const srm_topo *t, srm_error *err)
{
    const uint32_t n = s->n;
    size_t nnz = n;
    for (uint32_t e = 0; e < t->edge_count; e++) {
        uint32_t h = t->edge_he[e];
        if (s->index[srm_he_src(t, h)] != SRM_NONE && s->index[srm_he_dst(t, h)] != SRM_NONE) nnz++;
    }
    s->A = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &s->cc);
    s->edge_slot = srm_alloc_array(t->edge_count, sizeof *s->edge_slot);
    s->diag_slot = srm_alloc_array(n, sizeof *s->diag_slot);
    uint32_t *slot_edge = srm_alloc_array(nnz, sizeof *slot_edge);
    if (!s->A || !s->edge_slot || !s->diag_slot || !slot_edge) {
        srm_free(slot_edge);
        return s->A ? srm_fail(err, SRM_ERR_NOMEM, "mean-curvature flow: out of memory")
                    : cholmod_failure(s, "allocation", err);
    }
    SuiteSparse_long *p = s->A->p, *row = s->A->i;
    memset(p, 0, ((size_t)n + 1) * sizeof *p);
    for (uint32_t e = 0; e < t->edge_count; e++) {
        uint32_t h = t->edge_he[e], a = s->index[srm_he_src(t, h)], b = s->index[srm_he_dst(t, h)];
        s->edge_slot[e] = -1;
        if (a != SRM_NONE && b != SRM_NONE) p[(a > b ? a : b) + 1]++;
    }
    for (uint32_t j = 0; j < n; j++) p[j + 1] += p[j] + 1; /* + 1: the diagonal */
    SuiteSparse_long *fill = (SuiteSparse_long *)srm_alloc_array(n, sizeof *fill);
    if (!fill) {
        srm_free(slot_edge);
        return srm_fail(err, SRM_ERR_NOMEM, "mean-curvature flow: out of memory");
    }
    for (uint32_t j = 0; j < n; j++) fill[j] = p[j];
    for (uint32_t e = 0; e < t->edge_count; e++) {
        uint32_t h = t->edge_he[e], a = s->index[srm_he_src(t, h)], b = s->index[srm_he_dst(t, h)];
        if (a == SRM_NONE || b == SRM_NONE) continue;
        uint32_t col = a > b ? a : b, lo = a > b ? b : a;
        SuiteSparse_long k = fill[col]++;
        row[k] = lo;
        slot_edge[k] = e;
    }
    for (uint32_t j = 0; j < n; j++) {
        SuiteSparse_long first = p[j], last = p[j + 1] - 1; /* last is the diagonal */
        for (SuiteSparse_long k = first + 1; k < last; k++) { /* insertion sort by row */
            SuiteSparse_long r = row[k];
            uint32_t e = slot_edge[k];
            SuiteSparse_long q = k;
            for (; q > first && row[q - 1] > r; q--) {
                row[q] = row[q - 1];
                slot_edge[q] = slot_edge[q - 1];
            }
            row[q] = r;
            slot_edge[q] = e;
        }
        row[last] = j;
        s->diag_slot[j] = last;
        for (SuiteSparse_long k = first; k < last; k++) s->edge_slot[slot_edge[k]] = k;
    }
    srm_free(fill);
    srm_free(slot_edge);
    return SRM_OK;
}

/* Work arrays of the flow, in normalized coordinates. */
typedef struct flow_work {
    double *y;          /* 3V positions, scaled to unit diagonal */
    double *weight;     /* E */
    double *mass;       /* V */
    uint8_t *clamped;   /* E: this step */
    uint8_t *ever;      /* E: any step */
    double area0;       /* initial surface area (normalized), for messages */
} flow_work;

static void work_free(flow_work *w)
{
    srm_free(w->y);
    srm_free(w->weight);
    srm_free(w->mass);
    srm_free(w->clamped);
    srm_free(w->ever);
}

/* Fills A = M - dt L and B = M Y + dt (weights to fixed neighbours) Y_fixed. */
static void assemble(flow_system *s, const srm_topo *t, const flow_work *w, double dt)
{
    double *ax = s->A->x, *bx = s->B->x;
    const uint32_t n = s->n;
    memset(ax, 0, (size_t)s->A->nzmax * sizeof *ax);
    double total = 0.0;
    for (uint32_t j = 0; j < n; j++) total += w->mass[s->vertex[j]];
    double floor_mass = MASS_FLOOR * (total > 0 ? total / n : 1.0);
    for (uint32_t j = 0; j < n; j++) {
        uint32_t v = s->vertex[j];
        double m = w->mass[v] > floor_mass ? w->mass[v] : floor_mass;
        ax[s->diag_slot[j]] = m;
        for (int d = 0; d < 3; d++) bx[j + (size_t)d * n] = m * w->y[3 * (size_t)v + d];
    }
    for (uint32_t e = 0; e < t->edge_count; e++) {
        uint32_t h = t->edge_he[e], a = srm_he_src(t, h), b = srm_he_dst(t, h);
        uint32_t ia = s->index[a], ib = s->index[b];
        double c = dt * w->weight[e];
        if (ia != SRM_NONE) ax[s->diag_slot[ia]] += c;
        if (ib != SRM_NONE) ax[s->diag_slot[ib]] += c;
        if (ia != SRM_NONE && ib != SRM_NONE) {
            ax[s->edge_slot[e]] = -c;
        } else if (ia != SRM_NONE || ib != SRM_NONE) {
            uint32_t j = ia != SRM_NONE ? ia : ib, fixed = ia != SRM_NONE ? b : a;
            for (int d = 0; d < 3; d++) bx[j + (size_t)d * n] += c * w->y[3 * (size_t)fixed + d];
        }
    }
}

static double signed_volume(const srm_topo *t, const double *y)
{
    double vol = 0.0;
    for (uint32_t f = 0; f < t->face_count; f++) {
        const double *a = y + 3 * (size_t)t->tri[3 * f], *b = y + 3 * (size_t)t->tri[3 * f + 1],
                     *c = y + 3 * (size_t)t->tri[3 * f + 2];
        vol += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    return vol / 6.0;
}

/* Desbrun et al. §5: scale about the vertex centroid back to the initial volume. Not when the
 * surface has (nearly) collapsed or turned inside out: blowing up a degenerate surface by a
 * large factor gives nothing sensible, so a step that would need k > 2 is left unscaled. */
static void restore_volume(const flow_system *s, const srm_topo *t, double *y, double volume0)
{
    double v = signed_volume(t, y);
    if (!(v * volume0 > 0.0) || !(8.0 * v / volume0 >= 1.0)) return;
    double k = cbrt(volume0 / v), c[3] = {0, 0, 0};
    for (uint32_t j = 0; j < s->n; j++)
        for (int d = 0; d < 3; d++) c[d] += y[3 * (size_t)s->vertex[j] + d];
    for (int d = 0; d < 3; d++) c[d] /= s->n;
    for (uint32_t j = 0; j < s->n; j++)
        for (int d = 0; d < 3; d++) {
            double *q = y + 3 * (size_t)s->vertex[j] + d;
            *q = c[d] + k * (*q - c[d]);
        }
}

/* One implicit step: weights and masses of the current y, factorize, solve, update y. */
static srm_status flow_step(flow_system *s, const srm_topo *t, flow_work *w, double dt,
                            double max_weight, uint32_t step, srm_flow_report *rep, srm_error *err)
{
    size_t clamped = srm_cot_weights(t, w->y, max_weight, w->weight, w->clamped);
    for (uint32_t e = 0; e < t->edge_count; e++) w->ever[e] |= w->clamped[e];
    if (clamped > rep->clamped_edge_max) rep->clamped_edge_max = clamped;
    srm_mixed_voronoi_mass(t, w->y, w->mass);
    assemble(s, t, w, dt);
    if (!s->L) {
        s->L = cholmod_l_analyze(s->A, &s->cc);
        if (!s->L) return cholmod_failure(s, "analysis", err);
    }
    if (!cholmod_l_factorize(s->A, s->L, &s->cc) || s->cc.status < CHOLMOD_OK)
        return cholmod_failure(s, "factorization", err);
    if (s->cc.status == CHOLMOD_NOT_POSDEF || (size_t)s->L->minor < s->n) {
        double area = 0.0;
        for (uint32_t v = 0; v < t->vertex_count; v++) area += w->mass[v];
        return srm_fail(err, SRM_ERR_NUMERIC,
                        "mean-curvature flow: the system of step %u of %u is numerically not positive "
                        "definite (pivot %ld of %u; %zu clamped cotangent weights; area %.3g of the "
                        "initial %.3g): the surface has collapsed (mean-curvature flow shrinks thin "
                        "parts to curves and points); use a shorter time",
                        step + 1, rep->steps_planned, (long)s->L->minor, s->n, clamped, area, w->area0);
    }
    cholmod_dense *x = cholmod_l_solve(CHOLMOD_A, s->L, s->B, &s->cc);
    if (!x) return cholmod_failure(s, "solve", err);
    const double *xx = x->x;
    for (size_t k = 0; k < 3 * (size_t)s->n; k++)
        if (!isfinite(xx[k])) {
            cholmod_l_free_dense(&x, &s->cc);
            return srm_fail(err, SRM_ERR_NUMERIC, "mean-curvature flow: step %u produced a non-finite position", step + 1);
        }
    for (uint32_t j = 0; j < s->n; j++)
        for (int d = 0; d < 3; d++) w->y[3 * (size_t)s->vertex[j] + d] = xx[j + (size_t)d * s->n];
    cholmod_l_free_dense(&x, &s->cc);
    return SRM_OK;
}

/* Bounding box of the used vertices: centre and diagonal. */
static srm_status normalization(const srm_mesh *mesh, const srm_topo *t, double centre[3],
                                double *diagonal, srm_error *err)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < t->vertex_count; v++) {
        if (t->out[v] == SRM_NONE) continue;
        for (int d = 0; d < 3; d++) {
            double x = mesh->positions[3 * (size_t)v + d];
            if (!isfinite(x))
                return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: vertex %u has a non-finite coordinate", v);
            lo[d] = x < lo[d] ? x : lo[d];
            hi[d] = x > hi[d] ? x : hi[d];
        }
    }
    double d2 = 0.0;
    for (int d = 0; d < 3; d++) {
        centre[d] = 0.5 * (lo[d] + hi[d]);
        d2 += (hi[d] - lo[d]) * (hi[d] - lo[d]);
    }
    *diagonal = sqrt(d2);
    if (!(*diagonal > 0.0) || !isfinite(*diagonal))
        return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: the mesh's bounding box is degenerate (diagonal %g)", *diagonal);
    return SRM_OK;
}

static srm_status check_arguments(const srm_mesh *mesh, double time, const srm_flow_options *opt,
                                  const double *out, srm_error *err)
{
    if (!mesh || !out || (mesh->vertex_count && !mesh->positions) || (mesh->face_count && !mesh->triangles))
        return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: NULL mesh, positions or output");
    if (out == mesh->positions)
        return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: the output must not alias the mesh's positions");
    if (!isfinite(time) || time < 0)
        return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: time %g is not a finite number >= 0", time);
    if (!(opt->max_cot_weight > 0) || !isfinite(opt->max_cot_weight))
        return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: max_cot_weight %g is not a finite number > 0", opt->max_cot_weight);
    if (mesh->vertex_count >= UINT32_MAX || mesh->face_count >= UINT32_MAX / 3)
        return srm_fail(err, SRM_ERR_INVALID, "mean-curvature flow: the mesh is too large (%zu vertices, %zu faces)", mesh->vertex_count, mesh->face_count);
    return SRM_OK;
}

/* The flow itself, once topology and scale are known: y holds the normalized positions. */
static srm_status run_flow(const srm_topo *t, flow_work *w, double time, const srm_flow_options *opt,
                           srm_flow_report *rep, srm_error *err)
{
    flow_system s;
    memset(&s, 0, sizeof s);
    srm_status st = number_unknowns(&s, t, &rep->fixed_vertex_count);
    if (st != SRM_OK) {
        system_free(&s);
        return srm_fail(err, st, "mean-curvature flow: out of memory");
    }
    rep->free_vertex_count = s.n;
    if (s.n == 0 || time == 0.0) {
        system_free(&s);
        return SRM_OK;
    }
    if (!cholmod_l_start(&s.cc)) {
        system_free(&s);
        return srm_fail(err, SRM_ERR_NUMERIC, "mean-curvature flow: CHOLMOD could not start");
    }
    s.started = true;
    s.cc.print = 0;            /* the library never prints */
    s.cc.error_handler = NULL; /* errors come back through cc.status */
    /* Simplicial LDL': no BLAS, so the result does not depend on the BLAS thread count (the
     * supernodal path's multithreaded dgemm sums in a thread-dependent order). */
    s.cc.supernodal = CHOLMOD_SIMPLICIAL;
    /* Keep the ordering with less fill of AMD and METIS (nested dissection suits meshes: about
     * 10 % less fill and 20-40 % faster factorizations on the horse); analysis is done once. */
    s.cc.nmethods = 2;
    s.cc.method[0].ordering = CHOLMOD_AMD;
    s.cc.method[1].ordering = CHOLMOD_METIS;
    st = build_pattern(&s, t, err);
    if (st == SRM_OK) {
        s.B = cholmod_l_allocate_dense(s.n, 3, s.n, CHOLMOD_REAL, &s.cc);
        if (!s.B) st = cholmod_failure(&s, "allocation", err);
    }
    uint32_t steps = opt->steps ? opt->steps : SRM_FLOW_DEFAULT_STEPS;
    rep->steps_planned = steps;
    double dt = time / steps;
    bool keep_volume = opt->preserve_volume && rep->fixed_vertex_count == 0;
    double volume0 = keep_volume ? signed_volume(t, w->y) : 0.0;
    rep->step_time = dt;
    rep->volume_preserved = keep_volume;
    for (uint32_t k = 0; st == SRM_OK && k < steps; k++) {
        st = flow_step(&s, t, w, dt, opt->max_cot_weight, k, rep, err);
        if (st == SRM_OK && keep_volume) restore_volume(&s, t, w->y, volume0);
        if (st == SRM_OK) rep->steps = k + 1;
    }
    system_free(&s);
    return st;
}

srm_status srm_mean_curvature_flow(const srm_mesh *mesh, double time, const srm_flow_options *opt,
                                   double *out, srm_flow_report *report, srm_error *err)
{
    double start = srm_now();
    srm_flow_options defaults;
    srm_flow_options_default(&defaults);
    if (!opt) opt = &defaults;
    srm_flow_report rep;
    memset(&rep, 0, sizeof rep);
    if (report) *report = rep;
    srm_status st = check_arguments(mesh, time, opt, out, err);
    if (st != SRM_OK) return st;
    if (mesh->vertex_count) memcpy(out, mesh->positions, 3 * mesh->vertex_count * sizeof *out);
    if (time == 0.0 || mesh->face_count == 0) return SRM_OK;

    srm_topo t;
    srm_error topo_err;
    st = srm_topo_build(&t, mesh->triangles, mesh->face_count, mesh->vertex_count, &topo_err);
    if (st != SRM_OK)
        return srm_fail(err, st, "mean-curvature flow needs a manifold, consistently oriented mesh: %s", topo_err.message);
    double centre[3], diag = 0.0;
    flow_work w = {0};
    st = normalization(mesh, &t, centre, &diag, err);
    if (st == SRM_OK) {
        w.y = srm_alloc_array(3 * mesh->vertex_count, sizeof *w.y);
        w.weight = srm_alloc_array(t.edge_count, sizeof *w.weight);
        w.mass = srm_alloc_array(t.vertex_count, sizeof *w.mass);
        w.clamped = srm_alloc_array(t.edge_count, 1);
        w.ever = srm_calloc(t.edge_count, 1);
        if (!w.y || !w.weight || !w.mass || !w.clamped || !w.ever)
            st = srm_fail(err, SRM_ERR_NOMEM, "mean-curvature flow: out of memory");
    }
    if (st == SRM_OK) {
        for (size_t k = 0; k < 3 * mesh->vertex_count; k++)
            w.y[k] = (mesh->positions[k] - centre[k % 3]) / diag;
        rep.bbox_diagonal = diag;
        srm_mixed_voronoi_mass(&t, w.y, w.mass);
        for (uint32_t v = 0; v < t.vertex_count; v++) w.area0 += w.mass[v];
        st = run_flow(&t, &w, time, opt, &rep, err);
    }
    if (st == SRM_OK) {
        for (uint32_t v = 0; v < t.vertex_count; v++) {
            if (t.out[v] == SRM_NONE || srm_topo_is_boundary_vertex(&t, v)) continue;
            for (int d = 0; d < 3; d++) out[3 * (size_t)v + d] = centre[d] + diag * w.y[3 * (size_t)v + d];
        }
    } else if (mesh->vertex_count) {
        memcpy(out, mesh->positions, 3 * mesh->vertex_count * sizeof *out);
    }
    if (w.ever)
        for (uint32_t e = 0; e < t.edge_count; e++) rep.clamped_edge_count += w.ever[e];
    work_free(&w);
    srm_topo_free(&t);
    rep.seconds = srm_now() - start;
    if (report) *report = rep;
    return st;
}
