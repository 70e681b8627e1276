/* srm_chartify: the public entry point of the first stage (paper §2): tiling, then the base mesh
 * dual to it, both verified. The pipeline (srm_remesh) calls the internal srm_chart_tile and
 * srm_base_build directly, because the later stages need the tiling and the curve data. */
#include "base.h"

#include <string.h>

srm_status srm_chartify(const srm_mesh *mesh, const srm_chart_options *opt_in, srm_mesh *base_out,
                        uint32_t *tile_of_vertex, srm_chart_stats *stats_out, srm_error *err)
{
    double t0 = srm_now();
    srm_chart_options opt;
    srm_chart_stats local;
    srm_chart_stats *stats = stats_out ? stats_out : &local;
    if (opt_in)
        opt = *opt_in;
    else
        srm_chart_options_default(&opt);
    memset(stats, 0, sizeof *stats);
    if (base_out) memset(base_out, 0, sizeof *base_out);
    if (!mesh || !base_out)
        return srm_fail(err, SRM_ERR_INVALID, "srm_chartify: mesh and base must not be NULL");
    srm_topo topo;
    srm_tiling tiling;
    srm_base base;
    memset(&tiling, 0, sizeof tiling);
    memset(&base, 0, sizeof base);
    srm_error sub;
    srm_error_clear(&sub);
    srm_status st =
        srm_topo_build(&topo, mesh->triangles, mesh->face_count, mesh->vertex_count, &sub);
    if (st != SRM_OK)
        return srm_fail(err, st,
                        "cannot chartify: the mesh must be manifold and consistently oriented: %s",
                        sub.message);
    st = srm_chart_tile(&topo, mesh->positions, &opt, &tiling, stats, err);
    if (st == SRM_OK) st = srm_base_build(mesh, &topo, &tiling, &base, err);
    if (st == SRM_OK) {
        stats->base_vertices = base.topo.vertex_count;
        stats->base_edges = base.topo.edge_count;
        stats->base_faces = base.topo.face_count;
        stats->base_boundary_loops = base.boundary_loop_count;
        stats->euler = base.euler;
        if (tile_of_vertex)
            memcpy(tile_of_vertex, tiling.label, mesh->vertex_count * sizeof *tile_of_vertex);
        *base_out = base.mesh;
        memset(&base.mesh, 0, sizeof base.mesh);
    }
    srm_base_free(&base);
    srm_tiling_free(&tiling);
    srm_topo_free(&topo);
    stats->seconds = srm_now() - t0;
    return st;
}

/* The tiles srm_chartify ends with from `seeds` initial seeds; 0 when it fails. */
static uint32_t tiles_from(const srm_mesh *mesh, srm_chart_options opt, uint32_t seeds,
                           srm_status *st, srm_error *err)
{
    opt.base_vertices = seeds;
    srm_mesh base;
    srm_chart_stats stats;
    *st = srm_chartify(mesh, &opt, &base, NULL, &stats, err);
    srm_mesh_free(&base);
    return *st == SRM_OK ? stats.base_vertices : 0;
}

static uint32_t count_distance(uint32_t a, uint32_t b)
{
    return a > b ? a - b : b - a;
}

srm_status srm_chartify_seeds_for(const srm_mesh *mesh, const srm_chart_options *opt_in,
                                  uint32_t target, uint32_t *seeds, uint32_t *tiles, srm_error *err)
{
    srm_chart_options opt;
    if (opt_in)
        opt = *opt_in;
    else
        srm_chart_options_default(&opt);
    if (target < 1)
        return srm_fail(err, SRM_ERR_INVALID, "the target tile count must be at least 1");
    uint32_t tried[SRM_CHART_COUNT_TRIES], best_seeds = 0, best_tiles = 0, count = target;
    for (unsigned n = 0; n < SRM_CHART_COUNT_TRIES; n++) {
        bool seen = false;
        for (unsigned k = 0; k < n; k++)
            seen = seen || tried[k] == count;
        if (seen) break;
        tried[n] = count;
        srm_status st;
        srm_error sub;
        const uint32_t got = tiles_from(mesh, opt, count, &st, n == 0 ? err : &sub);
        if (st != SRM_OK) {
            if (n == 0) return st;
            break; /* keep the best so far */
        }
        if (!best_seeds || count_distance(got, target) < count_distance(best_tiles, target))
            best_seeds = count, best_tiles = got;
        if (got == target) break;
        /* seeds - (got - target), at least 1 */
        const int64_t next = (int64_t)count - ((int64_t)got - (int64_t)target);
        count = next < 1 ? 1 : (uint32_t)next;
    }
    if (seeds) *seeds = best_seeds;
    if (tiles) *tiles = best_tiles;
    return SRM_OK;
}
