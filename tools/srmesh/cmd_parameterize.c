/* srmesh parameterize MESH --base N -o OUT.obj: chartification (paper §2) and the initial
 * parameterization (paper §4.1, DESIGN §5.4), written as the input mesh with per-vertex texture
 * coordinates from each vertex's own chart (after --passes passes of the global optimization,
 * paper §4.2-4.3) ρ_b(v) = R_b(u(v)) (as in the paper's Figs. 1(e) and
 * 6), one material group per tile, and the bijectivity counts. */
#include "cli.h"

#include "base/base.h"
#include "core/atomic.h"
#include "param/param.h"

#include <stdlib.h>
#include <string.h>

static const char *const CMD = "parameterize";

/* Texture coordinates are ρ · TEX_SCALE + 0.5: the chart of a base vertex (radius about 0.58 at
 * the tile corners) spans about 4.6 texture periods, so a checker texture shows the map. */
#define TEX_SCALE 4.0

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: srmesh parameterize MESH --base N -o OUT.obj [options]\n\n"
        "Cleans MESH (a file or a built-in '@model'), chartifies it into at least N tiles (the\n"
        "base mesh), computes the initial parameterization over the base mesh (paper 4.1) and\n"
        "optimizes it (--passes, paper 4.3; 0 keeps the initial map).\n"
        "OUT.obj is the cleaned mesh with a texture coordinate per vertex taken from the chart\n"
        "of the vertex's own tile, vt = rho * %g + (0.5, 0.5), and one group 'g tile_K' /\n"
        "'usemtl tile_K' per tile (a face goes to the tile of two or three of its vertices,\n"
        "else to its first vertex's). A checker texture on it shows every tile's chart.\n\n"
        "options:\n"
        "  --base N          initial number of tiles (required; the result may have more)\n"
        "  --h H             shape of the charts near base vertices, 0..1 (default 1)\n"
        "  --seed S          random seed of the chartification (default 1)\n"
        "  --normal-eps E    normal-error bound of a tile, 0 disables (default 0.05)\n"
        "  --passes P        global optimization passes after the initialization (default 1;\n"
        "                    0 = the initial parameterization of paper 4.1 only)\n"
        "  --stretch W       weight of the optimizer's stretch term (area and shear of the\n"
        "                    map; default %g; 0 = the paper's smoothness energy alone)\n"
        "  --density R       curved parts get up to R times the sampling density of the\n"
        "                    rest, carried by smaller tiles there and by the stretch\n"
        "                    term (default %g; 1 = uniform)\n"
        "  -o, --output FILE the OBJ to write (required)\n"
        "  --json            print the statistics as JSON\n"
        "  -q, --quiet       print nothing but errors\n"
        "  -h, --help        this help\n\n"
        "Reported: flipped_triangles / degenerate_triangles count (triangle, chart) pairs over\n"
        "all charts D_b (the triangles whose three vertices lie in the chart, as resampling\n"
        "uses them); tile_flipped_triangles / tile_degenerate_triangles count the triangles of\n"
        "each tile in its own chart (the invariant: no flip; boundary ears are degenerate).\n\n"
        "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n",
        TEX_SCALE, SRM_DEFAULT_STRETCH, SRM_DEFAULT_DENSITY);
}

typedef struct param_args {
    const char *mesh, *out;
    long base, seed, passes;
    double h, normal_eps, stretch, density;
    bool json, quiet;
} param_args;

