/* The optimization schedule of the parameterization (paper §4.3, DESIGN §5.5): every pass runs
 * all edge-diamond regions, then all vertex regions; J is reported before and after.
 *
 * Determinism with threads: regions are processed colour by colour in a fixed order, and two
 * regions of one colour never touch the same data, so they may run concurrently and the result
 * is the same as running them one after the other in any order. A region step reads the
 * parameters of its free vertices and of their rings and rings' rings (the terms of J and the
 * triangles it checks) and writes its free vertices only, all of which lie in its closed region
 * (Λ_e or Λ'_b) with their rings. Two edge regions whose diamonds share no base vertex, and two
 * vertex regions whose base vertices are more than two base edges apart, have disjoint closed
 * regions and disjoint bucket faces, so neither reads what the other writes: a vertex read by
 * one and written by the other would have its ring, hence a vertex of the first region's
 * closed region, in the second's. The face buckets are rebuilt after every colour. */
#include "param.h"

#include <omp.h>
#include <string.h>

/* ---- shared problem data ---- */

void srm_opt_problem_free(srm_opt_problem *p)
{
    if (!p) return;
    srm_free(p->face_start);
    srm_free(p->face_vertex);
    memset(p, 0, sizeof *p);
}

void srm_opt_problem_index(srm_opt_problem *p)
{
    uint32_t nf = p->atlas->face_count, nv = p->mesh_topo->vertex_count;
    memset(p->face_start, 0, ((size_t)nf + 1) * sizeof *p->face_start);
    for (uint32_t v = 0; v < nv; v++)
        if (p->uv[v].face < nf) p->face_start[p->uv[v].face + 1]++;
    for (uint32_t f = 0; f < nf; f++)
        p->face_start[f + 1] += p->face_start[f];
    /* counting sort with the running start as cursor, then shift back */
    for (uint32_t v = 0; v < nv; v++)
        if (p->uv[v].face < nf) p->face_vertex[p->face_start[p->uv[v].face]++] = v;
    for (uint32_t f = nf; f > 0; f--)
        p->face_start[f] = p->face_start[f - 1];
    p->face_start[0] = 0;
}

srm_status srm_opt_problem_init(srm_opt_problem *p, const srm_topo *mesh_topo, const srm_mvp *mvp,
                                const srm_atlas *atlas, srm_uv *uv, srm_error *err)
{
    memset(p, 0, sizeof *p);
    p->mesh_topo = mesh_topo;
    p->mvp = mvp;
    p->atlas = atlas;
    p->uv = uv;
    p->face_start = srm_alloc_array((size_t)atlas->face_count + 1, sizeof *p->face_start);
    p->face_vertex = srm_alloc_array(mesh_topo->vertex_count, sizeof *p->face_vertex);
    if (!p->face_start || !p->face_vertex) {
        srm_opt_problem_free(p);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory indexing the parameterization");
    }
    srm_opt_problem_index(p);
    return SRM_OK;
}

srm_status srm_opt_workspace_init(srm_opt_workspace *w, uint32_t vertex_count, srm_error *err)
{
    w->local = srm_alloc_array(vertex_count, sizeof *w->local);
    if (!w->local) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for optimizer scratch");
    for (uint32_t v = 0; v < vertex_count; v++)
        w->local[v] = SRM_NONE;
    return SRM_OK;
}

void srm_opt_workspace_free(srm_opt_workspace *w)
{
    if (!w) return;
    srm_free(w->local);
    w->local = NULL;
}

/* Marks the moved vertices of the faces the check found newly flipped. */
static void mark_culprits(const srm_step_check *chk, const uint32_t *vertex, uint32_t count,
                          uint8_t *culprit)
{
    for (uint32_t f = 0; f < chk->face_count; f++) {
        if (!chk->flipped[f]) continue;
        const uint32_t *c = chk->mesh_topo->tri + 3 * (size_t)chk->face[f];
        for (uint32_t i = 0; i < count; i++)
            if (vertex[i] == c[0] || vertex[i] == c[1] || vertex[i] == c[2]) culprit[i] = 1;
    }
}

srm_status srm_opt_apply_step(const srm_opt_problem *p, const uint32_t *vertex, const srm_uv *s,
                              uint32_t count, srm_region_result *res, uint8_t *culprit,
                              srm_error *err)
{
    srm_step_check chk;
    srm_status st =
        srm_step_check_begin(&chk, p->mesh_topo, p->mvp, p->atlas, p->uv, vertex, count, err);
    if (st != SRM_OK) return st;
    srm_uv *old = srm_alloc_array(count, sizeof *old);
    if (!old) {
        srm_step_check_free(&chk);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory in a region step");
    }
    for (uint32_t i = 0; i < count; i++) {
        old[i] = p->uv[vertex[i]];
        p->uv[vertex[i]] = s[i];
    }
    double after;
    res->new_flips = srm_step_check_end(&chk, p->mvp, p->atlas, p->uv, &after);
    res->energy_before = chk.energy_before;
    res->accepted = res->new_flips == 0 && after <= chk.energy_before;
    res->energy_after = res->accepted ? after : chk.energy_before;
    if (culprit && res->new_flips) mark_culprits(&chk, vertex, count, culprit);
    if (!res->accepted)
        for (uint32_t i = 0; i < count; i++)
            p->uv[vertex[i]] = old[i];
    srm_free(old);
    srm_step_check_free(&chk);
    return SRM_OK;
}

