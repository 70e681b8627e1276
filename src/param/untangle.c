/* Untangling: removes the chart flips the initialization left and the optimizer could not
 * remove (it only refuses new flips). A flipped triangle of chart b is repaired by re-solving
 * the mean-value system ρ(v) = Σ a_{vv'} ρ(v') in the plane of R_b for the vertices within k
 * rings of it (k = 1, 2, … SRM_UNTANGLE_MAX_RINGS), the ring beyond held fixed: with positive
 * weights such a local Tutte-like solve is fold-free wherever its fixed boundary is convex, and
 * in practice it straightens the fold. A repair is kept only when it lowers the number of
 * flipped (triangle, chart) pairs around it; J may rise a little, which is the price of a
 * bijective parameterization (paper §4.2: "a proper parameterization should also be
 * bijective"). Regions are processed one after the other in triangle order: deterministic.
 *
 * A triangle degenerate or turned over in the domain (srm_domain_triangle) is repaired the same
 * way and counts like a flip, although every chart may see it positive: the initialization puts
 * a tile's loop vertices on its boundary curve, a straight line of the domain that R_b bends,
 * so a face with three corners on one piece of it (an ear of the loop) has no domain area. The
 * stretch term of the optimizer is infinite on it, so no region could fatten it, and the
 * resampling, which places samples by domain area, left it almost empty (a sliver on 3holes
 * got output triangles 4.5 times the mean size). 14 to 74 such faces per model at the start
 * (3holes, bunny, horse, fandisk), none after. */
#include "param.h"

#include <math.h>
#include <string.h>

typedef struct untangle_work {
    uint32_t *mark;     /* V: region stamp */
    uint32_t *face_mark; /* F: stamp of the faces collected for the region */
    uint32_t *region;   /* region vertices */
    uint32_t count, capacity;
    uint32_t *faces;    /* faces touching the region */
    uint32_t face_count, face_capacity;
    srm_uv *saved;      /* old parameters of the region vertices */
    double *rho;        /* 2 per region vertex */
    uint8_t *is_free;
    uint32_t saved_capacity, rho_capacity, free_capacity;
    uint32_t *var;     /* region index → unknown of the system, SRM_NONE when fixed */
    int *rp, *ci;      /* its rows (CSR) */
    double *val, *rhs; /* and the fixed part, then the solution (2 columns) */
    uint32_t var_capacity, rp_capacity, ci_capacity, val_capacity, rhs_capacity;
    uint32_t *local;    /* V: region-local index (valid where mark == stamp) */
    uint32_t stamp;
} untangle_work;

static bool grow(void **p, uint32_t *cap, uint32_t need, size_t size)
{
    if (need <= *cap) return true;
    uint32_t c = *cap ? *cap : 64;
    while (c < need) c *= 2;
    void *q = srm_realloc_array(*p, c, size);
    if (!q) return false;
    *p = q;
    *cap = c;
    return true;
}

static bool add_vertex(untangle_work *w, uint32_t v)
{
    if (w->mark[v] == w->stamp) return true;
    if (!grow((void **)&w->region, &w->capacity, w->count + 1, sizeof *w->region)) return false;
    w->mark[v] = w->stamp;
    w->region[w->count++] = v;
    return true;
}

/* The vertices within `rings` rings of face f that lie in Ω_b. */
static bool collect_region(untangle_work *w, const srm_topo *mt, const srm_atlas *a,
                           const srm_uv *uv, uint32_t f, uint32_t b, uint32_t rings)
{
    w->stamp++;
    w->count = 0;
    for (int k = 0; k < 3; k++)
        if (!add_vertex(w, mt->tri[3 * (size_t)f + k])) return false;
    uint32_t begin = 0;
    for (uint32_t r = 0; r < rings; r++) {
        uint32_t end = w->count;
        for (uint32_t i = begin; i < end; i++) {
            uint32_t v = w->region[i], h0 = mt->out[v];
            for (uint32_t h = h0; h != SRM_NONE;) {
                uint32_t n = srm_he_dst(mt, h), m = srm_he_src(mt, srm_he_prev(h));
                if (srm_uv_in_chart(a->tri, &uv[n], b) && !add_vertex(w, n)) return false;
                if (srm_uv_in_chart(a->tri, &uv[m], b) && !add_vertex(w, m)) return false;
                h = srm_topo_ccw(mt, h);
                if (h == h0) break;
            }
        }
        begin = end;
    }
    return true;
}

