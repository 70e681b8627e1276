/* The chartification driver (paper §2): flood from the seeds, check the topology conditions and
 * the normal error, add the repair seeds, move the old seeds by Lloyd re-seeding, and repeat
 * until the labels are stable and no seed is added. The last tiling that passed every check is
 * kept, so that hitting the iteration cap (a Lloyd cycle) still gives a valid result. */
#include "chart.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *srm_chart_condition_name(srm_chart_condition c)
{
    static const char *const names[] = {"EB", "NZ", "MB", "SC", "MN", "normal"};
    return (unsigned)c < SRM_CHART_CONDITIONS ? names[c] : "unknown";
}

void srm_chart_options_default(srm_chart_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->base_vertices = 100;
    opt->seed = 1;
    opt->seeding = SRM_SEEDING_RANDOM;
    opt->normal_eps = 0.05;
    opt->max_iterations = 200;
    opt->min_tile_vertices = 4;
    opt->density = SRM_DEFAULT_DENSITY;
}

void srm_tiling_free(srm_tiling *t)
{
    if (!t) return;
    srm_free(t->label);
    srm_free(t->seed);
    srm_free(t->dist);
    srm_free(t->tile_start);
    srm_free(t->tile_vertex);
    memset(t, 0, sizeof *t);
}

/* Sets the seeds and rebuilds the per-tile vertex lists from the labels (counting sort). */
static srm_status index_tiles(srm_tiling *t, const uint32_t *seeds, uint32_t count)
{
    uint32_t *s = srm_realloc_array(t->seed, (size_t)count + 1, sizeof *s);
    if (!s) return SRM_ERR_NOMEM;
    t->seed = s;
    uint32_t *st = srm_realloc_array(t->tile_start, (size_t)count + 2, sizeof *st);
    if (!st) return SRM_ERR_NOMEM;
    t->tile_start = st;
    memcpy(t->seed, seeds, (size_t)count * sizeof *seeds);
    t->tile_count = count;
    memset(t->tile_start, 0, ((size_t)count + 2) * sizeof *t->tile_start);
    for (uint32_t v = 0; v < t->vertex_count; v++)
        if (t->label[v] != SRM_NONE) t->tile_start[t->label[v] + 2]++;
    for (uint32_t k = 0; k < count; k++) t->tile_start[k + 2] += t->tile_start[k + 1];
    for (uint32_t v = 0; v < t->vertex_count; v++)
        if (t->label[v] != SRM_NONE) t->tile_vertex[t->tile_start[t->label[v] + 1]++] = v;
    return SRM_OK;
}

typedef struct driver {
    const srm_topo *topo;
    const double *p;
    srm_edge_graph graph;
    srm_flood_heap heap;
    double *varea;
    double *corner; /* srm_topo_boundary_corner per vertex (lloyd.c, the pruning) */
    double total_area;
    uint32_t *seeds, seed_count, seed_capacity;
    uint32_t *valid_seeds, valid_count, *valid_label;
    double *valid_dist;
    uint32_t valid_iteration;
    uint8_t *is_seed;
    uint32_t prune_floor; /* small tiles are pruned only while there are more seeds than this */
    srm_tiling tiling;
    srm_chart_check check;
} driver;

static void driver_free(driver *d)
{
    srm_edge_graph_free(&d->graph);
    srm_flood_heap_free(&d->heap);
    srm_free(d->varea);
    srm_free(d->corner);
    srm_free(d->seeds);
    srm_free(d->valid_seeds);
    srm_free(d->valid_label);
    srm_free(d->valid_dist);
    srm_free(d->is_seed);
    srm_tiling_free(&d->tiling);
    srm_chart_check_free(&d->check);
}

