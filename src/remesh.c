/* srm_remesh: the whole pipeline, read as the paper's overview (§1.1): chartification (§2),
 * initial parameterization (§4.1), global optimization (§4.2–4.3), resampling (§3.4), with the
 * anisotropic extension (§5) feeding exaggerated positions to the first three. Every stage is
 * timed; every stage's scratch memory is freed here. */
#include "srmesh.h"

#include "base/base.h"
#include "chart/chart.h"
#include "core/core.h"
#include "core/split.h"
#include "core/topo.h"
#include "core/validate.h"
#include "param/param.h"
#include "sample/fit.h"
#include "sample/refine.h"
#include "sample/resample.h"
#include "sample/snap.h"
#include "sample/unfold.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* At most one base vertex per this many (used) input vertices; see stage_chartify. */
#define SRM_VERTICES_PER_BASE_VERTEX 16
/* Supported sizes of the input (bounding-box diagonal), far from double overflow/underflow. */
#define SRM_REMESH_MIN_SIZE 1e-100
#define SRM_REMESH_MAX_SIZE 1e100

void srm_options_default(srm_options *opt)
{
    memset(opt, 0, sizeof *opt);
    srm_chart_options_default(&opt->chart);
    srm_chart_params params;
    srm_chart_params_default(&params);
    opt->level = 4;
    opt->h = params.h;
    opt->delta0 = params.delta0;
    opt->delta1 = params.delta1;
    opt->passes = 1;
    opt->stretch = SRM_DEFAULT_STRETCH;
    opt->density = SRM_DEFAULT_DENSITY;
    opt->aniso = 0.0;
    opt->threads = 0;
    opt->snap = SRM_SNAP_ALL;
    opt->snap_edges = SRM_SNAP_ALL;
    opt->fit = 1;
}

void srm_result_free(srm_result *r)
{
    if (!r) return;
    srm_mesh_free(&r->mesh);
    srm_mesh_free(&r->base);
    srm_free(r->tile_of_vertex);
    srm_free(r);
}

/* Everything the stages hand to each other. */
typedef struct pipeline {
    const srm_mesh *caller;   /* the caller's mesh */
    const srm_mesh *in;       /* the caller's mesh, then `work` once it exists */
    const srm_options *opt;
    srm_mesh work;            /* the input moved and scaled to a diagonal in [0.5, 1), so results do
                               * not depend on units; refined locally where tiles were squeezed
                               * (its first caller->vertex_count vertices are the caller's) */
    double centre[3], scale;  /* input = centre + scale * work */
    srm_topo topo;            /* input half-edges */
    double *shape;            /* positions for chartification and MVP weights (exaggerated) */
    srm_tiling tiling;
    srm_base base;
    srm_atlas atlas;
    srm_mvp mvp;
    srm_uv *uv;               /* the parameterization, per input vertex */
    srm_refinement ref;
    srm_chart_images charts;
    srm_result *result;
    bool keep_long_edges;     /* the retry after a chartification of the split input failed */
} pipeline;

static void pipeline_start(pipeline *p, const srm_mesh *in, const srm_options *opt, srm_result *result)
{
    memset(p, 0, sizeof *p);
    p->in = p->caller = in;
    p->opt = opt;
    p->result = result;
}

static void pipeline_free(pipeline *p)
{
    srm_chart_images_free(&p->charts);
    srm_refine_free(&p->ref);
    srm_free(p->uv);
    srm_mvp_free(&p->mvp);
    srm_atlas_free(&p->atlas);
    srm_base_free(&p->base);
    srm_tiling_free(&p->tiling);
    if (p->shape != p->in->positions) srm_free(p->shape);
    srm_mesh_free(&p->work);
    srm_topo_free(&p->topo);
}

/* The stages' tolerances are relative to a unit-sized mesh: the input is centred on its
 * bounding box and divided by the power of two 2^e with diagonal = m 2^e, m in [0.5, 1), so that
 * the same shape in millimetres or metres gives the same result (bit for bit for a power-of-two
 * change of units) and only the final positions are mapped back. */
static srm_status normalize_input(pipeline *p, const srm_mesh_report *rep, srm_error *err)
{
    const srm_mesh *in = p->in;
    int e;
    frexp(rep->bbox_diagonal, &e);
    p->scale = ldexp(1.0, e);
    for (int k = 0; k < 3; k++) p->centre[k] = 0.5 * (rep->bbox_min[k] + rep->bbox_max[k]);
    memset(&p->work, 0, sizeof p->work);
    p->work.positions = srm_alloc_array(in->vertex_count, 3 * sizeof(double));
    if (!p->work.positions) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the normalized input");
    for (size_t i = 0; i < 3 * in->vertex_count; i++)
        p->work.positions[i] = (in->positions[i] - p->centre[i % 3]) / p->scale;
    p->work.vertex_count = in->vertex_count;
    p->work.face_count = in->face_count;
    /* a copy: chartification may refine the mesh locally (chart.h, srm_chart_tile_refining) */
    p->work.triangles = srm_alloc_array(in->face_count, 3 * sizeof(uint32_t));
    if (!p->work.triangles) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the normalized input");
    memcpy(p->work.triangles, in->triangles, 3 * sizeof(uint32_t) * in->face_count);
    p->in = &p->work;
    return SRM_OK;
}

/* The stages name positions of the scaled mesh in their messages ("seed vertex 5 at (x, y, z)"):
 * rewrite every "at (x, y, z)" into the caller's units. */
/* A point of the work mesh in the caller's units. */
static void denormalize_point(const pipeline *p, const double x[3], double out[3])
{
    for (int k = 0; k < 3; k++) out[k] = p->centre[k] + p->scale * x[k];
}

