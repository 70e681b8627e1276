/* srmesh chartify MESH --base N -o BASE [--tiles TILES.ply] [--json]: the first stage of the
 * remesher (paper §2): Voronoi tiles with the topology repairs and Lloyd re-seeding, then the
 * base mesh dual to them. Optionally writes the input with one colour per tile. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const CMD = "chartify";

static void usage(FILE *f)
{
    srm_chart_options d;
    srm_chart_options_default(&d);
    fprintf(
        f,
        "usage: srmesh chartify MESH [--base N | --final-base N] [--seed S] [--normal-eps E]\n"
        "                       [--density R] [--max-iter K] [--min-tile K] [--farthest] -o BASE\n"
        "                       [--tiles TILES.ply] [--json]\n\n"
        "Splits MESH into Voronoi tiles by flooding from N seeds, repairs the tiles until their "
        "dual\n"
        "is a valid base mesh (conditions EB, NZ, MB, SC, MN and the L2,1 normal error, paper "
        "§2),\n"
        "moves the seeds to their tile centroids (Lloyd) until nothing changes, and writes the "
        "base\n"
        "mesh: a vertex per tile at its seed, a face per tile corner. The mesh is cleaned first\n"
        "(unreferenced vertices dropped, a closed mesh wound inward flipped outward).\n\n"
        "options:\n"
        "  --base N          initial number of seeds; the final count can be larger (default %u)\n"
        "  --final-base N    end with about N tiles instead: the normal condition is off\n"
        "                    (unless --normal-eps is given) and the initial count searched\n"
        "  --seed S          random seed (default %llu)\n"
        "  --normal-eps E    normal-error threshold on the unit-area mesh, 0 = off (default %g:\n"
        "                    a tile of area fraction a on a sphere has error 2a^2, so a round\n"
        "                    surface of 28 tiles passes; tiles on protrusions are split)\n"
        "  --density R       tiles grow in the surface metric scaled by the sampling density\n"
        "                    of 'srmesh remesh --density R', so they are smaller where the\n"
        "                    surface bends (default %g, as remesh; 1 = uniform, the paper's)\n"
        "  --max-iter K      flood/check/re-seed rounds before stopping (default %u)\n"
        "  --min-tile K      smaller tiles are an error (default %u)\n"
        "  --farthest        farthest-point initial seeds instead of random ones\n"
        "  -o BASE           base mesh output (OBJ, OFF, PLY, STL by extension)\n"
        "  --tiles FILE.ply  also write the input with a colour per tile (PLY red/green/blue)\n"
        "  --json            print the result as one JSON object\n"
        "  -q, --quiet       no summary on stderr\n"
        "  -h, --help        this help\n\n"
        "Exit codes: 0 success, 1 bad input or no valid tiling, 2 bad usage.\n",
        d.base_vertices, (unsigned long long)d.seed, d.normal_eps, d.density, d.max_iterations,
        d.min_tile_vertices);
}

typedef struct args {
    const char *mesh, *out, *tiles;
    bool json, quiet, base_given, normal_eps_given;
    uint32_t final_base; /* --final-base, 0 = off */
    srm_chart_options opt;
} args;

static int parse_value(const char *a, const char *val, args *r)
{
    long v;
    double x;
    if (!strcmp(a, "--normal-eps")) {
        if (!cli_parse_double(val, &x) || x < 0)
            return cli_usage_error(CMD, "%s: '%s' is not a number >= 0", a, val);
        r->opt.normal_eps = x;
        r->normal_eps_given = true;
        return 0;
    }
    if (!strcmp(a, "--density")) {
        if (!cli_parse_double(val, &x) || !(x >= 0) || x > 1e3)
            return cli_usage_error(CMD, "%s: '%s' is not a number from 0 to 1000", a, val);
        r->opt.density = x;
        return 0;
    }
    long min = !strcmp(a, "--seed") || !strcmp(a, "--min-tile") ? 0 : 1;
    long max = !strcmp(a, "--seed") ? 0x7fffffffffffffffL : 100000000L;
    if (!cli_parse_long(val, min, max, &v))
        return cli_usage_error(CMD, "%s: '%s' is not an integer in [%ld, %ld]", a, val, min, max);
    if (!strcmp(a, "--base"))
        r->opt.base_vertices = (uint32_t)v, r->base_given = true;
    else if (!strcmp(a, "--final-base"))
        r->final_base = (uint32_t)v;
    else if (!strcmp(a, "--seed"))
        r->opt.seed = (uint64_t)v;
    else if (!strcmp(a, "--max-iter"))
        r->opt.max_iterations = (uint32_t)v;
    else
        r->opt.min_tile_vertices = (uint32_t)v;
    return 0;
}