/* Incremental flood from the tiling of the previous round (same result up to ties). */
static srm_status reflood_and_index(driver *d)
{
    srm_status st;
    if (d->tiling.tile_count == 0)
        st = srm_flood(&d->graph, d->seeds, d->seed_count, &d->heap, d->tiling.label, d->tiling.dist);
    else
        st = srm_flood_update(&d->graph, d->seeds, d->seed_count, d->tiling.seed, d->tiling.tile_count, &d->heap,
                              d->tiling.label, d->tiling.dist);
    return st == SRM_OK ? index_tiles(&d->tiling, d->seeds, d->seed_count) : st;
}

static srm_status append_new_seeds(driver *d)
{
    uint32_t need = d->seed_count + d->check.new_seed_count;
    if (need > d->seed_capacity) {
        uint32_t cap = need * 2;
        uint32_t *s = srm_realloc_array(d->seeds, cap, sizeof *s);
        if (!s) return SRM_ERR_NOMEM;
        d->seeds = s;
        d->seed_capacity = cap;
    }
    for (uint32_t i = 0; i < d->check.new_seed_count; i++) d->seeds[d->seed_count++] = d->check.new_seeds[i];
    return SRM_OK;
}

static srm_status save_valid(driver *d, uint32_t iteration)
{
    uint32_t *s = srm_realloc_array(d->valid_seeds, (size_t)d->seed_count + 1, sizeof *s);
    if (!s) return SRM_ERR_NOMEM;
    d->valid_seeds = s;
    memcpy(s, d->seeds, (size_t)d->seed_count * sizeof *s);
    /* the labels themselves: a fresh flood could break ties differently from the incremental one */
    size_t nv = d->tiling.vertex_count;
    if (!d->valid_label) d->valid_label = srm_alloc_array(nv + 1, sizeof *d->valid_label);
    if (!d->valid_dist) d->valid_dist = srm_alloc_array(nv + 1, sizeof *d->valid_dist);
    if (!d->valid_label || !d->valid_dist) return SRM_ERR_NOMEM;
    memcpy(d->valid_label, d->tiling.label, nv * sizeof *d->valid_label);
    memcpy(d->valid_dist, d->tiling.dist, nv * sizeof *d->valid_dist);
    d->valid_count = d->seed_count;
    d->valid_iteration = iteration;
    return SRM_OK;
}

static uint32_t total_failures(const srm_chart_check *k)
{
    uint32_t n = 0;
    for (int c = 0; c < SRM_CHART_CONDITIONS; c++) n += k->failures[c];
    return n;
}

/* One round: flood, trace, check; records the tiling when it passes; adds repair seeds and moves
 * the old ones. *done is set when nothing changed. */
/* Explicit initial seeds may leave a connected component without a seed. */
static uint32_t first_unlabelled(const driver *d)
{
    for (uint32_t v = 0; v < d->tiling.vertex_count; v++)
        if (d->topo->out[v] != SRM_NONE && d->tiling.label[v] == SRM_NONE) return v;
    return SRM_NONE;
}

