/* Local refinement where the topology squeezes tiles (see chart.h, srm_chart_tile_refining).
 *
 * A tile must be a disk and meet each neighbour along one curve (paper §2). Around a feature
 * narrower than a few input edges (a scan's thin fin, a neck, a small tunnel) the repairs can
 * only satisfy that with tiles of one or two vertices, too few for a chart. Splitting the input
 * triangles there gives the same surface more vertices, so the tiles the topology needs hold
 * enough of them. */
#include "chart.h"

#include "core/split.h"

#include <stdio.h>
#include <string.h>

/* Faces within this many rings of a small tile's vertices are split: the repairs move the
 * neighbouring seeds too, so refining the small tiles alone is not enough. */
#define SQUEEZE_RINGS 2
/* A re-run from the last seeds gets this share of the iteration cap: those seeds were already
 * spread by Lloyd and repaired everywhere but in the refined places. On a scan whose seeds never
 * settle (the dragon: tens of seeds still moving after 200 iterations) the full cap per round
 * would cost as much as the first tiling again, for nothing. */
#define SQUEEZE_RETRY_SHARE 4

/* Marks the vertices of the tiles below the minimum. */
static void mark_small_tiles(const srm_tiling *t, uint32_t min_vertices, uint8_t *vertex_mark)
{
    for (uint32_t T = 0; T < t->tile_count; T++)
        if (t->tile_start[T + 1] - t->tile_start[T] < min_vertices)
            for (uint32_t i = t->tile_start[T]; i < t->tile_start[T + 1]; i++) vertex_mark[t->tile_vertex[i]] = 1;
}

/* Marks the faces within SQUEEZE_RINGS rings of the marked vertices. */
static void mark_faces_around(const srm_mesh *m, uint8_t *vertex_mark, uint8_t *face_mark)
{
    for (int r = 0; r < SQUEEZE_RINGS; r++) {
        for (size_t f = 0; f < m->face_count; f++)
            for (unsigned k = 0; k < 3; k++)
                if (vertex_mark[m->triangles[3 * f + k]]) face_mark[f] = 1;
        for (size_t f = 0; f < m->face_count; f++)
            if (face_mark[f])
                for (unsigned k = 0; k < 3; k++) vertex_mark[m->triangles[3 * f + k]] = 1;
    }
}

/* Splits the marked faces; replaces mesh, topo, shape and the flags of the faces that came out
 * of a halving (*halved: NULL before the first round). */
static srm_status refine(srm_mesh *mesh, srm_topo *topo, double **shape, uint8_t **halved,
                         const uint8_t *face_mark, srm_error *err)
{
    const bool follows = *shape == mesh->positions;
    srm_mesh fine;
    double *fine_shape = NULL;
    uint8_t *fine_halved = NULL;
    srm_status st = srm_split_marked_faces(topo, mesh->positions, follows ? NULL : *shape, face_mark, *halved,
                                           &fine, follows ? NULL : &fine_shape, &fine_halved, err);
    if (st != SRM_OK) return st;
    srm_topo fine_topo;
    st = srm_topo_build(&fine_topo, fine.triangles, fine.face_count, fine.vertex_count, err);
    if (st != SRM_OK) {
        srm_mesh_free(&fine);
        srm_free(fine_shape);
        srm_free(fine_halved);
        return st == SRM_ERR_NOMEM ? srm_fail(err, st, "out of memory refining squeezed tiles")
                                   : srm_fail(err, SRM_ERR_INTERNAL, /* splitting keeps a manifold one */
                                              "internal error: the locally refined mesh is not manifold");
    }
    srm_topo_free(topo);
    *topo = fine_topo;
    if (!follows) srm_free(*shape);
    srm_mesh_free(mesh);
    *mesh = fine;
    *shape = follows ? mesh->positions : fine_shape;
    srm_free(*halved);
    *halved = fine_halved;
    return SRM_OK;
}