static void denormalize_message(const pipeline *p, srm_error *err)
{
    if (!err || !p->work.positions) return;
    char out[sizeof err->message];
    size_t w = 0;
    const char *s = err->message;
    while (*s && w + 1 < sizeof out) {
        double x[3];
        int used = 0;
        if (!strncmp(s, "at (", 4) && sscanf(s + 4, "%lf, %lf, %lf)%n", &x[0], &x[1], &x[2], &used) == 3 && used > 0) {
            denormalize_point(p, x, x);
            int n = snprintf(out + w, sizeof out - w, "at (%g, %g, %g)", x[0], x[1], x[2]);
            if (n < 0 || (size_t)n >= sizeof out - w) break;
            w += (size_t)n;
            s += 4 + used;
        } else {
            out[w++] = *s++;
        }
    }
    out[w] = '\0';
    memcpy(err->message, out, w + 1);
}

static void denormalize(const pipeline *p, srm_mesh *m)
{
    for (size_t v = 0; v < m->vertex_count; v++) denormalize_point(p, m->positions + 3 * v, m->positions + 3 * v);
}

static void progress(const pipeline *p, const char *stage, double fraction)
{
    if (p->opt->progress) p->opt->progress(stage, fraction, p->opt->progress_user);
}

static srm_status check_options(const srm_options *opt, srm_error *err)
{
    if (opt->level > SRM_MAX_LEVELS)
        return srm_fail(err, SRM_ERR_INVALID, "level %u is above the maximum %d", opt->level, SRM_MAX_LEVELS);
    if (!(opt->snap >= 0.0) || opt->snap > 1.0)
        return srm_fail(err, SRM_ERR_INVALID, "snapping radius %g is out of range: it must lie in [0, 1] grid steps", opt->snap);
    if (!(opt->snap_edges >= 0.0) || opt->snap_edges > 1.0)
        return srm_fail(err, SRM_ERR_INVALID, "edge snapping radius %g is out of range: it must lie in [0, 1] grid steps",
                        opt->snap_edges);
    if (!(opt->stretch >= 0.0) || opt->stretch > 1e6)
        return srm_fail(err, SRM_ERR_INVALID, "stretch weight %g is out of range: it must lie in [0, 1e6]", opt->stretch);
    if (!(opt->density >= 0.0) || opt->density > 1e3)
        return srm_fail(err, SRM_ERR_INVALID,
                        "sampling density ratio %g is out of range: it must lie in [0, 1000] (at "
                        "most 1: uniform)",
                        opt->density);
    if (!(opt->aniso >= 0.0) || opt->aniso > 100.0)
        return srm_fail(err, SRM_ERR_INVALID, "anisotropy %g is out of range: it must lie in [0, 100]", opt->aniso);
    if (opt->threads < 0)
        return srm_fail(err, SRM_ERR_INVALID, "thread count %d is negative", opt->threads);
    if (!(opt->memory_limit >= 0.0) || !isfinite(opt->memory_limit))
        return srm_fail(err, SRM_ERR_INVALID, "memory limit %g is not a number of bytes >= 0", opt->memory_limit);
    srm_chart_params params = {opt->h, opt->delta0, opt->delta1};
    return srm_chart_params_check(&params, err);
}

/* A base mesh needs at least 3 tiles per component (a triangle), each of at least
 * min_tile_vertices vertices: smaller components are refused (check_remeshable), but for a
 * closed mesh of one component (coarse_but_refinable). */
static size_t vertices_needed(const srm_chart_options *chart)
{
    return 3 * (size_t)(chart->min_tile_vertices ? chart->min_tile_vertices : 1);
}

/* A closed mesh of one component below vertices_needed (a tetrahedron, an octahedron, a cube of
 * 12 triangles) is not refused: stage_input splits it uniformly first. An open one stays refused:
 * its few boundary corners would be cut (the output's boundary runs between base vertices, and
 * a single split triangle came out with its corners an eighth of its legs short). */
static bool coarse_but_refinable(const srm_mesh_report *rep, const srm_chart_options *chart)
{
    return rep->component_count == 1 && rep->components[0].vertex_count < vertices_needed(chart) &&
           !rep->coincident_vertex_count && rep->boundary_loop_count == 0;
}

static srm_status check_remeshable(const srm_mesh_report *rep, const srm_chart_options *chart, srm_error *err)
{
    if (rep->nonfinite_vertex_count)
        return srm_fail(err, SRM_ERR_INVALID, "cannot remesh: vertex %u has a non-finite coordinate (NaN/Inf)",
                        rep->example_nonfinite_vertex);
    if (rep->face_count == 0) return srm_fail(err, SRM_ERR_TOPOLOGY, "cannot remesh: the mesh has no faces");
    if (rep->bbox_diagonal == 0)
        return srm_fail(err, SRM_ERR_TOPOLOGY, "cannot remesh: the mesh has no area (all its vertices are at one point)");
    /* areas and energies are products of coordinates: keep them far from overflow/underflow */
    if (!(rep->bbox_diagonal >= SRM_REMESH_MIN_SIZE && rep->bbox_diagonal <= SRM_REMESH_MAX_SIZE))
        return srm_fail(err, SRM_ERR_INVALID,
                        "cannot remesh: the bounding-box diagonal %g is outside [%g, %g]; rescale the mesh",
                        rep->bbox_diagonal, SRM_REMESH_MIN_SIZE, SRM_REMESH_MAX_SIZE);
    const size_t need = vertices_needed(chart);
    if (coarse_but_refinable(rep, chart)) return SRM_OK;
    for (size_t c = 0; c < rep->component_count; c++) {
        const srm_component_report *k = &rep->components[c];
        if (k->vertex_count >= need) continue;
        char what[64];
        if (rep->component_count > 1) snprintf(what, sizeof what, "connected component %zu", c);
        else snprintf(what, sizeof what, "the mesh");
        /* a triangle soup (every face with its own corners) looks like many tiny components */
        char soup[160] = "";
        if (rep->coincident_vertex_count)
            snprintf(soup, sizeof soup, "; %zu vertices repeat the exact position of another, so faces meant "
                     "to share them may be disconnected: weld them first (srmesh remesh --weld)", rep->coincident_vertex_count);
        return srm_fail(err, SRM_ERR_TOPOLOGY,
                        "cannot remesh: %s has only %zu vertices (%zu faces), too coarse for a base mesh "
                        "(at least 3 tiles of %u vertices, so %zu vertices, per connected component); "
                        "subdivide the input%s%s",
                        what, k->vertex_count, k->face_count, chart->min_tile_vertices, need,
                        rep->component_count > 1 ? " or remove that component" : "", soup);
    }
    return SRM_OK;
}