static srm_status round_once(driver *d, const srm_chart_options *opt, uint32_t iteration,
                             srm_chart_stats *stats, bool *done, bool *stuck)
{
    srm_tile_curves curves;
    srm_status st = reflood_and_index(d);
    if (st != SRM_OK) return st;
    if (iteration == 1 && first_unlabelled(d) != SRM_NONE) return SRM_ERR_INVALID;
    st = srm_tile_curves_build(d->topo, d->p, d->tiling.label, d->tiling.tile_count, &curves);
    if (st != SRM_OK) return st;
    st = srm_chart_check_run(d->topo, &d->graph, d->p, &d->tiling, &curves, opt->normal_eps, d->total_area,
                             d->is_seed, &d->check);
    srm_tile_curves_free(&curves);
    if (st != SRM_OK) return st;
    bool valid = total_failures(&d->check) == 0;
    if (valid && (st = save_valid(d, iteration)) != SRM_OK) return st;
    uint32_t old = d->seed_count;
    for (uint32_t i = 0; i < old; i++) d->is_seed[d->seeds[i]] = 0;
    uint32_t moved = srm_chart_lloyd(d->topo, d->p, d->varea, d->corner, &d->tiling, d->seeds);
    for (uint32_t i = 0; i < old; i++) d->is_seed[d->seeds[i]] = 1;
    /* a seed moved onto a vertex chosen for a new seed keeps it; drop that new seed */
    uint32_t kept = 0;
    for (uint32_t i = 0; i < d->check.new_seed_count; i++) {
        uint32_t v = d->check.new_seeds[i];
        bool clash = false;
        for (uint32_t j = 0; j < old && !clash; j++) clash = d->seeds[j] == v;
        if (clash) continue;
        d->check.new_seeds[kept] = v;
        d->check.new_seed_reason[kept++] = d->check.new_seed_reason[i];
    }
    d->check.new_seed_count = kept;
    for (uint32_t i = 0; i < kept; i++) stats->seeds_added[d->check.new_seed_reason[i]]++;
    stats->lloyd_moves += moved;
    if ((st = append_new_seeds(d)) != SRM_OK) return st;
    *done = valid && moved == 0;
    *stuck = !valid && kept == 0 && moved == 0;
    return SRM_OK;
}

/* The surface metric scaled by the sampling density w (core/density.c): edge lengths by √w,
 * vertex areas by w, so that the Voronoi tiles grow in that metric and Lloyd centres them by
 * weighted area, and tiles of equal weighted area are smaller where the surface bends. Only
 * relative distances and areas are read from here on; the normal condition keeps the plain
 * total area. */
static srm_status weigh_by_density(driver *d, double max_ratio, srm_error *err)
{
    const uint32_t nv = d->topo->vertex_count;
    double *vw = srm_alloc_array((size_t)nv + 1, sizeof *vw);
    if (!vw) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the sampling density");
    srm_status st = srm_density_vertex_weights(d->topo, d->p, max_ratio, vw, err);
    for (uint32_t v = 0; st == SRM_OK && v < nv; v++) {
        d->varea[v] *= vw[v];
        for (uint32_t i = d->graph.start[v]; i < d->graph.start[v + 1]; i++)
            d->graph.length[i] *= sqrt(0.5 * (vw[v] + vw[d->graph.nbr[i]]));
    }
    srm_free(vw);
    return st;
}

static srm_status setup(driver *d, const srm_topo *topo, const double *p, const srm_chart_options *opt,
                        const uint32_t *initial, uint32_t initial_count, srm_error *err)
{
    const uint32_t nv = topo->vertex_count;
    d->topo = topo;
    d->p = p;
    d->tiling.vertex_count = nv;
    d->tiling.label = srm_alloc_array(nv + 1, sizeof *d->tiling.label);
    d->tiling.dist = srm_alloc_array(nv + 1, sizeof *d->tiling.dist);
    d->tiling.tile_vertex = srm_alloc_array(nv + 1, sizeof *d->tiling.tile_vertex);
    d->varea = srm_alloc_array(nv + 1, sizeof *d->varea);
    d->is_seed = srm_calloc(nv + 1, 1);
    d->corner = srm_alloc_array(nv + 1, sizeof *d->corner);
    if (!d->tiling.label || !d->tiling.dist || !d->tiling.tile_vertex || !d->varea || !d->is_seed ||
        !d->corner || srm_edge_graph_build(topo, p, &d->graph) != SRM_OK)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory setting up chartification");
    srm_chart_vertex_areas(topo, p, d->varea);
    for (uint32_t v = 0; v < nv; v++) d->corner[v] = srm_topo_boundary_corner(topo, p, v);
    for (uint32_t v = 0; v < nv; v++) d->total_area += d->varea[v];
    if (!(d->total_area > 0) || !isfinite(d->total_area))
        return srm_fail(err, SRM_ERR_INVALID, "cannot chartify: the mesh has no area (or a non-finite coordinate)");
    if (opt->density > 1.0) {
        srm_status st = weigh_by_density(d, opt->density, err);
        if (st != SRM_OK) return st;
    }
    if (initial) {
        d->seeds = srm_alloc_array((size_t)initial_count + 1, sizeof *d->seeds);
        if (!d->seeds) return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
        for (uint32_t i = 0; i < initial_count; i++) {
            uint32_t v = initial[i];
            if (v >= nv || topo->out[v] == SRM_NONE || d->is_seed[v])
                return srm_fail(err, SRM_ERR_INVALID, "initial seed %u (vertex %u) is out of range, unused or repeated", i, v);
            d->is_seed[v] = 1;
            d->seeds[d->seed_count++] = v;
        }
    } else {
        srm_status st = srm_chart_initial_seeds(topo, &d->graph, p, opt->base_vertices,
                                                opt->seeding == SRM_SEEDING_FARTHEST, opt->seed, &d->seeds,
                                                &d->seed_count, err);
        if (st != SRM_OK) return st;
    }
    d->seed_capacity = d->seed_count;
    for (uint32_t i = 0; i < d->seed_count; i++) d->is_seed[d->seeds[i]] = 1;
    return SRM_OK;
}