static int parse_args(int argc, char **argv, args *r)
{
    static const char *const valued[] = {"--base",     "--seed",     "--normal-eps",
                                         "--max-iter", "--min-tile", "--final-base", "--density"};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool is_valued = false;
        for (size_t k = 0; k < sizeof valued / sizeof *valued; k++)
            is_valued |= !strcmp(a, valued[k]);
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        } else if (!strcmp(a, "--json")) {
            r->json = true;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            r->quiet = true;
        } else if (!strcmp(a, "--farthest")) {
            r->opt.seeding = SRM_SEEDING_FARTHEST;
        } else if (is_valued || !strcmp(a, "-o") || !strcmp(a, "--tiles")) {
            if (i + 1 >= argc) return cli_usage_error(CMD, "%s needs a value", a);
            const char *val = argv[++i];
            if (!strcmp(a, "-o"))
                r->out = val;
            else if (!strcmp(a, "--tiles"))
                r->tiles = val;
            else if (parse_value(a, val, r))
                return EXIT_USAGE;
        } else if (a[0] == '-' && a[1] != 0) {
            return cli_usage_error(CMD, "unknown option '%s'", a);
        } else if (!r->mesh) {
            r->mesh = a;
        } else {
            return cli_usage_error(CMD, "too many arguments ('%s')", a);
        }
    }
    if (!r->mesh) return cli_usage_error(CMD, "expected a mesh");
    if (!r->out) return cli_usage_error(CMD, "expected an output base mesh (-o BASE)");
    if (r->final_base && r->base_given)
        return cli_usage_error(CMD, "--final-base and --base exclude each other");
    if (r->final_base && !r->normal_eps_given) r->opt.normal_eps = 0.0;
    return 0;
}

static void print_json(const args *a, const srm_clean_report *cr, const srm_mesh *mesh,
                       const srm_chart_stats *s)
{
    printf("{\n  \"mesh\": ");
    cli_json_string(stdout, a->mesh);
    printf(",\n  \"vertices\": %zu,\n  \"faces\": %zu,\n", mesh->vertex_count, mesh->face_count);
    printf("  \"removed_unreferenced_vertices\": %zu,\n  \"flipped\": %s,\n",
           cr->removed_unreferenced_vertices, cr->flipped ? "true" : "false");
    printf("  \"base_requested\": %u,\n  \"seed\": %llu,\n  \"normal_eps\": %.17g,\n  \"density\": %.17g,\n",
           a->opt.base_vertices, (unsigned long long)a->opt.seed, a->opt.normal_eps, a->opt.density);
    printf("  \"base_vertices\": %u,\n  \"base_edges\": %u,\n  \"base_faces\": %u,\n",
           s->base_vertices, s->base_edges, s->base_faces);
    printf("  \"base_boundary_loops\": %u,\n  \"euler\": %ld,\n", s->base_boundary_loops, s->euler);
    printf("  \"initial_seeds\": %u,\n  \"iterations\": %u,\n  \"seeds_added\": {",
           s->initial_seeds, s->iterations);
    for (int c = 0; c < SRM_CHART_CONDITIONS; c++)
        printf("%s\"%s\": %u", c ? ", " : "", srm_chart_condition_name((srm_chart_condition)c),
               s->seeds_added[c]);
    printf("},\n  \"lloyd_moves\": %u,\n  \"converged\": %s,\n  \"reason\": ", s->lloyd_moves,
           s->converged ? "true" : "false");
    cli_json_string(stdout, s->reason);
    printf(",\n  \"smallest_tile_vertices\": %u,\n  \"largest_tile_vertices\": %u,\n",
           s->min_tile_size, s->max_tile_size);
    printf("  \"max_normal_error\": %.17g,\n  \"seconds\": %.6f\n}\n", s->max_normal_error,
           s->seconds);
}

int cmd_chartify(int argc, char **argv)
{
    args a;
    memset(&a, 0, sizeof a);
    srm_chart_options_default(&a.opt);
    int rc = parse_args(argc, argv, &a);
    if (rc < 0) return EXIT_OK;
    if (rc > 0) return rc;
    srm_mesh mesh, base;
    memset(&mesh, 0, sizeof mesh);
    memset(&base, 0, sizeof base);
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_clean_report cr;
    memset(&cr, 0, sizeof cr);
    srm_chart_stats stats;
    uint32_t *label = NULL;
    srm_status st = srm_load_mesh(a.mesh, &mesh, NULL, &err);
    if (st == SRM_OK) st = srm_mesh_clean(&mesh, NULL, &cr, &err);
    if (st == SRM_OK && !(label = malloc((mesh.vertex_count + 1) * sizeof *label)))
        st = SRM_ERR_NOMEM;
    if (st == SRM_OK && a.final_base) {
        uint32_t tiles = 0;
        st =
            srm_chartify_seeds_for(&mesh, &a.opt, a.final_base, &a.opt.base_vertices, &tiles, &err);
        if (st == SRM_OK && !a.quiet)
            cli_error(CMD, "--final-base %u: %u initial seeds end with %u tiles", a.final_base,
                      a.opt.base_vertices, tiles);
    }
    if (st == SRM_OK) st = srm_chartify(&mesh, &a.opt, &base, label, &stats, &err);
    if (st == SRM_OK) st = srm_write_mesh(a.out, &base, NULL, &err);
    if (st == SRM_OK && a.tiles) st = cli_write_tiles(a.tiles, &mesh, &base, label, &err);
    if (st == SRM_OK) {
        if (a.json) print_json(&a, &cr, &mesh, &stats);
        if (!a.quiet && !a.json)
            fprintf(
                stderr,
                "%s: %u base vertices, %u edges, %u faces (χ %ld) in %u iterations, %.3f s; %s\n",
                a.mesh, stats.base_vertices, stats.base_edges, stats.base_faces, stats.euler,
                stats.iterations, stats.seconds, stats.reason);
    } else {
        cli_report_file(CMD, a.mesh, st, &err);
    }
    free(label);
    srm_mesh_free(&base);
    srm_mesh_free(&mesh);
    return st == SRM_OK ? EXIT_OK : EXIT_FAILURE_INPUT;
}