/* Returns -1 when parsing succeeded, else the exit code. */
static int parse(int argc, char **argv, param_args *a)
{
    memset(a, 0, sizeof *a);
    a->base = -1;
    a->seed = 1;
    a->passes = 1;
    a->h = 1.0;
    a->normal_eps = 0.05;
    a->stretch = SRM_DEFAULT_STRETCH;
    a->density = SRM_DEFAULT_DENSITY;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        bool has_value = i + 1 < argc;
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
            usage(stdout);
            return EXIT_OK;
        } else if (!strcmp(s, "--json")) {
            a->json = true;
        } else if (!strcmp(s, "--quiet") || !strcmp(s, "-q")) {
            a->quiet = true;
        } else if (!strcmp(s, "--base")) {
            if (!has_value || !cli_parse_long(argv[++i], 1, 10000000, &a->base))
                return cli_usage_error(CMD, "--base needs a whole number from 1 to 10000000");
        } else if (!strcmp(s, "--seed")) {
            if (!has_value || !cli_parse_long(argv[++i], 0, 2147483647L, &a->seed))
                return cli_usage_error(CMD, "--seed needs a whole number from 0 to 2147483647");
        } else if (!strcmp(s, "--passes")) {
            if (!has_value || !cli_parse_long(argv[++i], 0, 100, &a->passes))
                return cli_usage_error(CMD, "--passes needs a whole number from 0 to 100");
        } else if (!strcmp(s, "--h")) {
            if (!has_value || !cli_parse_double(argv[++i], &a->h) || a->h < 0 || a->h > 1)
                return cli_usage_error(CMD, "--h needs a number from 0 to 1");
        } else if (!strcmp(s, "--stretch")) {
            if (!has_value || !cli_parse_double(argv[++i], &a->stretch) || !(a->stretch >= 0) ||
                a->stretch > 1e6)
                return cli_usage_error(CMD, "--stretch needs a number from 0 to 1e6");
        } else if (!strcmp(s, "--density")) {
            if (!has_value || !cli_parse_double(argv[++i], &a->density) || !(a->density >= 0) ||
                a->density > 1e3)
                return cli_usage_error(CMD, "--density needs a number from 0 to 1000");
        } else if (!strcmp(s, "--normal-eps")) {
            if (!has_value || !cli_parse_double(argv[++i], &a->normal_eps) || a->normal_eps < 0)
                return cli_usage_error(CMD, "--normal-eps needs a number >= 0");
        } else if (!strcmp(s, "-o") || !strcmp(s, "--output")) {
            if (!has_value) return cli_usage_error(CMD, "%s needs a file name", s);
            a->out = argv[++i];
        } else if (s[0] == '-' && s[1] != 0) {
            return cli_usage_error(CMD, "unknown option '%s'", s);
        } else if (!a->mesh) {
            a->mesh = s;
        } else {
            return cli_usage_error(CMD, "too many arguments ('%s')", s);
        }
    }
    if (!a->mesh) return cli_usage_error(CMD, "expected a mesh");
    if (a->base < 0) return cli_usage_error(CMD, "--base N is required");
    if (!a->out) return cli_usage_error(CMD, "-o OUT.obj is required");
    return -1;
}

typedef struct param_run {
    srm_mesh mesh;
    srm_topo topo;
    srm_tiling tiling;
    srm_base base;
    srm_atlas atlas;
    srm_mvp mvp;
    srm_uv *uv;
    srm_param_init_stats init;
    srm_optimize_stats optimize;
    srm_untangle_stats untangle;
    srm_flip_count all, tile;
    uint32_t invalid;
    double seconds_chartify, seconds_total;
} param_run;

static void run_free(param_run *r)
{
    srm_free(r->uv);
    srm_mvp_free(&r->mvp);
    srm_atlas_free(&r->atlas);
    srm_base_free(&r->base);
    srm_tiling_free(&r->tiling);
    srm_topo_free(&r->topo);
    srm_mesh_free(&r->mesh);
}

static srm_status run_stages(const param_args *a, param_run *r, srm_error *err)
{
    double t0 = srm_now();
    srm_status st = srm_load_mesh(a->mesh, &r->mesh, NULL, err);
    if (st == SRM_OK) st = srm_mesh_clean(&r->mesh, NULL, NULL, err);
    if (st == SRM_OK)
        st = srm_topo_build(&r->topo, r->mesh.triangles, r->mesh.face_count, r->mesh.vertex_count,
                            err);
    srm_chart_options opt;
    srm_chart_options_default(&opt);
    opt.base_vertices = (uint32_t)a->base;
    opt.seed = (uint64_t)a->seed;
    opt.normal_eps = a->normal_eps;
    opt.density = a->density;
    if (st == SRM_OK) st = srm_chart_tile(&r->topo, r->mesh.positions, &opt, &r->tiling, NULL, err);
    if (st == SRM_OK) st = srm_base_build(&r->mesh, &r->topo, &r->tiling, &r->base, err);
    r->seconds_chartify = srm_now() - t0;
    srm_chart_params params;
    srm_chart_params_default(&params);
    params.h = a->h;
    if (st == SRM_OK) st = srm_atlas_build(&r->atlas, &r->base.topo, &params, err);
    if (st == SRM_OK) st = srm_mvp_build(&r->mvp, &r->topo, r->mesh.positions, err);
    if (st == SRM_OK && !(r->uv = srm_alloc_array(r->mesh.vertex_count + 1, sizeof *r->uv)))
        st = srm_fail(err, SRM_ERR_NOMEM, "out of memory for the parameterization");
    if (st == SRM_OK)
        st = srm_param_init(&r->topo, r->mesh.positions, &r->mvp, &r->tiling, &r->base, &r->atlas,
                            r->uv, &r->init, err);
    srm_optimize_options oo = {(uint32_t)a->passes, 0, a->stretch, a->density};
    if (st == SRM_OK)
        st = srm_param_optimize(&r->topo, r->mesh.positions, &r->mvp, &r->atlas, r->uv, &oo,
                                &r->optimize, err);
    /* as srmesh remesh does: triangles the optimization left flipped are repaired locally */
    if (st == SRM_OK && a->passes > 0)
        st = srm_param_untangle(&r->topo, &r->mvp, &r->atlas, r->uv, &r->untangle, err);
    if (st == SRM_OK) {
        srm_param_count_flips(&r->topo, &r->atlas, r->uv, NULL, &r->all, NULL, NULL);
        srm_param_count_flips(&r->topo, &r->atlas, r->uv, r->tiling.label, &r->tile, NULL, NULL);
        r->invalid = srm_param_count_invalid(&r->topo, r->base.topo.face_count, r->uv, 1e-9, NULL);
    }
    r->seconds_total = srm_now() - t0;
    return st;
}