/* Sums the counts of one round into the running totals (the rest of *round is the last round's). */
static void add_round(srm_chart_stats *total, const srm_chart_stats *round, bool first)
{
    if (first) {
        *total = *round;
        return;
    }
    const srm_chart_stats sum = *total;
    *total = *round;
    total->initial_seeds = sum.initial_seeds;
    total->iterations += sum.iterations;
    total->lloyd_moves += sum.lloyd_moves;
    total->small_tiles_removed += sum.small_tiles_removed;
    for (int c = 0; c < SRM_CHART_CONDITIONS; c++) total->seeds_added[c] += sum.seeds_added[c];
}

srm_status srm_chart_tile_refining(srm_mesh *mesh, srm_topo *topo, double **shape,
                                   const srm_chart_options *opt, srm_tiling *out,
                                   srm_chart_stats *stats, srm_error *err)
{
    memset(out, 0, sizeof *out);
    memset(stats, 0, sizeof *stats);
    srm_chart_options lenient = *opt; /* sizes are checked here, after the refinements */
    lenient.min_tile_vertices = 1;
    srm_chart_options again = lenient; /* from seeds that Lloyd already spread */
    again.max_iterations = opt->max_iterations / SQUEEZE_RETRY_SHARE > 0 ? opt->max_iterations / SQUEEZE_RETRY_SHARE : 1;
    const uint32_t original = topo->vertex_count;
    uint32_t rounds = 0, *seeds = NULL, seed_count = 0;
    uint8_t *halved = NULL; /* faces that came out of a halving: split 1-to-4 if split again */
    srm_status st;
    for (;;) {
        srm_chart_resume resume = {rounds ? original : 0, stats->initial_seeds, NULL};
        resume.crowded = srm_calloc((size_t)topo->vertex_count + 1, 1);
        if (!resume.crowded) {
            st = srm_fail(err, SRM_ERR_NOMEM, "out of memory in chartification");
            break;
        }
        srm_chart_stats round;
        st = srm_chart_tile_resumed(topo, *shape, seeds ? &again : &lenient, seeds, seed_count, &resume, out, &round,
                                    err);
        add_round(stats, &round, rounds == 0);
        srm_free(seeds);
        seeds = NULL;
        seed_count = 0;
        bool refine_more = rounds < SRM_CHART_REFINE_ROUNDS;
        if (st == SRM_OK) {
            refine_more &= stats->min_tile_size < opt->min_tile_vertices;
            if (refine_more) { /* again from these seeds (original vertices keep their indices),
                                * which already hold the tiles the topology asked for */
                mark_small_tiles(out, opt->min_tile_vertices, resume.crowded);
                seeds = out->seed;
                seed_count = out->tile_count;
                out->seed = NULL;
                srm_tiling_free(out);
            }
        } else { /* no valid tiling: refine where the tiles failed, then start afresh */
            refine_more &= st == SRM_ERR_TOPOLOGY && memchr(resume.crowded, 1, topo->vertex_count);
        }
        uint8_t *face_mark = refine_more ? srm_calloc((size_t)topo->face_count + 1, 1) : NULL;
        if (refine_more && !face_mark) st = srm_fail(err, SRM_ERR_NOMEM, "out of memory refining squeezed tiles");
        if (face_mark) {
            mark_faces_around(mesh, resume.crowded, face_mark);
            srm_error_clear(err);
            st = refine(mesh, topo, shape, &halved, face_mark, err);
        }
        srm_free(resume.crowded);
        srm_free(face_mark);
        if (!face_mark || st != SRM_OK) break;
        rounds++;
    }
    srm_free(seeds);
    srm_free(halved);
    stats->refine_rounds = rounds;
    stats->refined_vertices = topo->vertex_count - original;
    if (st == SRM_OK) st = srm_chart_check_tile_sizes(out, *shape, opt, rounds ? original : 0, stats, err);
    if (st != SRM_OK && rounds && err) {
        size_t n = strlen(err->message);
        snprintf(err->message + n, sizeof err->message - n,
                 " (after refining the input there %u times, %u vertices added)", rounds, stats->refined_vertices);
    }
    if (st != SRM_OK) srm_tiling_free(out);
    return st;
}