static srm_status check_options(const srm_chart_options *opt, srm_error *err)
{
    if (opt->base_vertices < 1) return srm_fail(err, SRM_ERR_INVALID, "the base vertex count must be at least 1");
    if (opt->max_iterations < 1) return srm_fail(err, SRM_ERR_INVALID, "the iteration cap must be at least 1");
    if (!(opt->normal_eps >= 0) || !isfinite(opt->normal_eps))
        return srm_fail(err, SRM_ERR_INVALID, "the normal error threshold must be finite and >= 0 (got %g)", opt->normal_eps);
    if (!(opt->density >= 0.0) || opt->density > 1e3)
        return srm_fail(err, SRM_ERR_INVALID, "the sampling density ratio must lie in [0, 1000] (got %g)", opt->density);
    if (opt->seeding != SRM_SEEDING_RANDOM && opt->seeding != SRM_SEEDING_FARTHEST)
        return srm_fail(err, SRM_ERR_INVALID, "unknown seeding method %d", (int)opt->seeding);
    return SRM_OK;
}

void srm_chart_seed_name(char *buf, size_t size, uint32_t seed, uint32_t original_vertices)
{
    if (original_vertices && seed >= original_vertices)
        snprintf(buf, size, "seed (a refinement midpoint)");
    else
        snprintf(buf, size, "seed vertex %u", seed);
}

srm_status srm_chart_check_tile_sizes(const srm_tiling *t, const double *positions, const srm_chart_options *opt,
                                      uint32_t original_vertices, srm_chart_stats *stats, srm_error *err)
{
    uint32_t small = SRM_NONE;
    stats->min_tile_size = UINT32_MAX;
    stats->max_tile_size = 0;
    for (uint32_t T = 0; T < t->tile_count; T++) {
        uint32_t n = t->tile_start[T + 1] - t->tile_start[T];
        if (n < stats->min_tile_size) {
            stats->min_tile_size = n;
            small = T;
        }
        if (n > stats->max_tile_size) stats->max_tile_size = n;
    }
    if (small == SRM_NONE || stats->min_tile_size >= opt->min_tile_vertices) return SRM_OK;
    uint32_t s = t->seed[small];
    const double *x = positions + 3 * (size_t)s;
    /* With few vertices per tile on average the mesh itself is too coarse, not noisy. */
    const bool coarse = (uint64_t)t->vertex_count < 4ull * opt->min_tile_vertices * t->tile_count;
    char seed[64];
    srm_chart_seed_name(seed, sizeof seed, s, original_vertices);
    return srm_fail(err, SRM_ERR_TOPOLOGY,
                    "chartification produced a tile too small for the parameterization: tile %u has %u "
                    "vertices (minimum %u), %s at (%g, %g, %g); %s", small, stats->min_tile_size,
                    opt->min_tile_vertices, seed, x[0], x[1], x[2],
                    coarse ? "the mesh is too coarse for this many tiles (its topology and shape needed "
                             "them): subdivide the input, or use fewer base vertices"
                           : "the topology repairs shrink tiles like this around topological noise (a tiny "
                             "handle or tunnel) — remove the noise there, or use fewer base vertices");
}

