/* The paper's §2 conditions on a vertex-labelled tiling (EB, NZ, MB, SC, MN) and the L2,1
 * normal error of Cohen-Steiner et al. (paper ref. [6]), each with its repair site.
 *
 * Why these checks make the dual a valid base mesh (definitions in chart.h): with every tile a
 * disk (NZ, and MB's single loop), the tiles, curves and corners form a cell decomposition of the
 * surface. A corner has exactly three distinct tiles around it, so a curve never joins a corner
 * to itself; SC excludes curves without a corner at either end (closed curves, and curves from
 * the surface boundary back to it) and interior tiles with two corners (which only happens on a
 * sphere cut into three tiles and would give two faces on the same three vertices); MN makes each
 * pair of adjacent tiles one dual edge, so a directed base edge lies in one face only. Then each
 * base vertex's faces (the corners along its single loop, in order) form one fan — closed for an
 * interior tile, open between its two boundary curves for a tile with one surface-boundary run
 * (MB) — so the dual is a manifold; χ(dual) = tiles − curves + corners = χ(input), and each
 * surface-boundary loop (cut by ≥ 3 boundary nodes, as 1 is impossible and 2 would break MN)
 * becomes one base boundary loop. EB is geometric: the base vertex of a tile on the surface
 * boundary must itself lie on it. basemesh.c verifies the result anyway. */
#include "chart.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void srm_chart_check_free(srm_chart_check *k)
{
    if (!k) return;
    srm_free(k->new_seeds);
    srm_free(k->new_seed_reason);
    memset(k, 0, sizeof *k);
}

srm_status srm_chart_normal_error(const srm_topo *t, const double *p, const uint32_t *label,
                                  uint32_t tiles, double total_area, double *out)
{
    /* ∫|n − n̄|² = 2(A − |Σ A_f n_f|) for unit n and the optimal n̄ = normalized Σ A_f n_f */
    double *acc = srm_calloc((size_t)tiles * 4 + 1, sizeof *acc);
    if (!acc) return SRM_ERR_NOMEM; /* not zeros: that would pass every tile silently */
    for (uint32_t f = 0; f < t->face_count; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        const double *a = p + 3 * (size_t)v[0], *b = p + 3 * (size_t)v[1],
                     *c = p + 3 * (size_t)v[2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
        double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int k = 0; k < 3; k++) {
            double *s = acc + 4 * (size_t)label[v[k]];
            s[0] += area / 3.0;
            for (int d = 0; d < 3; d++)
                s[1 + d] += n[d] / 6.0; /* (area/3) n_unit */
        }
    }
    for (uint32_t k = 0; k < tiles; k++) {
        const double *s = acc + 4 * (size_t)k;
        double len = sqrt(s[1] * s[1] + s[2] * s[2] + s[3] * s[3]);
        double e = 2.0 * (s[0] - len);
        out[k] = total_area > 0 ? fmax(e, 0.0) / total_area : 0.0;
    }
    srm_free(acc);
    return SRM_OK;
}

static srm_status add_seed(srm_chart_check *k, uint8_t *is_seed, uint32_t v,
                           srm_chart_condition why)
{
    if (k->new_seed_count == k->new_seed_capacity) {
        uint32_t cap = k->new_seed_capacity ? 2 * k->new_seed_capacity : 64;
        uint32_t *s = srm_realloc_array(k->new_seeds, cap, sizeof *s);
        if (!s) return SRM_ERR_NOMEM;
        k->new_seeds = s;
        uint8_t *r = srm_realloc_array(k->new_seed_reason, cap, 1);
        if (!r) return SRM_ERR_NOMEM;
        k->new_seed_reason = r;
        k->new_seed_capacity = cap;
    }
    k->new_seeds[k->new_seed_count] = v;
    k->new_seed_reason[k->new_seed_count] = (uint8_t)why;
    k->new_seed_count++;
    is_seed[v] = 1;
    return SRM_OK;
}

static uint32_t farthest_in_tile(const srm_tiling *t, const uint8_t *is_seed, uint32_t T);

/* A free vertex of tile T next to its seed: the seed's neighbour in T along the longest edge,
 * else the vertex of T farthest from the seed. SRM_NONE when every vertex of T is a seed. */