/* Replaces the (normalized) input by its split at the marked faces (srm_split_marked_faces: the
 * surface does not change, the new vertices come after the caller's) and rebuilds its topology. */
static srm_status split_input(pipeline *p, const uint8_t *marked, srm_error *err)
{
    srm_mesh finer;
    srm_status st = srm_split_marked_faces(&p->topo, p->work.positions, NULL, marked, NULL, &finer, NULL, NULL, err);
    if (st != SRM_OK) return st;
    srm_mesh_free(&p->work);
    p->work = finer;
    srm_topo_free(&p->topo);
    return srm_topo_build(&p->topo, p->work.triangles, p->work.face_count, p->work.vertex_count, err);
}

/* Splits every face of the (normalized) input 1-to-4 at its edge midpoints until it has `need`
 * vertices: a tetrahedron's 4 become 10, then 34. The new vertices come after the caller's, as
 * those of the local refinement do (chart/squeezed.c). */
static srm_status refine_coarse_input(pipeline *p, size_t need, srm_error *err)
{
    while (p->work.vertex_count < need) {
        uint8_t *all = srm_alloc_array(p->topo.face_count, 1);
        if (!all) return srm_fail(err, SRM_ERR_NOMEM, "out of memory refining the input");
        memset(all, 1, p->topo.face_count);
        srm_status st = split_input(p, all, err);
        srm_free(all);
        if (st != SRM_OK) return st;
        p->result->stats.coarse_rounds++;
    }
    return SRM_OK;
}

/* An ear, a boundary vertex with a single face, has the three corners of that face on one run
 * of the surface boundary; the initial parameterization lays a boundary run on a straight line
 * (param/init.c), so the ear's face has no area in any chart and no sample lands on it: the
 * output cuts it off (a flat sheet's corner came out one grid step short, its output face there
 * of zero area). The face across the ear's inner edge is split 1-to-4, which halves the ear
 * across that edge: the ear vertex gets two faces and the new midpoint is an interior vertex.
 * The surface does not change; the new vertices come after the caller's. An ear narrower than
 * SRM_EAR_MIN_ANGLE is a spike (a scan's sliver on a hole), its tip within about a sample
 * spacing of its base: kept, the output folded around it (one folded face at each of the
 * bunny's two, of 43° and 24°, on every seed), so it stays cut off by the chord as before. */
#define SRM_EAR_MIN_ANGLE (0.25 * 3.14159265358979323846)

static srm_status split_ears(pipeline *p, srm_error *err)
{
    const srm_topo *t = &p->topo;
    uint8_t *mark = srm_calloc((size_t)t->face_count + 1, 1);
    if (!mark) return srm_fail(err, SRM_ERR_NOMEM, "out of memory splitting the input's ears");
    uint32_t ears = 0;
    for (uint32_t v = 0; v < t->vertex_count; v++) {
        uint32_t h = t->out[v];
        if (h == SRM_NONE || t->twin[h] != SRM_NONE || srm_topo_ccw(t, h) != SRM_NONE) continue;
        uint32_t inner = t->twin[srm_he_next(h)]; /* across the edge opposite v */
        if (inner == SRM_NONE) continue;           /* a lone triangle: no face to split */
        if (!(SRM_EAR_MIN_ANGLE <= 3.14159265358979323846 - srm_topo_boundary_turn(t, p->work.positions, v)))
            continue;
        mark[srm_he_face(inner)] = 1;
        ears++;
    }
    srm_status st = ears ? split_input(p, mark, err) : SRM_OK;
    srm_free(mark);
    p->result->stats.ears_split = ears;
    return st;
}

/* A chart (the star of a base vertex) holds the input triangles whose three corners map into
 * it; a needle as long as a tile lies in none, and the output folds over it (a tube of 40 x 1
 * in strips 1.18 long folded 5 % of its faces at tiles 1.2 across; strips 0.4 long, none).
 * Every edge longer than this share of the tile size expected from the requested base count,
 * √(area / base vertices), is split at its midpoint first (the repairs only add tiles, so the
 * final ones are smaller still). Measured at level 4 over 6 seeds against no split, mean RMS /
 * mean max: spot −5 % / −30 % (12 edges split), camelhead −5 % / −12 % (55), horse −8 % / +16 %
 * (21), eight 0 % / +43 % (46; one seed's fold, +4 % without it), max-planck +2 % / −10 % (95);
 * at 0.5 the tube still folded 178 faces. */