/* ---- colouring ---- */

/* The diamond corners of base edge e. */
static uint32_t edge_corners(const srm_atlas *a, uint32_t e, uint32_t c[4])
{
    const srm_topo *t = a->topo;
    uint32_t he = t->edge_he[e], n = 0;
    c[n++] = a->tri[he];
    c[n++] = a->tri[srm_he_next(he)];
    c[n++] = a->tri[srm_he_prev(he)];
    if (t->twin[he] != SRM_NONE) c[n++] = a->tri[srm_he_prev(t->twin[he])];
    return n;
}

/* Edges whose diamonds contain base vertex b: the edges of b's fan faces. */
static uint32_t vertex_diamonds(const srm_atlas *a, uint32_t b, uint32_t *out)
{
    uint32_t n = 0;
    for (uint32_t i = a->fan_start[b]; i < a->fan_start[b + 1]; i++) {
        uint32_t f = a->fan_he[i] / 3;
        for (unsigned k = 0; k < 3; k++)
            out[n++] = a->topo->edge_of[3 * f + k];
    }
    return n;
}

static uint32_t max_fan(const srm_atlas *a)
{
    uint32_t m = 0;
    for (uint32_t b = 0; b < a->vertex_count; b++)
        if (srm_atlas_fan_size(a, b) > m) m = srm_atlas_fan_size(a, b);
    return m;
}

/* Greedy colouring step: the smallest colour none of the n already coloured neighbours nb[]
 * has (used[] is all zero on entry and on return; colours above cap cannot be taken by a
 * neighbour, since it has at most cap of them); raises *ncolours to cover it. */
static uint32_t smallest_free_colour(const uint32_t *colour, const uint32_t *nb, uint32_t n,
                                     uint8_t *used, size_t cap, uint32_t *ncolours)
{
    for (uint32_t i = 0; i < n; i++)
        if (colour[nb[i]] != SRM_NONE && colour[nb[i]] <= cap) used[colour[nb[i]]] = 1;
    uint32_t col = 0;
    while (used[col])
        col++;
    if (col + 1 > *ncolours) *ncolours = col + 1;
    for (uint32_t i = 0; i < n; i++)
        if (colour[nb[i]] != SRM_NONE && colour[nb[i]] <= cap) used[colour[nb[i]]] = 0;
    return col;
}

/* Colours base edges so that diamonds of one colour share no base vertex. */
static srm_status colour_edges(const srm_atlas *a, uint32_t *colour, uint32_t *ncolours)
{
    uint32_t ne = a->topo->edge_count, fan = max_fan(a);
    size_t cap = 4 * 3 * (size_t)fan;
    uint32_t *nb = srm_alloc_array(cap, sizeof *nb);
    uint8_t *used = srm_calloc(cap + 1, 1);
    if (!nb || !used) {
        srm_free(nb);
        srm_free(used);
        return SRM_ERR_NOMEM;
    }
    *ncolours = 0;
    for (uint32_t e = 0; e < ne; e++)
        colour[e] = SRM_NONE;
    for (uint32_t e = 0; e < ne; e++) {
        uint32_t c[4], n = 0, nc = edge_corners(a, e, c);
        for (uint32_t i = 0; i < nc; i++)
            n += vertex_diamonds(a, c[i], nb + n);
        colour[e] = smallest_free_colour(colour, nb, n, used, cap, ncolours);
    }
    srm_free(nb);
    srm_free(used);
    return SRM_OK;
}

/* Neighbours of b in the base mesh (its fan faces' vertices other than b). */
static uint32_t base_neighbours(const srm_atlas *a, uint32_t b, uint32_t *out)
{
    uint32_t n = 0;
    for (uint32_t i = a->fan_start[b]; i < a->fan_start[b + 1]; i++) {
        uint32_t f = a->fan_he[i] / 3;
        for (unsigned k = 0; k < 3; k++)
            if (a->tri[3 * f + k] != b) out[n++] = a->tri[3 * f + k];
    }
    return n;
}