static uint32_t next_to_seed(const srm_edge_graph *g, const srm_tiling *t, const uint8_t *is_seed,
                             uint32_t T)
{
    uint32_t s = t->seed[T], best = SRM_NONE;
    double best_len = -1.0;
    for (uint32_t i = g->start[s]; i < g->start[s + 1]; i++) {
        uint32_t w = g->nbr[i];
        if (t->label[w] == T && !is_seed[w] && g->length[i] > best_len) {
            best_len = g->length[i];
            best = w;
        }
    }
    return best != SRM_NONE ? best : farthest_in_tile(t, is_seed, T);
}

/* The free vertex of T farthest from its seed (SRM_NONE when all are seeds). */
static uint32_t farthest_in_tile(const srm_tiling *t, const uint8_t *is_seed, uint32_t T)
{
    uint32_t best = SRM_NONE;
    double far = -1.0;
    for (uint32_t i = t->tile_start[T]; i < t->tile_start[T + 1]; i++) {
        uint32_t w = t->tile_vertex[i];
        if (!is_seed[w] && t->dist[w] > far) {
            far = t->dist[w];
            best = w;
        }
    }
    return best;
}

/* The boundary vertex of T closest to its seed (EB repair). */
static uint32_t boundary_vertex_in_tile(const srm_topo *topo, const srm_tiling *t,
                                        const uint8_t *is_seed, uint32_t T)
{
    uint32_t best = SRM_NONE;
    double bd = INFINITY;
    for (uint32_t i = t->tile_start[T]; i < t->tile_start[T + 1]; i++) {
        uint32_t w = t->tile_vertex[i];
        if (!is_seed[w] && srm_topo_is_boundary_vertex(topo, w) && t->dist[w] < bd) {
            bd = t->dist[w];
            best = w;
        }
    }
    return best;
}

/* A free vertex at the middle of curve k, the neighbour's side first. */
static uint32_t middle_of_curve(const srm_tile_curves *c, const uint8_t *is_seed, uint32_t k)
{
    uint32_t a = c->item_start[k], b = c->item_start[k + 1];
    if (a == b) return SRM_NONE;
    uint32_t m = a + (b - a) / 2;
    if (!is_seed[c->item_out[m]]) return c->item_out[m];
    if (!is_seed[c->item_in[m]]) return c->item_in[m];
    for (uint32_t i = a; i < b; i++) {
        if (!is_seed[c->item_out[i]]) return c->item_out[i];
        if (!is_seed[c->item_in[i]]) return c->item_in[i];
    }
    return SRM_NONE;
}

static void note_failed(srm_chart_check *k, uint32_t T)
{
    if (k->failed_tile_count < SRM_CHART_FAILED_TILES) k->failed_tile[k->failed_tile_count++] = T;
}

static void describe(srm_chart_check *k, const srm_tiling *t, const double *p, uint32_t T,
                     const char *what)
{
    if (k->first_failure[0]) return;
    uint32_t s = t->seed[T];
    char seed[64];
    srm_chart_seed_name(seed, sizeof seed, s, k->original_vertices);
    snprintf(k->first_failure, sizeof k->first_failure, "tile %u (%u vertices, %s at (%g, %g, %g)) %s", T,
             t->tile_start[T + 1] - t->tile_start[T], seed, p[3 * (size_t)s], p[3 * (size_t)s + 1],
             p[3 * (size_t)s + 2], what);
}

/* Tile-wise Euler characteristic of the full subcomplex: χ_T = V_T − E_T + F_T. */
static srm_status tile_euler(const srm_topo *topo, const srm_tiling *t, long *chi)
{
    for (uint32_t T = 0; T < t->tile_count; T++)
        chi[T] = (long)(t->tile_start[T + 1] - t->tile_start[T]);
    for (uint32_t e = 0; e < topo->edge_count; e++) {
        uint32_t h = topo->edge_he[e];
        uint32_t a = t->label[srm_he_src(topo, h)];
        if (a == t->label[srm_he_dst(topo, h)]) chi[a]--;
    }
    for (uint32_t f = 0; f < topo->face_count; f++) {
        const uint32_t *v = topo->tri + 3 * (size_t)f;
        uint32_t a = t->label[v[0]];
        if (a == t->label[v[1]] && a == t->label[v[2]]) chi[a]++;
    }
    return SRM_OK;
}