#define SRM_LONG_EDGE_SHARE 0.35
/* Except the edges at the tip of a spike, a vertex whose face angles sum to less than
 * SRM_SPIKE_ANGLE and whose faces' far edges (the ring around it) are shorter in all than
 * SRM_SPIKE_RING tiles (a scan's outlier pulled far out of the surface): split along its
 * length, the spike becomes a cone thinner than a tile, which no disk-shaped tile covers (a
 * sphere's spike 20 radii long, 9° at its tip, its ring 0.8 around against tiles 1 across,
 * folded 58 output faces after the squeezed tiles were refined; left as 5 needles, it sits in
 * one chart and none folds). A cone as sharp but wide at its base is no spike: a CAD cone of
 * height 20 and radius 1 (18° at its tip, 2π around) kept whole while its base was split got
 * 9 % of its diagonal of max error. 45° as for the ears (split_ears). */
#define SRM_SPIKE_ANGLE (0.25 * 3.14159265358979323846)
#define SRM_SPIKE_RING 3.0
/* The passes stop when no edge is too long, or after this many (each shortens the longest edge
 * still too long by at least 13 %: srm_split_marked_edges). When that would take more than
 * SRM_LONG_EDGE_GROWTH times the input's vertices and SRM_LONG_EDGE_PER_BASE per base vertex
 * asked for, nothing is split, and the caller learns how many edges were too long
 * (stats.long_edges_kept). Split, a CAD cylinder of 130 vertices (64 sides as single quads,
 * caps as fans) takes 17K vertices for 100 base vertices, 170 per base vertex, and its max
 * error falls from 5.2 % to 0.48 % of the diagonal (a box of 12 triangles: 3.3 % to 0.48 %);
 * a band thinner than a tile in needles around it (`@cylinder:0.003`) would take over 10⁵
 * vertices and 150 s, its output still folded. */
#define SRM_LONG_EDGE_PASSES 40
#define SRM_LONG_EDGE_GROWTH 10
#define SRM_LONG_EDGE_PER_BASE 400
/* ... but never past this many vertices for the base count alone (100000 base vertices asked of
 * an icosphere of 162 vertices are lowered to 10, as before, not met by 4·10⁷ vertices) */
#define SRM_LONG_EDGE_MAX_VERTICES 200000

/* Flags in split[] the edges of (t, x) longer than `limit` and not at a vertex flagged in
 * spike[] (its first spike_count vertices: the others came from splits); returns how many. */
static uint32_t mark_long_edges(const srm_topo *t, const double *x, double limit,
                                const uint8_t *spike, uint32_t spike_count, uint8_t *split)
{
    uint32_t n = 0;
    for (uint32_t e = 0; e < t->edge_count; e++) {
        const uint32_t h = t->edge_he[e], a = t->tri[h], b = t->tri[srm_he_next(h)];
        const bool at_spike = (a < spike_count && spike[a]) || (b < spike_count && spike[b]);
        split[e] = !at_spike && srm_distance3(x + 3 * (size_t)a, x + 3 * (size_t)b) > limit;
        n += split[e];
    }
    return n;
}

/* The passes of srm_split_marked_edges from (p->work, p->topo) until no edge but those at
 * spikes is longer than `limit`, into *out and *out_topo (empty when nothing was split);
 * *split gets the edges split in all. *kept is 0, or the edges too long at the start when
 * splitting them all would take more than `cap` vertices: then nothing is split. */
static srm_status split_until_short(const pipeline *p, double limit, size_t cap, const uint8_t *spike,
                                    srm_mesh *out, srm_topo *out_topo, uint32_t *split, uint32_t *kept,
                                    srm_error *err)
{
    memset(out, 0, sizeof *out);
    memset(out_topo, 0, sizeof *out_topo);
    *split = *kept = 0;
    srm_status st = SRM_OK;
    uint32_t first = 0;
    for (int pass = 0; st == SRM_OK && pass < SRM_LONG_EDGE_PASSES; pass++) {
        const bool have = pass > 0;
        const srm_topo *t = have ? out_topo : &p->topo;
        const srm_mesh *m = have ? out : &p->work;
        uint8_t *flag = srm_alloc_array((size_t)t->edge_count + 1, 1);
        if (!flag) {
            st = srm_fail(err, SRM_ERR_NOMEM, "out of memory splitting the input's long edges");
            break;
        }
        const uint32_t count = mark_long_edges(t, m->positions, limit, spike, p->topo.vertex_count, flag);
        if (!pass) first = count;
        srm_mesh finer;
        memset(&finer, 0, sizeof finer);
        if (count) st = srm_split_marked_edges(t, m->positions, flag, &finer, err);
        srm_free(flag);
        if (st != SRM_OK || !count) break;
        if (finer.vertex_count > cap) {
            srm_mesh_free(&finer);
            *kept = first;
            break;
        }
        *split += count;
        srm_mesh_free(out);
        srm_topo_free(out_topo);
        *out = finer;
        st = srm_topo_build(out_topo, out->triangles, out->face_count, out->vertex_count, err);
    }
    if (st != SRM_OK || *kept) {
        srm_mesh_free(out);
        srm_topo_free(out_topo);
        *split = 0;
    }
    return st;
}

/* The base vertex count the first split of the long edges assumes: the count asked for. */
static uint32_t base_asked(const pipeline *p)
{
    const uint32_t asked = p->opt->final_base ? p->opt->final_base : p->opt->chart.base_vertices;
    return asked ? asked : 1;
}

/* The length of the ring around v: the sum of the edges of its faces opposite it. */
static double ring_length(const srm_topo *t, const double *x, uint32_t v)
{
    double sum = 0.0;
    const uint32_t first = t->out[v];
    for (uint32_t h = first; h != SRM_NONE;) {
        sum += srm_distance3(x + 3 * (size_t)srm_he_dst(t, h), x + 3 * (size_t)t->tri[srm_he_prev(h)]);
        h = srm_topo_ccw(t, h);
        if (h == first) break;
    }
    return sum;
}