/* Colours base vertices so that two of one colour are more than two edges apart. */
static srm_status colour_vertices(const srm_atlas *a, uint32_t *colour, uint32_t *ncolours)
{
    uint32_t nv = a->vertex_count, fan = max_fan(a);
    size_t ring = 2 * (size_t)fan, cap = ring + ring * ring;
    uint32_t *nb = srm_alloc_array(cap, sizeof *nb);
    uint8_t *used = srm_calloc(cap + 2, 1);
    if (!nb || !used) {
        srm_free(nb);
        srm_free(used);
        return SRM_ERR_NOMEM;
    }
    *ncolours = 0;
    for (uint32_t b = 0; b < nv; b++)
        colour[b] = SRM_NONE;
    for (uint32_t b = 0; b < nv; b++) {
        if (srm_atlas_fan_size(a, b) == 0) continue;
        uint32_t n1 = base_neighbours(a, b, nb), n = n1;
        for (uint32_t i = 0; i < n1; i++)
            n += base_neighbours(a, nb[i], nb + n);
        colour[b] = smallest_free_colour(colour, nb, n, used, cap, ncolours);
    }
    srm_free(nb);
    srm_free(used);
    return SRM_OK;
}

/* Items sorted by colour (stable: index order within a colour); start has ncolours + 1. */
static srm_status group_by_colour(const uint32_t *colour, uint32_t n, uint32_t ncolours,
                                  uint32_t **start, uint32_t **item)
{
    *start = srm_calloc((size_t)ncolours + 2, sizeof **start);
    *item = srm_alloc_array(n, sizeof **item);
    if (!*start || !*item) return SRM_ERR_NOMEM;
    for (uint32_t i = 0; i < n; i++)
        if (colour[i] != SRM_NONE) (*start)[colour[i] + 1]++;
    for (uint32_t c = 0; c < ncolours; c++)
        (*start)[c + 1] += (*start)[c];
    uint32_t *cursor = srm_alloc_array((size_t)ncolours + 1, sizeof *cursor);
    if (!cursor) return SRM_ERR_NOMEM;
    memcpy(cursor, *start, ((size_t)ncolours + 1) * sizeof *cursor);
    for (uint32_t i = 0; i < n; i++)
        if (colour[i] != SRM_NONE) (*item)[cursor[colour[i]]++] = i;
    srm_free(cursor);
    return SRM_OK;
}

/* ---- the schedule ---- */

typedef struct schedule {
    uint32_t ncolours;
    uint32_t *start; /* ncolours + 1 */
    uint32_t *item;
} schedule;

static void schedule_free(schedule *s)
{
    srm_free(s->start);
    srm_free(s->item);
    memset(s, 0, sizeof *s);
}

static srm_status schedule_build(const srm_atlas *a, bool edges, schedule *s)
{
    memset(s, 0, sizeof *s);
    uint32_t n = edges ? a->topo->edge_count : a->vertex_count;
    uint32_t *colour = srm_alloc_array(n, sizeof *colour);
    if (!colour) return SRM_ERR_NOMEM;
    srm_status st =
        edges ? colour_edges(a, colour, &s->ncolours) : colour_vertices(a, colour, &s->ncolours);
    if (st == SRM_OK) st = group_by_colour(colour, n, s->ncolours, &s->start, &s->item);
    srm_free(colour);
    if (st != SRM_OK) schedule_free(s);
    return st;
}

typedef struct run_state {
    srm_opt_problem *p;
    srm_opt_workspace *ws;  /* one per thread */
    srm_region_result *res; /* one per item of a colour */
    int threads;
} run_state;

static void tally(srm_optimize_stats *stats, bool edges, const srm_region_result *r)
{
    if (r->free_count == 0) return;
    if (edges) {
        stats->edge_regions++;
        stats->lbfgs_iterations += (uint64_t)(r->iterations > 0 ? r->iterations : 0);
    } else {
        stats->vertex_regions++;
    }
    if (r->improved && !r->accepted) stats->rejected_regions++;
}