/* The faces touching the region (each once). */
static bool collect_faces(untangle_work *w, const srm_topo *mt)
{
    w->face_count = 0;
    for (uint32_t i = 0; i < w->count; i++) {
        uint32_t h0 = mt->out[w->region[i]];
        for (uint32_t h = h0; h != SRM_NONE;) {
            uint32_t f = h / 3;
            if (w->face_mark[f] != w->stamp) {
                w->face_mark[f] = w->stamp;
                if (!grow((void **)&w->faces, &w->face_capacity, w->face_count + 1, sizeof *w->faces))
                    return false;
                w->faces[w->face_count++] = f;
            }
            h = srm_topo_ccw(mt, h);
            if (h == h0) break;
        }
    }
    return true;
}

/* Whether face f is degenerate or turned over in the domain (srm_domain_triangle). */
static bool bad_in_domain(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv, uint32_t f)
{
    double area2, longest2;
    return srm_domain_triangle(a, uv, mt->tri + 3 * (size_t)f, &area2, &longest2) &&
           !(area2 > SRM_FLIP_REL_EPS * longest2);
}

/* Flipped (triangle, chart) pairs among the given faces, over the charts holding them, and the
 * faces bad in the domain. */
static uint32_t count_flips(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv,
                            const uint32_t *faces, uint32_t n)
{
    uint32_t flips = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t chart[3];
        uint8_t positive[3];
        srm_face_charts(mt, a, uv, faces[i], chart, positive);
        for (int k = 0; k < 3; k++) flips += chart[k] != SRM_NONE && !positive[k];
        flips += bad_in_domain(mt, a, uv, faces[i]);
    }
    return flips;
}

/* Free: an MVP row whose whole ring is in the region (so every neighbour has a ρ). */
static void mark_free(untangle_work *w, const srm_mvp *mvp)
{
    for (uint32_t i = 0; i < w->count; i++) {
        uint32_t v = w->region[i];
        bool ok = mvp->start[v + 1] > mvp->start[v];
        for (uint32_t j = mvp->start[v]; ok && j < mvp->start[v + 1]; j++)
            ok = w->mark[mvp->nbr[j]] == w->stamp;
        w->is_free[i] = ok;
    }
}

/* The mean-value system of the free vertices, (I − A_ff) ρ_f = A_fx ρ_x with the others held,
 * solved directly (srm_mvp_solve): the rows sum to 1 with positive weights and the region has
 * fixed vertices, so it is regular. Gauss–Seidel, used before, needs about k² sweeps for k
 * rings and stopped at 500 short of the solution on the 12-ring regions of a dense scan (the
 * dragon spent some 10 s in them). False when the system could not be solved (*nomem: for
 * want of memory). */
static bool solve(untangle_work *w, const srm_mvp *mvp, bool *nomem)
{
    uint32_t n = 0, nz = 0;
    if (!grow((void **)&w->var, &w->var_capacity, w->count, sizeof *w->var)) goto out_of_memory;
    for (uint32_t i = 0; i < w->count; i++) {
        w->var[i] = w->is_free[i] ? n++ : SRM_NONE;
        if (w->is_free[i]) nz += 1 + mvp->start[w->region[i] + 1] - mvp->start[w->region[i]];
    }
    if (!grow((void **)&w->rp, &w->rp_capacity, n + 1, sizeof *w->rp) ||
        !grow((void **)&w->ci, &w->ci_capacity, nz, sizeof *w->ci) ||
        !grow((void **)&w->val, &w->val_capacity, nz, sizeof *w->val) ||
        !grow((void **)&w->rhs, &w->rhs_capacity, 2 * n, sizeof *w->rhs))
        goto out_of_memory;
    uint32_t k = 0;
    for (uint32_t i = 0; i < w->count; i++) {
        const uint32_t row = w->var[i], v = w->region[i];
        if (row == SRM_NONE) continue;
        w->rp[row] = (int)k;
        w->ci[k] = (int)row;
        w->val[k++] = 1.0;
        w->rhs[row] = w->rhs[n + row] = 0.0;
        for (uint32_t j = mvp->start[v]; j < mvp->start[v + 1]; j++) {
            const uint32_t l = w->local[mvp->nbr[j]];
            if (w->var[l] != SRM_NONE) {
                w->ci[k] = (int)w->var[l];
                w->val[k++] = -mvp->weight[j];
            } else {
                w->rhs[row] += mvp->weight[j] * w->rho[2 * l];
                w->rhs[n + row] += mvp->weight[j] * w->rho[2 * l + 1];
            }
        }
    }
    w->rp[n] = (int)k;
    srm_status st = srm_mvp_solve((int)n, w->rp, w->ci, w->val, w->rhs);
    if (st == SRM_ERR_NOMEM) goto out_of_memory;
    if (st != SRM_OK) return false;
    for (uint32_t i = 0; i < w->count; i++)
        if (w->var[i] != SRM_NONE) {
            w->rho[2 * i] = w->rhs[w->var[i]];
            w->rho[2 * i + 1] = w->rhs[n + w->var[i]];
        }
    return true;
out_of_memory:
    *nomem = true;
    return false;
}