static srm_status finish(driver *d, const srm_chart_options *opt, bool converged, bool stuck,
                         uint32_t iterations, srm_chart_stats *stats, srm_error *err)
{
    srm_status st;
    if (converged) {
        snprintf(stats->reason, sizeof stats->reason,
                 "converged after %u iterations: labels stable and no seed added", iterations);
    } else if (d->valid_count) {
        if (stuck)
            snprintf(stats->reason, sizeof stats->reason,
                     "not converged: stopped at iteration %u with no free vertex to repair a failure; using "
                     "the last valid tiling, from iteration %u", iterations, d->valid_iteration);
        else
            snprintf(stats->reason, sizeof stats->reason,
                     "not converged: seeds still moving after %u iterations (the cap); using the last valid "
                     "tiling, from iteration %u", iterations, d->valid_iteration);
        size_t nv = d->tiling.vertex_count;
        memcpy(d->tiling.label, d->valid_label, nv * sizeof *d->tiling.label);
        memcpy(d->tiling.dist, d->valid_dist, nv * sizeof *d->tiling.dist);
        if ((st = index_tiles(&d->tiling, d->valid_seeds, d->valid_count)) != SRM_OK)
            return srm_fail(err, st, "out of memory restoring the last valid tiling");
    } else {
        return srm_fail(err, SRM_ERR_TOPOLOGY,
                        "chartification found no valid tiling in %u iterations (%u tiles at the end): %s",
                        iterations, d->tiling.tile_count,
                        d->check.first_failure[0] ? d->check.first_failure : "no repair was possible");
    }
    stats->converged = converged;
    stats->tiles = d->tiling.tile_count;
    double *nerr = srm_alloc_array((size_t)d->tiling.tile_count + 1, sizeof *nerr);
    if (!nerr || srm_chart_normal_error(d->topo, d->p, d->tiling.label, d->tiling.tile_count, d->total_area,
                                        nerr) != SRM_OK) {
        srm_free(nerr);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    }
    stats->max_normal_error = 0;
    for (uint32_t T = 0; T < d->tiling.tile_count; T++)
        if (nerr[T] > stats->max_normal_error) stats->max_normal_error = nerr[T];
    srm_free(nerr);
    return srm_chart_check_tile_sizes(&d->tiling, d->p, opt, d->check.original_vertices, stats, err);
}

/* Whether the tiling flooded from seeds[0..count) passes every check; on success d->tiling holds
 * it. The trial uses a fresh flood (not the incremental one) and leaves is_seed as it found it. */
static srm_status trial_tiling(driver *d, const srm_chart_options *opt, const uint32_t *seeds,
                               uint32_t count, bool *valid)
{
    srm_status st = srm_flood(&d->graph, seeds, count, &d->heap, d->tiling.label, d->tiling.dist);
    if (st == SRM_OK) st = index_tiles(&d->tiling, seeds, count);
    if (st != SRM_OK) return st;
    srm_tile_curves curves;
    if ((st = srm_tile_curves_build(d->topo, d->p, d->tiling.label, d->tiling.tile_count, &curves)) != SRM_OK)
        return st;
    st = srm_chart_check_run(d->topo, &d->graph, d->p, &d->tiling, &curves, opt->normal_eps, d->total_area,
                             d->is_seed, &d->check);
    srm_tile_curves_free(&curves);
    for (uint32_t i = 0; i < d->check.new_seed_count; i++) d->is_seed[d->check.new_seeds[i]] = 0;
    *valid = st == SRM_OK && total_failures(&d->check) == 0;
    return st;
}