/* The first failing per-tile topology condition of T, or SRM_CHART_FAIL_NONE. */
static srm_chart_failure tile_failure(const srm_topo *topo, const srm_tiling *t,
                                      const srm_tile_curves *c, const uint8_t *touches_boundary,
                                      const long *chi, uint32_t T, char *what, size_t what_size)
{
    if (touches_boundary[T] && !srm_topo_is_boundary_vertex(topo, t->seed[T])) {
        snprintf(what, what_size, "touches the surface boundary but its seed is not on it (EB)");
        return SRM_CHART_FAIL_EB;
    }
    long twice_genus = 2 - chi[T] - (long)c->loops[T];
    if (twice_genus != 0) {
        snprintf(what, what_size, "has genus %g (Euler characteristic %ld, %u boundary loops) (NZ)",
                 (double)twice_genus / 2.0, chi[T], c->loops[T]);
        return SRM_CHART_FAIL_NZ;
    }
    if (c->loops[T] > 1 || c->runs[T] > 1) {
        snprintf(what, what_size,
                 "has %u boundary loops and %u surface-boundary runs, not one of each at most (MB)",
                 c->loops[T], c->runs[T]);
        return SRM_CHART_FAIL_MB;
    }
    if (c->curve_first[T] == c->curve_end[T]) {
        snprintf(what, what_size, "has no neighbour: it covers its whole connected component (SC)");
        return SRM_CHART_FAIL_SC;
    }
    uint32_t need = c->runs[T] ? 1 : 3;
    if (c->corners[T] < need) {
        snprintf(what, what_size, "has %u corners on its boundary curve, fewer than %u (SC)",
                 c->corners[T], need);
        return SRM_CHART_FAIL_SC;
    }
    return SRM_CHART_FAIL_NONE;
}

/* The repair site of a per-tile failure. */
static uint32_t repair_site(const srm_topo *topo, const srm_edge_graph *g, const srm_tiling *t,
                            const srm_tile_curves *c, const uint8_t *is_seed, uint32_t T,
                            srm_chart_failure f)
{
    switch (f) {
    case SRM_CHART_FAIL_EB:
        return boundary_vertex_in_tile(topo, t, is_seed, T);
    case SRM_CHART_FAIL_SC: {
        /* the middle of T's longest curve (a new tile there adds corners), or next to the seed
         * when T has no curve */
        uint32_t best = SRM_NONE;
        double best_length = -1.0;
        for (uint32_t k = c->curve_first[T]; k < c->curve_end[T]; k++) {
            double length = srm_tile_curve_length(c, k);
            if (length > best_length) best = k, best_length = length;
        }
        if (best != SRM_NONE) {
            uint32_t v = middle_of_curve(c, is_seed, best);
            if (v != SRM_NONE) return v;
        }
        return farthest_in_tile(t, is_seed, T);
    }
    default:
        return next_to_seed(g, t, is_seed, T);
    }
}

static int compare_pair(const void *pa, const void *pb)
{
    const uint64_t *a = pa, *b = pb;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
    return 0;
}