/* Tries to repair the flip of face f in chart b with `rings` rings; true when kept. */
static bool repair(untangle_work *w, const srm_topo *mt, const srm_mvp *mvp, const srm_atlas *a,
                   srm_uv *uv, uint32_t f, uint32_t b, uint32_t rings, bool *nomem)
{
    if (!collect_region(w, mt, a, uv, f, b, rings) || !collect_faces(w, mt) ||
        !grow((void **)&w->saved, &w->saved_capacity, w->count, sizeof *w->saved) ||
        !grow((void **)&w->rho, &w->rho_capacity, 2 * w->count, sizeof *w->rho) ||
        !grow((void **)&w->is_free, &w->free_capacity, w->count, 1)) {
        *nomem = true;
        return false;
    }
    mark_free(w, mvp);
    uint32_t nfree = 0;
    for (uint32_t i = 0; i < w->count; i++) {
        w->local[w->region[i]] = i;
        w->saved[i] = uv[w->region[i]];
        srm_chart_map(a, b, &uv[w->region[i]], w->rho + 2 * i);
        nfree += w->is_free[i];
    }
    if (!nfree) return false;
    uint32_t before = count_flips(mt, a, uv, w->faces, w->face_count);
    bool inside = solve(w, mvp, nomem);
    for (uint32_t i = 0; i < w->count && inside; i++) {
        if (!w->is_free[i]) continue;
        srm_uv s;
        inside = srm_chart_unmap(a, b, w->rho + 2 * i, &s) == SRM_CHART_INSIDE;
        srm_uv_normalize(&s);
        uv[w->region[i]] = s;
    }
    if (inside && count_flips(mt, a, uv, w->faces, w->face_count) < before) return true;
    for (uint32_t i = 0; i < w->count; i++) uv[w->region[i]] = w->saved[i];
    return false;
}

/* The first chart in which face f is flipped (*chart_flip), else its first chart when it is bad
 * in the domain, else SRM_NONE. */
static uint32_t flipped_chart(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv, uint32_t f,
                              bool *chart_flip)
{
    uint32_t chart[3];
    uint8_t positive[3];
    srm_face_charts(mt, a, uv, f, chart, positive);
    *chart_flip = true;
    for (int k = 0; k < 3; k++)
        if (chart[k] != SRM_NONE && !positive[k]) return chart[k];
    *chart_flip = false;
    if (!bad_in_domain(mt, a, uv, f)) return SRM_NONE;
    for (int k = 0; k < 3; k++)
        if (chart[k] != SRM_NONE) return chart[k];
    return SRM_NONE;
}

/* Marks the faces flipped in a chart or bad in the domain (bad[f] = 1), in parallel (each face
 * on its own: the result does not depend on the threads); returns how many, and in *flipped
 * those flipped in a chart (srm_count_chart_flips). */
static uint32_t scan(const srm_topo *mt, const srm_atlas *a, const srm_uv *uv,
                     double (*image)[3][2], uint8_t *bad, uint32_t *flipped)
{
    uint64_t flips = 0, count = 0;
    srm_vertex_chart_images(a, uv, mt->vertex_count, image);
#pragma omp parallel for schedule(static, 256) reduction(+ : flips, count)
    for (int64_t f = 0; f < (int64_t)mt->face_count; f++) {
        uint32_t chart[3];
        uint8_t positive[3];
        srm_face_charts_from(mt, a, uv, (const double(*)[3][2])image, (uint32_t)f, chart, positive);
        bool flip = false;
        for (int k = 0; k < 3; k++) flip = flip || (chart[k] != SRM_NONE && !positive[k]);
        bad[f] = flip || bad_in_domain(mt, a, uv, (uint32_t)f);
        flips += flip;
        count += bad[f];
    }
    *flipped = (uint32_t)flips;
    return (uint32_t)count;
}

/* Repairs face f if it is still flipped or bad (an earlier repair may have mended it); true
 * when a re-solve was kept. A face flipped in no chart, only bad in the domain, is re-solved
 * within SRM_UNTANGLE_DOMAIN_RINGS rings and not tried again once that failed: on bunny and horse
 * 96 % of all repairs hold with one or two rings, and the hopeless faces cost most of the time.
 * A chart flip that failed is tried again in a later sweep only once a kept repair has touched
 * it (srm_param_untangle): before, each of the dragon's ~600 hopeless flips cost 48 region
 * solves in every sweep. */