/* The tile of a face: the label two or three of its vertices share, else its first vertex's. */
static uint32_t face_tile(const param_run *r, uint32_t f)
{
    const uint32_t *v = r->mesh.triangles + 3 * (size_t)f;
    uint32_t a = r->tiling.label[v[0]], b = r->tiling.label[v[1]], c = r->tiling.label[v[2]];
    return (b == c && b != a) ? b : a;
}

static srm_status write_obj(const char *path, const param_run *r, srm_error *err)
{
    srm_atomic_file af;
    srm_status st = srm_atomic_begin(&af, path, err);
    if (st != SRM_OK) return st;
    FILE *f = af.fp;
    fprintf(
        f,
        "# srmesh parameterize: %u tiles; vt = chart image of the vertex's own tile * %g + 0.5\n",
        r->tiling.tile_count, TEX_SCALE);
    for (size_t v = 0; v < r->mesh.vertex_count; v++)
        fprintf(f, "v %.17g %.17g %.17g\n", r->mesh.positions[3 * v], r->mesh.positions[3 * v + 1],
                r->mesh.positions[3 * v + 2]);
    for (size_t v = 0; v < r->mesh.vertex_count; v++) {
        double q[2] = {0.0, 0.0};
        if (r->uv[v].face != SRM_NONE) srm_chart_map(&r->atlas, r->tiling.label[v], r->uv + v, q);
        fprintf(f, "vt %.17g %.17g\n", q[0] * TEX_SCALE + 0.5, q[1] * TEX_SCALE + 0.5);
    }
    uint32_t nt = r->tiling.tile_count, nf = (uint32_t)r->mesh.face_count;
    uint32_t *start = srm_calloc((size_t)nt + 2, sizeof *start);
    uint32_t *order = srm_alloc_array((size_t)nf + 1, sizeof *order);
    if (!start || !order) {
        srm_free(start);
        srm_free(order);
        srm_atomic_abort(&af);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory writing '%s'", path);
    }
    for (uint32_t t = 0; t < nf; t++)
        start[face_tile(r, t) + 2]++;
    for (uint32_t b = 0; b < nt; b++)
        start[b + 2] += start[b + 1];
    for (uint32_t t = 0; t < nf; t++)
        order[start[face_tile(r, t) + 1]++] = t;
    for (uint32_t b = 0; b < nt; b++) {
        if (start[b] == start[b + 1]) continue;
        fprintf(f, "g tile_%u\nusemtl tile_%u\n", b, b);
        for (uint32_t i = start[b]; i < start[b + 1]; i++) {
            const uint32_t *v = r->mesh.triangles + 3 * (size_t)order[i];
            fprintf(f, "f %u/%u %u/%u %u/%u\n", v[0] + 1, v[0] + 1, v[1] + 1, v[1] + 1, v[2] + 1,
                    v[2] + 1);
        }
    }
    srm_free(start);
    srm_free(order);
    return srm_atomic_commit(&af, err);
}