/* MN: pairs of tiles sharing two or more curves; one new seed at the shortest of them. */
static srm_status check_mn(const srm_tiling *t, const double *p, const srm_tile_curves *c,
                           uint8_t *is_seed, srm_chart_check *k)
{
    uint32_t n = 0;
    uint64_t *keys = srm_alloc_array((size_t)c->curve_count + 1, 2 * sizeof *keys);
    if (!keys) return SRM_ERR_NOMEM;
    for (uint32_t i = 0; i < c->curve_count; i++)
        if (c->tile[i] < c->neighbour[i]) {
            keys[2 * n] = ((uint64_t)c->tile[i] << 32) | c->neighbour[i];
            keys[2 * n + 1] = i; /* ascending curve index keeps the sort deterministic */
            n++;
        }
    qsort(keys, n, 2 * sizeof *keys, compare_pair);
    srm_status st = SRM_OK;
    for (uint32_t i = 0; i < n && st == SRM_OK;) {
        uint32_t j = i + 1, shortest = (uint32_t)keys[2 * i + 1];
        const bool repeated = j < n && keys[2 * j] == keys[2 * i]; /* lengths only for MN */
        double shortest_length = repeated ? srm_tile_curve_length(c, shortest) : 0.0;
        while (j < n && keys[2 * j] == keys[2 * i]) {
            uint32_t cj = (uint32_t)keys[2 * j + 1];
            double length = srm_tile_curve_length(c, cj);
            if (length < shortest_length) shortest = cj, shortest_length = length;
            j++;
        }
        if (j - i > 1) {
            k->failures[SRM_CHART_MN]++;
            uint32_t T = c->tile[shortest];
            char what[160];
            snprintf(what, sizeof what, "and tile %u touch along %u separate curves (MN)",
                     c->neighbour[shortest], j - i);
            describe(k, t, p, T, what);
            note_failed(k, T);
            note_failed(k, c->neighbour[shortest]);
            uint32_t v = middle_of_curve(c, is_seed, shortest);
            if (v == SRM_NONE)
                k->unrepairable++;
            else
                st = add_seed(k, is_seed, v, SRM_CHART_MN);
        }
        i = j;
    }
    srm_free(keys);
    return st;
}

/* Tiles smaller than this are exempt from the normal condition (see below): a fixed size, 8
 * times the default minimum tile, so that a split leaves two tiles of useful size. */
#define SRM_CHART_NORMAL_MIN_VERTICES 32

/* The vertices of tile T that count towards that size: not the midpoints of a local refinement
 * (tile_vertex is ascending), which would otherwise let the normal condition split the tiles
 * at a sharp apex again after every refinement meant to give them room. */
static uint32_t counted_vertices(const srm_tiling *t, uint32_t T, uint32_t original_vertices)
{
    uint32_t lo = t->tile_start[T], hi = t->tile_start[T + 1];
    if (!original_vertices) return hi - lo;
    const uint32_t first = lo;
    while (lo < hi) { /* the first entry >= original_vertices */
        uint32_t mid = lo + (hi - lo) / 2;
        if (t->tile_vertex[mid] < original_vertices) lo = mid + 1;
        else hi = mid;
    }
    return lo - first;
}

/* Records tile T's failure of condition f (what: the sentence for the message) and adds the
 * condition's repair seed. */
static srm_status record_failure(const srm_topo *topo, const srm_edge_graph *g, const double *p,
                                 const srm_tiling *t, const srm_tile_curves *c, uint8_t *failed,
                                 uint8_t *is_seed, srm_chart_check *k, uint32_t T,
                                 srm_chart_failure f, const char *what)
{
    failed[T] = 1;
    k->failures[f]++;
    describe(k, t, p, T, what);
    note_failed(k, T);
    uint32_t v = repair_site(topo, g, t, c, is_seed, T, f);
    if (v == SRM_NONE) {
        k->unrepairable++;
        return SRM_OK;
    }
    return add_seed(k, is_seed, v, (srm_chart_condition)f);
}

/* Above this interior angle (π − turn) at its seed, a boundary tile with a single corner fails:
 * its base vertex would have one base face, whose corner there follows the surface boundary's
 * two edges at the seed, so that at the finest level the face next to the base vertex gets that
 * angle — a sliver on a gently curved boundary, a zero-area face on a straight one (a flat
 * sheet), and a face folded over the outside at a notch. 135° keeps a sheet's square corners. */
#define SRM_CHART_FLAT_CORNER (0.75 * 3.14159265358979323846)

/* Boundary tiles with one corner where the boundary is not a corner (SC, geometric): one new
 * seed in the middle of the tile's longer curve gives the tile a second corner. Tiles below the
 * normal condition's 32 vertices are exempt: with 8, the repairs cascaded on a face scan
 * stretched 20 times into boundary tiles one edge apart, three of whose seeds made a base face
 * on a straight line. */