static bool repair_face(untangle_work *w, const srm_topo *mt, const srm_mvp *mvp,
                        const srm_atlas *a, srm_uv *uv, uint32_t f, bool *chart_flip, bool *nomem)
{
    uint32_t b = flipped_chart(mt, a, uv, f, chart_flip);
    if (b == SRM_NONE) return false;
    const uint32_t rings = *chart_flip ? SRM_UNTANGLE_MAX_RINGS : SRM_UNTANGLE_DOMAIN_RINGS;
    /* the flipped chart first, then the other charts of the triangle's first vertex: a long
     * sliver may be positive in one chart and not in its neighbour, and is best re-solved where
     * its neighbourhood is central */
    uint32_t charts[4] = {b, SRM_NONE, SRM_NONE, SRM_NONE};
    const srm_uv *q = &uv[mt->tri[3 * (size_t)f]];
    for (unsigned k = 0; k < 3; k++)
        if (q->bary[k] > 0.0 && a->tri[3 * (size_t)q->face + k] != b)
            charts[1 + k] = a->tri[3 * (size_t)q->face + k];
    for (uint32_t r = 1; r <= rings && !*nomem; r++)
        for (int c = 0; c < 4 && !*nomem; c++)
            if (charts[c] != SRM_NONE && repair(w, mt, mvp, a, uv, f, charts[c], r, nomem))
                return true;
    return false;
}

enum { GIVEN_UP = 1, UNCHANGED = 2 };

srm_status srm_param_untangle(const srm_topo *mt, const srm_mvp *mvp, const srm_atlas *a,
                              srm_uv *uv, srm_untangle_stats *stats, srm_error *err)
{
    srm_untangle_stats local_stats;
    srm_untangle_stats *st = stats ? stats : &local_stats;
    memset(st, 0, sizeof *st);
    untangle_work w;
    memset(&w, 0, sizeof w);
    w.mark = srm_calloc(mt->vertex_count, sizeof *w.mark);
    w.local = srm_alloc_array(mt->vertex_count, sizeof *w.local);
    w.face_mark = srm_calloc(mt->face_count, sizeof *w.face_mark);
    uint8_t *bad = srm_alloc_array(mt->face_count + 1, 1);
    /* failed: GIVEN_UP for a face only bad in the domain (not tried again), UNCHANGED for a
     * chart flip (tried again once a kept repair has moved a vertex of it) */
    uint8_t *given_up = srm_calloc(mt->face_count + 1, 1);
    double(*image)[3][2] = srm_alloc_array(mt->vertex_count + 1, sizeof *image); /* for scan */
    bool nomem = !w.mark || !w.local || !w.face_mark || !bad || !given_up || !image;
    uint32_t nbad = nomem ? 0 : scan(mt, a, uv, image, bad, &st->flips_before);
    st->flips_after = st->flips_before;
    for (uint32_t sweep = 0; nbad && !nomem && sweep < SRM_UNTANGLE_SWEEPS; sweep++) {
        uint32_t repaired = 0;
        for (uint32_t f = 0; f < mt->face_count && !nomem; f++) {
            if (!bad[f] || given_up[f]) continue;
            bool chart_flip, done = repair_face(&w, mt, mvp, a, uv, f, &chart_flip, &nomem);
            repaired += done;
            given_up[f] = done ? 0 : chart_flip ? UNCHANGED : GIVEN_UP;
            if (done) /* the faces around the re-solved vertices may now be repairable */
                for (uint32_t i = 0; i < w.face_count; i++)
                    given_up[w.faces[i]] &= (uint8_t)~UNCHANGED;
        }
        st->repaired_regions += repaired;
        st->sweeps = sweep + 1;
        if (!repaired || nomem) break;
        nbad = scan(mt, a, uv, image, bad, &st->flips_after);
    }
    srm_free(image);
    srm_free(bad);
    srm_free(given_up);
    srm_free(w.mark);
    srm_free(w.face_mark);
    srm_free(w.local);
    srm_free(w.region);
    srm_free(w.faces);
    srm_free(w.saved);
    srm_free(w.rho);
    srm_free(w.is_free);
    srm_free(w.var);
    srm_free(w.rp);
    srm_free(w.ci);
    srm_free(w.val);
    srm_free(w.rhs);
    if (nomem) st->flips_after = srm_count_chart_flips(mt, a, uv);
    return nomem ? srm_fail(err, SRM_ERR_NOMEM, "out of memory untangling the parameterization") : SRM_OK;
}