static void print_json(const param_args *a, const param_run *r)
{
    const srm_param_init_stats *s = &r->init;
    printf("{\n  \"mesh\": ");
    cli_json_string(stdout, a->mesh);
    printf(",\n  \"output\": ");
    cli_json_string(stdout, a->out);
    printf(
        ",\n  \"vertices\": %zu,\n  \"faces\": %zu,\n  \"tiles\": %u,\n  \"base_vertices\": %u,\n"
        "  \"base_edges\": %u,\n  \"base_faces\": %u,\n",
        r->mesh.vertex_count, r->mesh.face_count, r->tiling.tile_count, r->base.topo.vertex_count,
        r->base.topo.edge_count, r->base.topo.face_count);
    printf("  \"free_vertices\": %u,\n  \"curve_vertices\": %u,\n  \"run_vertices\": %u,\n"
           "  \"unmatched_vertices\": %u,\n  \"reordered_tiles\": %u,\n  \"fallback_tiles\": %u,\n"
           "  \"relaxed_tiles\": %u,\n  \"circle_tiles\": %u,\n  \"tangled_tiles\": %u,\n"
           "  \"boundary_ears\": %u,\n  \"outside_values\": %u,\n  \"invalid_vertices\": %u,\n"
           "  \"largest_system\": %u,\n",
           s->free_vertices, s->curve_vertices, s->run_vertices, s->unmatched_vertices,
           s->reordered_tiles, s->fallback_tiles, s->relaxed_tiles, s->circle_tiles,
           s->tangled_tiles, s->boundary_ears, s->outside_values, r->invalid, s->largest_system);
    printf("  \"chart_triangles\": %llu,\n  \"flipped_triangles\": %llu,\n"
           "  \"degenerate_triangles\": %llu,\n  \"tile_triangles\": %llu,\n"
           "  \"tile_flipped_triangles\": %llu,\n  \"tile_degenerate_triangles\": %llu,\n",
           (unsigned long long)r->all.triangles, (unsigned long long)r->all.flipped,
           (unsigned long long)r->all.degenerate, (unsigned long long)r->tile.triangles,
           (unsigned long long)r->tile.flipped, (unsigned long long)r->tile.degenerate);
    printf(
        "  \"passes\": %ld,\n  \"stretch\": %g,\n  \"density\": %g,\n  \"energy_initial\": %.9g,\n"
        "  \"energy_final\": %.9g,\n  \"rejected_regions\": %u,\n  \"untangled_regions\": %u,\n",
        a->passes, a->stretch, a->density, r->optimize.energy_initial, r->optimize.energy_final,
        r->optimize.rejected_regions, r->optimize.untangled_regions + r->untangle.repaired_regions);
    printf("  \"seconds_chartify\": %.6f,\n  \"seconds_init\": %.6f,\n  \"seconds_optimize\": %.6f,\n"
           "  \"seconds\": %.6f\n}\n",
           r->seconds_chartify, s->seconds, r->optimize.seconds_edge + r->optimize.seconds_vertex,
           r->seconds_total);
}

static void print_text(const param_args *a, const param_run *r)
{
    const srm_param_init_stats *s = &r->init;
    printf("%s: %zu vertices, %zu faces -> %u tiles (base: %u vertices, %u edges, %u faces)\n",
           a->mesh, r->mesh.vertex_count, r->mesh.face_count, r->tiling.tile_count,
           r->base.topo.vertex_count, r->base.topo.edge_count, r->base.topo.face_count);
    printf("initial parameterization: %u free, %u tile-boundary, %u surface-boundary vertices; "
           "%u tiles reordered, %u relaxed (%u on the circle), %u tangled, %u boundary ears\n",
           s->free_vertices, s->curve_vertices, s->run_vertices, s->reordered_tiles,
           s->relaxed_tiles, s->circle_tiles, s->tangled_tiles, s->boundary_ears);
    printf("optimization: %ld passes, energy %.6g -> %.6g, %u regions rejected\n", a->passes,
           r->optimize.energy_initial, r->optimize.energy_final, r->optimize.rejected_regions);
    printf("in their tile's chart: %llu flipped, %llu degenerate of %llu triangles\n",
           (unsigned long long)r->tile.flipped, (unsigned long long)r->tile.degenerate,
           (unsigned long long)r->tile.triangles);
    printf("in all charts: %llu flipped, %llu degenerate of %llu (triangle, chart) pairs\n",
           (unsigned long long)r->all.flipped, (unsigned long long)r->all.degenerate,
           (unsigned long long)r->all.triangles);
    printf("time: chartify %.3f s, init %.3f s, total %.3f s; wrote %s\n", r->seconds_chartify,
           s->seconds, r->seconds_total, a->out);
}

int cmd_parameterize(int argc, char **argv)
{
    param_args a;
    int code = parse(argc, argv, &a);
    if (code >= 0) return code;
    param_run r;
    memset(&r, 0, sizeof r);
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_status st = run_stages(&a, &r, &err);
    if (st == SRM_OK) st = write_obj(a.out, &r, &err);
    if (st != SRM_OK) {
        cli_report_file(CMD, a.mesh, st, &err);
        run_free(&r);
        return EXIT_FAILURE_INPUT;
    }
    if (a.json)
        print_json(&a, &r);
    else if (!a.quiet)
        print_text(&a, &r);
    run_free(&r);
    return EXIT_OK;
}