static int compare_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* (size, seed) pairs: by size, then seed, so the order never depends on qsort's stability. */
static int compare_pair(const void *a, const void *b)
{
    const uint32_t *x = a, *y = b;
    return x[0] != y[0] ? (x[0] < y[0] ? -1 : 1) : (x[1] < y[1] ? -1 : x[1] > y[1]);
}

/* Repairs add seeds in crowded places (MN, SC next to short curves), and Lloyd cannot always
 * grow such a tile afterwards: it may end with a handful of vertices next to tiles of hundreds.
 * Its chart then has a few huge input triangles, the charts around it disagree about which
 * input triangle a base point lies in, and the blended samples fold. So, once converged, each
 * tile smaller than SRM_CHART_SMALL_TILE_FRACTION of the median tile is removed (its seed
 * dropped) when the tiling without it still passes every check; smallest first, and only while
 * there are more tiles than initial seeds (the count stays >= the requested one). */
#define SRM_CHART_SMALL_TILE_FRACTION 0.125

static srm_status prune_small_tiles(driver *d, const srm_chart_options *opt, srm_chart_stats *stats)
{
    const uint32_t nt = d->tiling.tile_count;
    uint32_t *size = srm_alloc_array((size_t)nt + 1, sizeof *size);
    uint32_t *keyed = srm_alloc_array(2 * (size_t)nt + 1, sizeof(uint32_t));
    uint32_t *trial = srm_alloc_array((size_t)d->seed_count + 1, sizeof *trial);
    srm_status st = size && keyed && trial ? SRM_OK : SRM_ERR_NOMEM;
    uint32_t small = 0;
    if (st == SRM_OK) {
        for (uint32_t T = 0; T < nt; T++) size[T] = d->tiling.tile_start[T + 1] - d->tiling.tile_start[T];
        memcpy(keyed, size, nt * sizeof *size);
        qsort(keyed, nt, sizeof *keyed, compare_u32);
        const double limit = SRM_CHART_SMALL_TILE_FRACTION * keyed[nt / 2];
        for (uint32_t T = 0; T < nt; T++) /* (size, seed vertex) pairs of the small tiles, but a
                                           * seed on a corner of the boundary stays (lloyd.c) */
            if (size[T] < limit && !(d->corner[d->tiling.seed[T]] > 0.0)) {
                keyed[2 * small] = size[T];
                keyed[2 * small + 1] = d->tiling.seed[T];
                small++;
            }
        qsort(keyed, small, 2 * sizeof *keyed, compare_pair);
    }
    /* never below the requested count: small tiles are pruned only among those repairs added */
    for (uint32_t i = 0; st == SRM_OK && i < small && d->seed_count > d->prune_floor; i++) {
        uint32_t drop = keyed[2 * i + 1], n = 0;
        for (uint32_t j = 0; j < d->seed_count; j++)
            if (d->seeds[j] != drop) trial[n++] = d->seeds[j];
        bool valid = false;
        d->is_seed[drop] = 0;
        if ((st = trial_tiling(d, opt, trial, n, &valid)) != SRM_OK) break;
        if (valid) {
            memcpy(d->seeds, trial, n * sizeof *trial);
            d->seed_count = n;
            stats->small_tiles_removed++;
        } else {
            d->is_seed[drop] = 1;
        }
    }
    /* the tiling of the final seeds (the last trial may have been a rejected one) */
    bool valid = true;
    if (st == SRM_OK && small) st = trial_tiling(d, opt, d->seeds, d->seed_count, &valid);
    if (st == SRM_OK && !valid) st = SRM_ERR_INTERNAL;
    srm_free(size);
    srm_free(keyed);
    srm_free(trial);
    return st;
}