/* Runs one colour; the first error (in item order) is returned. */
static srm_status run_colour(run_state *rs, bool edges, const uint32_t *item, uint32_t count,
                             srm_error *err)
{
    srm_status status = SRM_OK;
    srm_status *sts = srm_alloc_array(count, sizeof *sts);
    srm_error *errs = srm_alloc_array(count, sizeof *errs);
    if (!sts || !errs) {
        srm_free(sts);
        srm_free(errs);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory scheduling the optimization");
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(rs->threads)
    for (int64_t i = 0; i < (int64_t)count; i++) {
        srm_opt_workspace *ws = &rs->ws[omp_get_thread_num()];
        srm_error_clear(&errs[i]);
        sts[i] = edges ? srm_opt_edge_region(rs->p, item[i], ws, &rs->res[i], &errs[i])
                       : srm_opt_vertex_region(rs->p, item[i], ws, &rs->res[i], &errs[i]);
    }
    for (uint32_t i = 0; i < count && status == SRM_OK; i++)
        if (sts[i] != SRM_OK) {
            status = sts[i];
            if (err) *err = errs[i];
        }
    srm_free(sts);
    srm_free(errs);
    return status;
}

static srm_status run_regions(run_state *rs, bool edges, srm_optimize_stats *stats, srm_error *err)
{
    schedule s;
    if (schedule_build(rs->p->atlas, edges, &s) != SRM_OK)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory colouring the base mesh");
    srm_status st = SRM_OK;
    for (uint32_t c = 0; c < s.ncolours && st == SRM_OK; c++) {
        uint32_t lo = s.start[c], count = s.start[c + 1] - lo;
        st = run_colour(rs, edges, s.item + lo, count, err);
        for (uint32_t i = 0; i < count && st == SRM_OK; i++) /* a failed region left no result */
            tally(stats, edges, &rs->res[i]);
        srm_opt_problem_index(rs->p);
    }
    schedule_free(&s);
    return st;
}

static srm_status optimize_passes(srm_opt_problem *p, uint32_t passes, int threads,
                                  srm_optimize_stats *stats, srm_error *err)
{
    const srm_atlas *a = p->atlas;
    uint32_t nitems = a->topo->edge_count > a->vertex_count ? a->topo->edge_count : a->vertex_count;
    run_state rs = {p, srm_calloc((size_t)threads, sizeof *rs.ws),
                    srm_alloc_array(nitems, sizeof *rs.res), threads};
    srm_status st =
        rs.ws && rs.res ? SRM_OK : srm_fail(err, SRM_ERR_NOMEM, "out of memory for the optimizer");
    for (int t = 0; t < threads && st == SRM_OK; t++)
        st = srm_opt_workspace_init(&rs.ws[t], p->mesh_topo->vertex_count, err);
    for (uint32_t pass = 0; pass < passes && st == SRM_OK; pass++) {
        double t0 = srm_now();
        st = run_regions(&rs, true, stats, err);
        double t1 = srm_now();
        stats->seconds_edge += t1 - t0;
        if (st == SRM_OK) st = run_regions(&rs, false, stats, err);
        stats->seconds_vertex += srm_now() - t1;
    }
    for (int t = 0; rs.ws && t < threads; t++)
        srm_opt_workspace_free(&rs.ws[t]);
    srm_free(rs.ws);
    srm_free(rs.res);
    return st;
}

srm_status srm_param_optimize(const srm_topo *mesh_topo, const double *positions,
                              const srm_mvp *mvp, const srm_atlas *atlas, srm_uv *uv,
                              const srm_optimize_options *opt, srm_optimize_stats *stats,
                              srm_error *err)
{
    srm_optimize_stats local;
    if (!stats) stats = &local;
    memset(stats, 0, sizeof *stats);
    if (mvp->vertex_count != mesh_topo->vertex_count)
        return srm_fail(err, SRM_ERR_INVALID,
                        "the mean-value data has %u vertices but the mesh has %u",
                        mvp->vertex_count, mesh_topo->vertex_count);
    if (!(opt->stretch >= 0.0) || !isfinite(opt->stretch))
        return srm_fail(err, SRM_ERR_INVALID, "the stretch weight must be finite and >= 0 (got %g)",
                        opt->stretch);
    if (opt->stretch > 0.0 && !positions)
        return srm_fail(err, SRM_ERR_INVALID, "the stretch term needs the mesh's positions");
    int nt = opt->threads > 0 ? opt->threads : omp_get_max_threads();
    stats->energy_initial = srm_energy(mvp, atlas, uv, nt);
    srm_status st = SRM_OK;
    if (opt->passes > 0) {
        /* faces degenerate in the domain (srm_domain_triangle; the initialization leaves some on
         * the tiles' boundary curves) have an infinite stretch term, so the regions would leave
         * them out and never fatten them: they are re-solved first */
        srm_untangle_stats us;
        double t0 = srm_now();
        st = srm_param_untangle(mesh_topo, mvp, atlas, uv, &us, err);
        if (st != SRM_OK) return st;
        stats->untangled_regions = us.repaired_regions;
        stats->seconds_untangle = srm_now() - t0;
        srm_opt_problem p;
        double *weights = NULL;
        st = srm_stretch_weights(mesh_topo, positions, atlas->face_count, opt->stretch,
                                 opt->density, &weights, err);
        if (st == SRM_OK) st = srm_opt_problem_init(&p, mesh_topo, mvp, atlas, uv, err);
        if (st != SRM_OK) {
            srm_free(weights);
            return st;
        }
        p.stretch_c = weights;
        p.stretch_x = positions;
        st = optimize_passes(&p, opt->passes, nt, stats, err);
        srm_opt_problem_free(&p);
        srm_free(weights);
    }
    stats->energy_final = srm_energy(mvp, atlas, uv, nt);
    return st;
}