static bool is_spike(const srm_topo *t, const double *x, uint32_t v, double tile)
{
    return t->out[v] != SRM_NONE && srm_topo_angle_sum(t, x, v) < SRM_SPIKE_ANGLE &&
           ring_length(t, x, v) < SRM_SPIKE_RING * tile;
}

/* Splits the long edges of p->work for tiles of `base` base vertices; the counts add to the
 * stats. */
static srm_status split_long_edges(pipeline *p, uint32_t base, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    const double limit = SRM_LONG_EDGE_SHARE * sqrt(srm_mesh_area(&p->work) / base);
    s->long_edge_limit = limit * p->scale;
    if (p->keep_long_edges) {
        uint8_t *flag = srm_alloc_array((size_t)p->topo.edge_count + 1, 1);
        if (!flag) return srm_fail(err, SRM_ERR_NOMEM, "out of memory splitting the input's long edges");
        s->long_edges_kept = mark_long_edges(&p->topo, p->work.positions, limit, NULL, 0, flag);
        srm_free(flag);
        return SRM_OK;
    }
    uint8_t *spike = srm_alloc_array((size_t)p->topo.vertex_count + 1, 1);
    if (!spike) return srm_fail(err, SRM_ERR_NOMEM, "out of memory splitting the input's long edges");
    for (uint32_t v = 0; v < p->topo.vertex_count; v++)
        spike[v] = is_spike(&p->topo, p->work.positions, v, limit / SRM_LONG_EDGE_SHARE);
    srm_mesh finer;
    srm_topo topo;
    size_t cap = SRM_LONG_EDGE_PER_BASE * (size_t)base;
    if (cap > SRM_LONG_EDGE_MAX_VERTICES) cap = SRM_LONG_EDGE_MAX_VERTICES;
    if (cap < SRM_LONG_EDGE_GROWTH * (size_t)p->work.vertex_count) cap = SRM_LONG_EDGE_GROWTH * (size_t)p->work.vertex_count;
    uint32_t split = 0;
    srm_status st = split_until_short(p, limit, cap, spike, &finer, &topo, &split, &s->long_edges_kept, err);
    srm_free(spike);
    if (st != SRM_OK || !split) return st;
    s->long_edges_split += split;
    srm_mesh_free(&p->work);
    srm_topo_free(&p->topo);
    p->work = finer;
    p->topo = topo;
    return SRM_OK;
}

/* The positions chartification and the MVP weights see: the input's, or exaggerated. */
static srm_status build_shape(pipeline *p, srm_error *err)
{
    if (p->opt->aniso == 0.0) {
        p->shape = p->in->positions;
        return SRM_OK;
    }
    p->shape = srm_alloc_array(p->in->vertex_count, 3 * sizeof(double));
    if (!p->shape) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the exaggerated mesh");
    return srm_exaggerate(p->in, p->opt->aniso, NULL, p->shape, NULL, err);
}

static srm_status stage_input(pipeline *p, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    srm_mesh_report rep;
    srm_status st = srm_mesh_analyze(p->in, &rep, err);
    if (st != SRM_OK) return st;
    s->input.vertices = rep.used_vertex_count;
    s->input.faces = rep.face_count;
    s->input.components = rep.component_count;
    s->input.boundary_loops = rep.boundary_loop_count;
    s->input.genus = rep.genus_defined ? rep.genus : -1;
    s->input.euler = rep.euler;
    s->input.bbox_diagonal = rep.bbox_diagonal;
    srm_error sub;
    srm_error_clear(&sub);
    st = srm_topo_build(&p->topo, p->in->triangles, p->in->face_count, p->in->vertex_count, &sub);
    if (st != SRM_OK)
        st = srm_fail(err, st, "cannot remesh: the input must be a manifold, consistently oriented "
                      "triangle mesh (srmesh info lists its defects): %s", sub.message);
    else
        st = check_remeshable(&rep, &p->opt->chart, err);
    if (st == SRM_OK) st = normalize_input(p, &rep, err);
    if (st == SRM_OK && coarse_but_refinable(&rep, &p->opt->chart))
        st = refine_coarse_input(p, vertices_needed(&p->opt->chart), err);
    if (st == SRM_OK) st = split_long_edges(p, base_asked(p), err);
    if (st == SRM_OK) st = split_ears(p, err);
    srm_mesh_report_free(&rep);
    return st == SRM_OK ? build_shape(p, err) : st;
}

/* The repairs and the normal condition may end with many more tiles than were asked for (a
 * CAD cylinder's rims: 40 seeds, 87 tiles), and then the edges split for the tiles asked for are
 * long against the tiles made: a CAD cylinder kept 33 flipped triangles and an uncovered sample.
 * Past this many times the tiles asked for (edges up to 0.35 √2 ≈ 0.5 of a tile made), the
 * edges are split again for the tiles made and the chartification is run again, from the same
 * seeds. */
#define SRM_RESPLIT_TILES 2

static srm_status resplit_for_tiles(pipeline *p, const srm_chart_options *chart, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    const bool own_shape = p->shape != p->work.positions;
    const uint32_t before = s->long_edges_split;
    srm_status st = split_long_edges(p, s->chart.tiles, err);
    if (st != SRM_OK || s->long_edges_split == before) return st;
    srm_tiling_free(&p->tiling);
    if (own_shape) srm_free(p->shape); /* else it was the replaced mesh's positions */
    p->shape = NULL;
    st = build_shape(p, err);
    if (st != SRM_OK) return st;
    s->chart_reruns++;
    /* the first run's local refinement stays in the input */
    const uint32_t rounds = s->chart.refine_rounds, refined = s->chart.refined_vertices;
    st = srm_chart_tile_refining(&p->work, &p->topo, &p->shape, chart, &p->tiling, &s->chart, err);
    s->chart.refine_rounds += rounds;
    s->chart.refined_vertices += refined;
    return st;
}