srm_status srm_chart_tile(const srm_topo *topo, const double *positions, const srm_chart_options *opt,
                          srm_tiling *out, srm_chart_stats *stats, srm_error *err)
{
    return srm_chart_tile_seeded(topo, positions, opt, NULL, 0, out, stats, err);
}

srm_status srm_chart_tile_seeded(const srm_topo *topo, const double *positions, const srm_chart_options *opt,
                                 const uint32_t *initial, uint32_t initial_count, srm_tiling *out,
                                 srm_chart_stats *stats, srm_error *err)
{
    return srm_chart_tile_resumed(topo, positions, opt, initial, initial_count, NULL, out, stats, err);
}

/* The vertices of the tiles that failed the last check (d->tiling is that check's tiling). */
static void mark_crowded(const driver *d, uint8_t *crowded)
{
    if (!crowded) return;
    const srm_tiling *t = &d->tiling;
    for (uint32_t i = 0; i < d->check.failed_tile_count; i++) {
        const uint32_t T = d->check.failed_tile[i];
        for (uint32_t j = t->tile_start[T]; j < t->tile_start[T + 1]; j++) crowded[t->tile_vertex[j]] = 1;
    }
}

srm_status srm_chart_tile_resumed(const srm_topo *topo, const double *positions, const srm_chart_options *opt,
                                  const uint32_t *initial, uint32_t initial_count, const srm_chart_resume *resume,
                                  srm_tiling *out, srm_chart_stats *stats_out, srm_error *err)
{
    srm_chart_stats local;
    srm_chart_stats *stats = stats_out ? stats_out : &local;
    memset(stats, 0, sizeof *stats);
    memset(out, 0, sizeof *out);
    srm_status st = check_options(opt, err);
    if (st != SRM_OK) return st;
    driver d;
    memset(&d, 0, sizeof d);
    d.check.original_vertices = resume ? resume->original_vertices : 0;
    if ((st = setup(&d, topo, positions, opt, initial, initial_count, err)) != SRM_OK) goto done;
    stats->initial_seeds = d.seed_count;
    d.prune_floor = resume && resume->keep_at_least ? resume->keep_at_least : d.seed_count;
    bool converged = false, stuck = false;
    uint32_t it = 0;
    while (it < opt->max_iterations && !converged && !stuck) {
        it++;
        if ((st = round_once(&d, opt, it, stats, &converged, &stuck)) != SRM_OK) {
            if (st == SRM_ERR_INVALID)
                st = srm_fail(err, st, "vertex %u is reached by no seed: its connected component has no initial seed",
                              first_unlabelled(&d));
            else
                st = srm_fail(err, st, st == SRM_ERR_INTERNAL ? "internal error tracing the tile boundaries (iteration %u)"
                                                                : "out of memory in chartification (iteration %u)", it);
            goto done;
        }
    }
    stats->iterations = it;
    if (!d.valid_count && resume) mark_crowded(&d, resume->crowded); /* the error below, from finish or here */
    if (stuck && !d.valid_count) {
        st = srm_fail(err, SRM_ERR_TOPOLOGY,
                      "chartification is stuck at iteration %u: %s, and no free vertex is left to repair it "
                      "(the mesh is probably too coarse for that many tiles, or has topological noise there)",
                      it, d.check.first_failure);
        goto done;
    }
    if (converged && (st = prune_small_tiles(&d, opt, stats)) != SRM_OK) {
        st = srm_fail(err, st, st == SRM_ERR_NOMEM ? "out of memory removing small tiles"
                                                   : "internal error: the tiling without small tiles failed its check");
        goto done;
    }
    if ((st = finish(&d, opt, converged, stuck, it, stats, err)) != SRM_OK) goto done;
    *out = d.tiling;
    memset(&d.tiling, 0, sizeof d.tiling);
done:
    driver_free(&d);
    return st;
}