static srm_status check_flat_corners(const srm_topo *topo, const srm_edge_graph *g, const double *p,
                                     const srm_tiling *t, const srm_tile_curves *c, uint8_t *failed,
                                     uint8_t *is_seed, srm_chart_check *k)
{
    srm_status st = SRM_OK;
    for (uint32_t T = 0; T < t->tile_count && st == SRM_OK; T++) {
        if (failed[T] || c->runs[T] != 1 || c->corners[T] != 1) continue;
        if (counted_vertices(t, T, k->original_vertices) < SRM_CHART_NORMAL_MIN_VERTICES) continue;
        double angle = 3.14159265358979323846 - srm_topo_boundary_turn(topo, p, t->seed[T]);
        if (!(angle > SRM_CHART_FLAT_CORNER)) continue;
        char what[200];
        snprintf(what, sizeof what,
                 "has one corner, and the surface boundary at its seed is no corner (interior "
                 "angle %.0f degrees): its base vertex would have a single flat face (SC)",
                 angle * 180.0 / 3.14159265358979323846);
        st = record_failure(topo, g, p, t, c, failed, is_seed, k, T, SRM_CHART_FAIL_SC, what);
    }
    return st;
}

srm_status srm_chart_check_run(const srm_topo *topo, const srm_edge_graph *g, const double *p,
                               const srm_tiling *t, const srm_tile_curves *c, double normal_eps,
                               double total_area, uint8_t *is_seed, srm_chart_check *k)
{
    const uint32_t nt = t->tile_count;
    memset(k->failures, 0, sizeof k->failures);
    k->new_seed_count = 0;
    k->unrepairable = 0;
    k->failed_tile_count = 0;
    k->first_failure[0] = 0;
    k->max_normal_error = 0.0;
    long *chi = srm_alloc_array((size_t)nt + 1, sizeof *chi);
    uint8_t *touches = srm_calloc((size_t)nt + 1, 1);
    uint8_t *failed = srm_calloc((size_t)nt + 1, 1);
    double *nerr = srm_alloc_array((size_t)nt + 1, sizeof *nerr);
    srm_status st = SRM_ERR_NOMEM;
    if (!chi || !touches || !failed || !nerr) goto done;
    tile_euler(topo, t, chi);
    for (uint32_t v = 0; v < t->vertex_count; v++)
        if (t->label[v] != SRM_NONE && srm_topo_is_boundary_vertex(topo, v))
            touches[t->label[v]] = 1;
    st = SRM_OK;
    for (uint32_t T = 0; T < nt && st == SRM_OK; T++) {
        char what[200];
        srm_chart_failure f = tile_failure(topo, t, c, touches, chi, T, what, sizeof what);
        if (f != SRM_CHART_FAIL_NONE) st = record_failure(topo, g, p, t, c, failed, is_seed, k, T, f, what);
    }
    if (st == SRM_OK) st = check_mn(t, p, c, is_seed, k);
    if (st == SRM_OK) st = check_flat_corners(topo, g, p, t, c, failed, is_seed, k);
    /* with the criterion off the errors are not needed (a tenth of a round on the horse) */
    if (st == SRM_OK && normal_eps > 0)
        st = srm_chart_normal_error(topo, p, t->label, nt, total_area, nerr);
    if (st != SRM_OK || !(normal_eps > 0)) goto done;
    for (uint32_t T = 0; T < nt && st == SRM_OK; T++) {
        if (nerr[T] > k->max_normal_error) k->max_normal_error = nerr[T];
        if (failed[T] || nerr[T] < normal_eps * normal_eps) continue;
        /* a tile too small to split into two useful tiles is exempt: at a sharp crease or a
         * spike even a one-vertex tile can have a large normal error, and splitting towards it
         * only ends in a tile below the minimum size */
        if (counted_vertices(t, T, k->original_vertices) < SRM_CHART_NORMAL_MIN_VERTICES) continue;
        k->failures[SRM_CHART_NORMAL]++;
        char what[160];
        snprintf(what, sizeof what, "has normal error %g, above eps^2 = %g (normal)", nerr[T],
                 normal_eps * normal_eps);
        describe(k, t, p, T, what);
        uint32_t v = next_to_seed(g, t, is_seed, T);
        if (v == SRM_NONE)
            k->unrepairable++;
        else
            st = add_seed(k, is_seed, v, SRM_CHART_NORMAL);
    }
done:
    srm_free(chi);
    srm_free(touches);
    srm_free(failed);
    srm_free(nerr);
    return st;
}