/* srm_options.final_base: the initial seed count that ends closest to it, searched on the input
 * as chartified here (split, exaggerated), into chart->base_vertices; where the search cannot
 * chartify (tiles the refining chartification handles), the count itself. */
static srm_status search_seed_count(pipeline *p, srm_chart_options *chart, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    const double t0 = srm_now();
    srm_mesh shaped = p->work; /* a view: the search reads positions and triangles only */
    shaped.positions = p->shape;
    uint32_t seeds = 0;
    srm_error sub;
    srm_error_clear(&sub);
    srm_status st = srm_chartify_seeds_for(&shaped, chart, p->opt->final_base, &seeds, NULL, &sub);
    s->seconds.final_base_search = srm_now() - t0;
    if (st == SRM_ERR_NOMEM) return srm_fail(err, st, "%s", sub.message);
    s->final_base_seeds = st == SRM_OK ? seeds : 0;
    chart->base_vertices = st == SRM_OK ? seeds : p->opt->final_base;
    return SRM_OK;
}

static srm_status stage_chartify(pipeline *p, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    double t0 = srm_now();
    progress(p, "chartify", 0.0);
    /* More seeds than one per SRM_VERTICES_PER_BASE_VERTEX input vertices leave tiles below
     * min_tile_vertices (or repairs with no free vertex): the request is lowered, and
     * stats.chart.initial_seeds tells by how much. Too few seeds for the topology need no
     * care here: the NZ/MB/SC/MN repairs add them. */
    srm_chart_options chart = p->opt->chart;
    chart.density = p->opt->density;
    if (p->opt->final_base) {
        srm_status st = search_seed_count(p, &chart, err);
        if (st != SRM_OK) return st;
    }
    /* the caller's vertices in use, and those the splits added (all in use) */
    const size_t used = s->input.vertices + (p->work.vertex_count - p->caller->vertex_count);
    const uint32_t cap = (uint32_t)(used / SRM_VERTICES_PER_BASE_VERTEX);
    if (chart.base_vertices > cap) chart.base_vertices = cap > 0 ? cap : 1;
    srm_status st = srm_chart_tile_refining(&p->work, &p->topo, &p->shape, &chart, &p->tiling, &s->chart, err);
    if (st == SRM_OK && s->chart.tiles > SRM_RESPLIT_TILES * base_asked(p)) st = resplit_for_tiles(p, &chart, err);
    if (st == SRM_OK) st = srm_base_build(p->in, &p->topo, &p->tiling, &p->base, err);
    if (st != SRM_OK) return st;
    s->base.vertices = p->base.topo.vertex_count;
    s->base.edges = p->base.topo.edge_count;
    s->base.faces = p->base.topo.face_count;
    s->chart.base_vertices = s->base.vertices;
    s->chart.base_edges = s->base.edges;
    s->chart.base_faces = s->base.faces;
    s->chart.base_boundary_loops = p->base.boundary_loop_count;
    s->chart.euler = p->base.euler;
    s->seconds.chartify = s->chart.seconds = srm_now() - t0;
    progress(p, "chartify", 1.0);
    return SRM_OK;
}

/* Peak memory of the whole process per output vertex: 195 bytes (bunny, levels 4 → 6: 58 → 194
 * MB for 48K → 763K output vertices), 410 with the fit (69 → 362 MB); rounded up. */
#define SRM_BYTES_PER_OUTPUT_VERTEX 200.0
#define SRM_BYTES_PER_OUTPUT_VERTEX_FIT 420.0

/* Vertices of the base refined `level` times: each edge gets 2^L − 1 new vertices, each face
 * the (2^L − 1)(2^L − 2)/2 inside it. */
static double output_vertex_count(const srm_topo *base, uint32_t level)
{
    const double n = ldexp(1.0, (int)level);
    return base->vertex_count + base->edge_count * (n - 1.0) + base->face_count * (n - 1.0) * (n - 2.0) / 2.0;
}

static double physical_memory(void)
{
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? (double)pages * (double)size : 0.0;
#else
    return 0.0; /* unknown: not checked */
#endif
}

/* The output of one level: its counts, its estimated peak memory, whether 32-bit indices hold it. */
typedef struct output_size {
    double vertices, faces, bytes;
    bool indexable;
} output_size;

static output_size output_size_at(const pipeline *p, uint32_t level)
{
    output_size o;
    o.vertices = output_vertex_count(&p->base.topo, level);
    o.faces = ldexp((double)p->base.topo.face_count, 2 * (int)level);
    o.bytes = o.vertices * (p->opt->fit ? SRM_BYTES_PER_OUTPUT_VERTEX_FIT : SRM_BYTES_PER_OUTPUT_VERTEX);
    o.indexable = o.vertices < (double)UINT32_MAX && o.faces < (double)UINT32_MAX;
    return o;
}

static bool output_fits(const output_size *o, double memory)
{
    return o->indexable && !(memory > 0.0 && o->bytes > memory);
}

/* Refused before the parameterization, not after minutes of it: an output whose indices do
 * not fit 32 bits, or whose estimated peak memory exceeds srm_options.memory_limit (by default
 * this machine's memory: the allocations would succeed, the pages would not). */
static srm_status check_output_size(const pipeline *p, srm_error *err)
{
    const double memory = p->opt->memory_limit > 0.0 ? p->opt->memory_limit : physical_memory();
    const uint32_t level = p->opt->level;
    const output_size o = output_size_at(p, level);
    if (output_fits(&o, memory)) return SRM_OK;
    uint32_t lower = level;
    while (lower > 0) {
        const output_size q = output_size_at(p, --lower);
        if (output_fits(&q, memory)) break;
    }
    char limit[64];
    if (o.indexable)
        snprintf(limit, sizeof limit, p->opt->memory_limit > 0.0 ? "the limit of %.3g GB" : "this machine's %.1f GB",
                 memory / 1e9);
    else
        snprintf(limit, sizeof limit, "32-bit indices can number");
    return srm_fail(err, SRM_ERR_NOMEM,
                    "level %u on %u base faces would make %.0f faces and %.0f vertices (about %.3g GB of "
                    "memory%s), more than %s; level %u fits",
                    level, p->base.topo.face_count, o.faces, o.vertices, o.bytes / 1e9, p->opt->fit ? " with the fit" : "",
                    limit, lower);
}

static srm_status stage_parameterize(pipeline *p, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    double t0 = srm_now();
    progress(p, "param_init", 0.0);
    srm_chart_params params = {p->opt->h, p->opt->delta0, p->opt->delta1};
    srm_status st = srm_atlas_build(&p->atlas, &p->base.topo, &params, err);
    if (st == SRM_OK) st = srm_mvp_build(&p->mvp, &p->topo, p->shape, err);
    if (st != SRM_OK) return st;
    p->uv = srm_alloc_array(p->in->vertex_count, sizeof *p->uv);
    if (!p->uv) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the parameterization");
    srm_param_init_stats is;
    st = srm_param_init(&p->topo, p->shape, &p->mvp, &p->tiling, &p->base, &p->atlas, p->uv, &is, err);
    if (st != SRM_OK) return st;
    s->seconds.param_init = srm_now() - t0;
    progress(p, "param_init", 1.0);

    t0 = srm_now();
    progress(p, "optimize", 0.0);
    srm_optimize_stats os;
    srm_optimize_options oo = {p->opt->passes, p->opt->threads, p->opt->stretch, p->opt->density};
    st = srm_param_optimize(&p->topo, p->shape, &p->mvp, &p->atlas, p->uv, &oo, &os, err);
    if (st != SRM_OK) return st;
    s->param.energy_initial = os.energy_initial;
    s->param.energy_final = os.energy_final;
    s->param.rejected_regions = os.rejected_regions;
    s->seconds.edge_regions = os.seconds_edge;
    s->seconds.vertex_regions = os.seconds_vertex;
    srm_untangle_stats us;
    double t1 = srm_now();
    st = srm_param_untangle(&p->topo, &p->mvp, &p->atlas, p->uv, &us, err);
    if (st != SRM_OK) return st;
    s->seconds.untangle = os.seconds_untangle + (srm_now() - t1);
    s->param.untangled_regions = os.untangled_regions + us.repaired_regions;
    srm_flip_count flips;
    srm_param_count_flips(&p->topo, &p->atlas, p->uv, NULL, &flips, NULL, NULL);
    s->param.flipped_triangles = (uint32_t)flips.flipped;
    s->param.degenerate_triangles = (uint32_t)flips.degenerate;
    s->seconds.optimize = srm_now() - t0;
    progress(p, "optimize", 1.0);
    return SRM_OK;
}

/* The least-squares fit of the output to the input (srm_options.fit), a part of resample. */
static srm_status stage_fit(pipeline *p, const uint32_t *source, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    double t0 = srm_now();
    srm_fit_stats fs;
    srm_status st = srm_fit_to_surface(p->in, &p->topo, source, &p->result->mesh, &fs, err);
    if (st != SRM_OK) return st;
    const double to_rel = s->input.bbox_diagonal > 0 ? p->scale / s->input.bbox_diagonal : 0.0;
    s->fit.moved = fs.moved;
    s->fit.limited = fs.limited;
    s->fit.rms_before_rel = fs.rms_before * to_rel;
    s->fit.offset_rms_rel = fs.offset_rms * to_rel;
    s->fit.offset_max_rel = fs.offset_max * to_rel;
    s->seconds.fit = srm_now() - t0;
    return SRM_OK;
}

static srm_status stage_resample(pipeline *p, srm_error *err)
{
    srm_remesh_stats *s = &p->result->stats;
    srm_result *r = p->result;
    double t0 = srm_now();
    progress(p, "resample", 0.0);
    srm_status st = srm_refine_build(&p->ref, &p->base.topo, p->opt->level, err);
    if (st == SRM_OK) st = srm_chart_images_build(&p->charts, &p->topo, &p->atlas, p->uv, err);
    if (st == SRM_OK)
        st = srm_mesh_init(&r->mesh, p->ref.vertex_count, srm_refine_face_count(&p->ref, p->opt->level));
    if (st != SRM_OK) return st == SRM_ERR_NOMEM ? srm_fail(err, st, "out of memory for the output mesh") : st;
    srm_refine_faces(&p->ref, p->opt->level, r->mesh.triangles);
    srm_resample_stats rs;
    uint32_t *source = srm_alloc_array(p->ref.vertex_count, sizeof *source);
    if (!source) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the output mesh");
    st = srm_resample(&p->charts, &p->atlas, p->in->positions, p->in->triangles, &p->ref,
                      r->mesh.positions, source, &rs, err);
    srm_snap_stats ss = {0};
    double t1 = srm_now();
    if (st == SRM_OK && (p->opt->snap > 0 || p->opt->snap_edges > 0))
        st = srm_snap_samples(&p->ref, p->in, &p->topo, p->uv, (uint32_t)p->caller->vertex_count, p->opt->snap,
                              p->opt->snap_edges, &r->mesh, source, &ss, err);
    s->seconds.snap = srm_now() - t1;
    srm_unfold_stats us;
    if (st == SRM_OK) st = srm_unfold(p->in, &p->topo, &r->mesh, source, p->ref.base_vertex_count, &us, err);
    if (st == SRM_OK && p->opt->fit) st = stage_fit(p, source, err);
    srm_free(source);
    if (st != SRM_OK) return st;
    s->output.folded_faces_resampled = us.folded_before;
    s->output.folded_faces = us.folded_after;
    s->output.unfolded_vertices = us.moved;
    s->output.snapped_vertices = ss.snapped;
    s->output.snapped_to_edges = ss.snapped_to_edges;
    r->level = p->opt->level;
    memcpy(r->level_vertex_count, p->ref.level_vertex_count, sizeof r->level_vertex_count);
    s->param.uncovered_samples = rs.uncovered_samples;
    s->output.level = r->level;
    s->output.vertices = (uint32_t)r->mesh.vertex_count;
    s->output.faces = (uint32_t)r->mesh.face_count;
    s->seconds.resample = srm_now() - t0;
    progress(p, "resample", 1.0);
    return SRM_OK;
}

/* Output vertices whose valence is not the regular one (6 inside, 4 on the boundary): 1-to-4
 * refinement gives every new vertex the regular valence and keeps a base vertex's, so they are
 * the irregular base vertices (test_refine and remesh_check verify it on the output itself). */
static uint32_t count_irregular(const srm_topo *base)
{
    uint32_t n = 0;
    for (uint32_t v = 0; v < base->vertex_count; v++)
        n += srm_topo_valence(base, v) != (srm_topo_is_boundary_vertex(base, v) ? 4u : 6u);
    return n;
}

static srm_status finish(pipeline *p, srm_error *err)
{
    srm_result *r = p->result;
    srm_status st = srm_mesh_copy(&r->base, &p->base.mesh);
    const size_t nv = p->caller->vertex_count; /* the caller's vertices come first in work */
    r->tile_of_vertex = srm_alloc_array(nv, sizeof *r->tile_of_vertex);
    if (st != SRM_OK || !r->tile_of_vertex) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the result");
    memcpy(r->tile_of_vertex, p->tiling.label, nv * sizeof *r->tile_of_vertex);
    denormalize(p, &r->mesh);
    for (uint32_t b = 0; b < p->tiling.tile_count; b++) { /* exactly the seeds' input positions */
        const uint32_t v = p->tiling.seed[b];
        double *x = r->base.positions + 3 * (size_t)b;
        if (v < nv) memcpy(x, p->caller->positions + 3 * (size_t)v, 3 * sizeof(double));
        else /* a midpoint of the local refinement */
            denormalize_point(p, p->work.positions + 3 * (size_t)v, x);
    }
    r->stats.output.irregular_vertices = count_irregular(&p->base.topo);
    return SRM_OK;
}

srm_status srm_remesh(const srm_mesh *in, const srm_options *opt_in, srm_result **out, srm_error *err)
{
    double t0 = srm_now();
    srm_options opt;
    if (opt_in)
        opt = *opt_in;
    else
        srm_options_default(&opt);
    if (!in || !out) return srm_fail(err, SRM_ERR_INVALID, "srm_remesh: mesh and result must not be NULL");
    *out = NULL;
    srm_status st = check_options(&opt, err);
    if (st != SRM_OK) return st;
    srm_result *result = srm_calloc(1, sizeof *result);
    if (!result) return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    pipeline p;
    pipeline_start(&p, in, &opt, result);
    int saved_threads = omp_get_max_threads();
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    st = stage_input(&p, err);
    if (st == SRM_OK) st = stage_chartify(&p, err);
    if (st == SRM_ERR_TOPOLOGY && p.result->stats.long_edges_split) {
        /* the split may put seeds on one line (midpoints of one long edge of a scan stretched
         * 20 times made a base face of three collinear seeds): chartify the input as given */
        pipeline_free(&p);
        memset(result, 0, sizeof *result);
        pipeline_start(&p, in, &opt, result);
        p.keep_long_edges = true;
        srm_error_clear(err);
        st = stage_input(&p, err);
        if (st == SRM_OK) st = stage_chartify(&p, err);
    }
    if (st == SRM_OK) st = check_output_size(&p, err);
    if (st == SRM_OK) st = stage_parameterize(&p, err);
    if (st == SRM_OK) st = stage_resample(&p, err);
    if (st == SRM_OK) st = finish(&p, err);
    if (opt.threads > 0) omp_set_num_threads(saved_threads);
    if (st != SRM_OK) denormalize_message(&p, err);
    pipeline_free(&p);
    if (st != SRM_OK) {
        srm_result_free(p.result);
        return st;
    }
    p.result->stats.seconds.total = srm_now() - t0;
    *out = p.result;
    return SRM_OK;
}

/* Face i of level l covers the leaves [i 4^d, (i+1) 4^d) of level L = l + d; following child 0
 * (1, 2) of the recursive split d times reaches the leaf holding its corner 0 (1, 2) at the same
 * position (refine.h). */
srm_status srm_result_level(const srm_result *r, uint32_t level, srm_mesh *out)
{
    memset(out, 0, sizeof *out);
    if (!r || level > r->level) return SRM_ERR_INVALID;
    const uint32_t d = r->level - level;
    const size_t block = (size_t)1 << (2 * d), faces = r->mesh.face_count / block;
    size_t offset[3] = {0, 0, 0};
    for (uint32_t k = 0; k < d; k++)
        for (size_t c = 1; c < 3; c++) offset[c] += c << (2 * k);
    srm_status st = srm_mesh_init(out, r->level_vertex_count[level], faces);
    if (st != SRM_OK) return st;
    memcpy(out->positions, r->mesh.positions, out->vertex_count * 3 * sizeof(double));
    for (size_t f = 0; f < faces; f++)
        for (size_t c = 0; c < 3; c++)
            out->triangles[3 * f + c] = r->mesh.triangles[3 * (f * block + offset[c]) + c];
    return SRM_OK;
}
