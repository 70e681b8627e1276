/* srmesh remesh IN -o OUT [options]: the whole remesher (srm_remesh) with its outputs: the
 * finest level, optionally every level, the base mesh, the tiles and a statistics JSON. */
#include "cli.h"

#include "components.h"
#include "core/atomic.h"
#include "core/validate.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const CMD = "remesh";

/* --small-components: components with fewer used vertices than this are "small" (a base mesh
 * needs a few tiles per component, and the chartifier gets one base vertex per 16 vertices). */
#define SMALL_COMPONENT_VERTICES 64
enum { SMALL_ERROR = 0, SMALL_DROP, SMALL_KEEP };
static const char *const SMALL_MODE_NAMES[] = {"error", "drop", "keep"};

/* the files one run may write (-o, its level files, --save-base, --save-tiles, --stats) */
enum { MAX_OUTPUTS = SRM_MAX_LEVELS + 5, PATH_SIZE = 4096 };

typedef struct remesh_args {
    const char *input, *output, *save_base, *save_tiles, *stats;
    bool all_levels, quiet, json, weld;
    bool base_given, normal_eps_given;
    uint32_t final_base; /* --final-base: the base vertex count to end with, 0 = off */
    double handles; /* --remove-handles: radius relative to the bounding-box diagonal, 0 = off */
    double memory_gb; /* --memory: the output's memory limit in GB, 0 = this machine's memory */
    int small_mode;              /* SMALL_ERROR, SMALL_DROP, SMALL_KEEP */
    srm_mesh small;              /* the components set aside (SMALL_KEEP writes them unchanged) */
    cli_component_split split;
    srm_options opt;
    char written[MAX_OUTPUTS][PATH_SIZE]; /* the files written so far, removed if one fails */
    unsigned written_count;
} remesh_args;

static void usage(FILE *f)
{
    srm_options d;
    srm_options_default(&d);
    fprintf(
        f,
        "usage: srmesh remesh IN -o OUT [options]\n\n"
        "Turns the triangle mesh IN (a file or a built-in '@model') into a semi-regular mesh:\n"
        "a base mesh of about --base vertices refined 1-to-4 --level times, every vertex but\n"
        "the base vertices of valence 6. The mesh is cleaned first (unreferenced vertices and\n"
        "duplicate faces dropped, a closed mesh wound inward flipped). OUT holds level L with\n"
        "its vertices in hierarchical order: level l is the first V_l vertices (see README).\n\n"
        "options:\n"
        "  -o, --output FILE      the finest level (.obj .off .ply .stl) (required)\n"
        "  --base N               initial number of base vertices; the topology repairs and\n"
        "                         the normal condition add more (default %u)\n"
        "  --final-base N         end with about N base vertices instead: the normal\n"
        "                         condition is off (unless --normal-eps is given) and the\n"
        "                         initial count is searched (at most %d chartifications)\n"
        "  --level L              refinement level, 0..%d (default %u)\n"
        "  --h H                  chart shape near base vertices, 0 (polar map) .. 1 (default %g)\n"
        "  --delta0 D             blending weight is 1 up to this base distance (default %g)\n"
        "  --delta1 D             blending weight is 0 beyond this base distance (default %g)\n"
        "  --normal-eps E         normal-error threshold of a tile, 0 = off (default %g)\n"
        "  --passes P             global optimization passes, 0 = none (default %u)\n"
        "  --stretch W            weight of the optimizer's stretch term (area and shear of\n"
        "                         the map), which keeps protrusions from being undersampled;\n"
        "                         0 = the paper's smoothness energy alone (default %g)\n"
        "  --density R            parts more curved than 75%% of the surface get up to R\n"
        "                         times the sampling density of the rest, in proportion\n"
        "                         to their curvature, so the error evens out (carried by\n"
        "                         smaller tiles there and by the stretch term); 1 =\n"
        "                         uniform (default %g)\n",
        d.chart.base_vertices, SRM_CHART_COUNT_TRIES, SRM_MAX_LEVELS, d.level, d.h, d.delta0,
        d.delta1, d.chart.normal_eps, d.passes, d.stretch, d.density);
    /* in two parts: one string literal may hold at most 4095 characters in C99 */
    fprintf(
        f,
        "  --snap R               an input vertex whose nearest grid point is at most R grid\n"
        "                         steps away moves that output vertex onto itself, so the\n"
        "                         output passes through it; 0 = off (default %.3g: any)\n"
        "  --snap-edges R         then an output vertex within R grid steps of an edge of\n"
        "                         the input face under it moves onto that edge: closer to\n"
        "                         the input, less round triangles; 0 = off (default %.3g)\n"
        "  --no-fit               keep the output vertices on the input surface; by default\n"
        "                         (--fit) they move off it along their normals last, by the\n"
        "                         least-squares fit of the output to the input: resampled\n"
        "                         triangles are chords of the surface, the fit centres them\n"
        "                         on it (RMS about a fifth lower)\n"
        "  --aniso A              anisotropy, 0 = isotropic (default %g)\n"
        "  --seed S               random seed of the chartification (default %llu)\n"
        "  --threads T            worker threads, 0 = all cores (default %d)\n"
        "  --memory GB            refuse a level whose output is estimated to need more memory\n"
        "                         (about 420 bytes per output vertex, 200 with --no-fit), with\n"
        "                         the highest level that fits (default: this machine's memory)\n"
        "  --weld                 first merge vertices with exactly equal positions (triangle\n"
        "                         soups, exports with split seams)\n"
        "  --remove-handles D     first remove the handles (tunnels) that fit in a geodesic\n"
        "                         ball of radius D times the bounding-box diagonal\n"
        "                         (topological noise of scans, e.g. 0.02); they are cut and\n"
        "                         capped, so the output's genus is the input's minus that\n"
        "  --small-components M   connected components of fewer than %d vertices: 'error'\n"
        "                         (default: remeshed with the rest, refused if too coarse),\n"
        "                         'drop' (left out), 'keep' (copied unchanged into every output)\n"
        "  --all-levels           also write level l as OUT-NAME.l.EXT for l = 0..L\n"
        "  --save-base FILE       write the base mesh (vertices at the tile seeds)\n"
        "  --save-tiles FILE.ply  write the input with one colour per tile\n"
        "  --stats FILE.json      write the statistics as JSON\n"
        "  --json                 print the statistics as JSON on stdout\n"
        "  -q, --quiet            no progress display, no warnings\n"
        "  -h, --help             this help\n\n"
        "Exit codes: 0 success, 1 bad input or failure (nothing is written), 2 bad usage.\n",
        d.snap, d.snap_edges, d.aniso, (unsigned long long)d.chart.seed, d.threads,
        SMALL_COMPONENT_VERTICES);
}

/* Value of option argv[*i] (advancing *i); NULL and a usage error when it is missing. */
static const char *option_value(int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        cli_usage_error(CMD, "%s needs a value", argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

static int parse_number(const char *name, const char *text, double min, double max, double *out)
{
    if (!cli_parse_double(text, out) || *out < min || *out > max)
        return cli_usage_error(CMD, "%s: '%s' is not a number in [%g, %g]", name, text, min, max);
    return 0;
}

static int parse_count(const char *name, const char *text, long min, long max, long *out)
{
    if (!cli_parse_long(text, min, max, out))
        return cli_usage_error(CMD, "%s: '%s' is not an integer in [%ld, %ld]", name, text, min, max);
    return 0;
}

static int parse_option(remesh_args *a, int argc, char **argv, int *i)
{
    const char *name = argv[*i];
    const char **path = !strcmp(name, "-o") || !strcmp(name, "--output") ? &a->output
                        : !strcmp(name, "--save-base")                    ? &a->save_base
                        : !strcmp(name, "--save-tiles")                   ? &a->save_tiles
                        : !strcmp(name, "--stats")                        ? &a->stats
                                                                          : NULL;
    struct {
        const char *name;
        double min, max, *dst;
    } reals[] = {
        {"--h", 0, 1, &a->opt.h},
        {"--delta0", 0, 1, &a->opt.delta0},
        {"--delta1", 0, 1, &a->opt.delta1},
        {"--normal-eps", 0, 1e6, &a->opt.chart.normal_eps},
        {"--aniso", 0, 100, &a->opt.aniso},
        {"--stretch", 0, 1e6, &a->opt.stretch},
        {"--density", 0, 1e3, &a->opt.density},
        {"--snap", 0, 1, &a->opt.snap},
        {"--snap-edges", 0, 1, &a->opt.snap_edges},
        {"--remove-handles", 0, 1, &a->handles},
        {"--memory", 0, 1e9, &a->memory_gb},
    };
    const char *v;
    long n;
    if (path) {
        if (!(v = option_value(argc, argv, i))) return EXIT_USAGE;
        *path = v;
        return 0;
    }
    if (!strcmp(name, "--small-components")) {
        if (!(v = option_value(argc, argv, i))) return EXIT_USAGE;
        for (int m = 0; m < 3; m++)
            if (!strcmp(v, SMALL_MODE_NAMES[m])) {
                a->small_mode = m;
                return 0;
            }
        return cli_usage_error(CMD, "--small-components: '%s' is not one of error, drop, keep", v);
    }
    if (!strcmp(name, "--normal-eps")) a->normal_eps_given = true;
    for (size_t k = 0; k < sizeof reals / sizeof reals[0]; k++)
        if (!strcmp(name, reals[k].name)) {
            if (!(v = option_value(argc, argv, i))) return EXIT_USAGE;
            return parse_number(name, v, reals[k].min, reals[k].max, reals[k].dst);
        }
    if (!strcmp(name, "--base") || !strcmp(name, "--level") || !strcmp(name, "--passes") ||
        !strcmp(name, "--seed") || !strcmp(name, "--threads") || !strcmp(name, "--final-base")) {
        if (!(v = option_value(argc, argv, i))) return EXIT_USAGE;
        long max = !strcmp(name, "--level") ? SRM_MAX_LEVELS : !strcmp(name, "--threads") ? 1024
                   : !strcmp(name, "--passes") ? 100 : 0x7fffffffL;
        long min = !strcmp(name, "--base") || !strcmp(name, "--final-base") ? 1 : 0;
        if (parse_count(name, v, min, max, &n)) return EXIT_USAGE;
        if (!strcmp(name, "--base")) a->opt.chart.base_vertices = (uint32_t)n, a->base_given = true;
        if (!strcmp(name, "--final-base")) a->final_base = (uint32_t)n;
        if (!strcmp(name, "--level")) a->opt.level = (uint32_t)n;
        if (!strcmp(name, "--passes")) a->opt.passes = (uint32_t)n;
        if (!strcmp(name, "--seed")) a->opt.chart.seed = (uint64_t)n;
        if (!strcmp(name, "--threads")) a->opt.threads = (int)n;
        return 0;
    }
    if (!strcmp(name, "--all-levels")) a->all_levels = true;
    else if (!strcmp(name, "--weld")) a->weld = true;
    else if (!strcmp(name, "--fit")) a->opt.fit = 1;
    else if (!strcmp(name, "--no-fit")) a->opt.fit = 0;
    else if (!strcmp(name, "--json")) a->json = true;
    else if (!strcmp(name, "--quiet") || !strcmp(name, "-q")) a->quiet = true;
    else return cli_usage_error(CMD, "unknown option '%s'", name);
    return 0;
}

/* 0 to go on, -1 after --help, EXIT_USAGE on a usage error. */
static int parse_args(int argc, char **argv, remesh_args *a)
{
    memset(a, 0, sizeof *a);
    srm_options_default(&a->opt);
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return -1;
        }
        if (argv[i][0] == '-' && argv[i][1]) {
            int r = parse_option(a, argc, argv, &i);
            if (r) return r;
        } else if (!a->input) {
            a->input = argv[i];
        } else {
            return cli_usage_error(CMD, "unexpected argument '%s'", argv[i]);
        }
    }
    if (!a->input) return cli_usage_error(CMD, "no input mesh given");
    if (!a->output) return cli_usage_error(CMD, "no output file given (-o OUT)");
    if (!(a->opt.delta0 > 0.0 && a->opt.delta0 < a->opt.delta1 && a->opt.delta1 < 1.0)) /* the library's rule */
        return cli_usage_error(CMD, "--delta0 (%g) and --delta1 (%g) must satisfy 0 < delta0 < delta1 < 1",
                               a->opt.delta0, a->opt.delta1);
    if (a->final_base && a->base_given)
        return cli_usage_error(CMD, "--final-base and --base exclude each other");
    if (a->final_base && !a->normal_eps_given) a->opt.chart.normal_eps = 0.0;
    a->opt.memory_limit = a->memory_gb * 1e9;
    return 0;
}

/* --final-base: the library searched the initial seed count (srm_options.final_base); say
 * what it found. */
static void report_seed_search(const remesh_args *a, const srm_remesh_stats *s)
{
    if (!a->final_base || a->quiet) return;
    if (!s->final_base_seeds)
        cli_error(CMD, "warning: %s: --final-base %u: no search (the input cannot be chartified "
                  "without refining it); started from %u seeds", a->input, a->final_base, a->final_base);
    else
        cli_error(CMD, "--final-base %u: %u initial seeds end with %u base vertices%s (searched in %.2f s)",
                  a->final_base, s->final_base_seeds, s->base.vertices,
                  a->normal_eps_given ? "" : " (normal condition off)", s->seconds.final_base_search);
}

static void show_progress(const char *stage, double fraction, void *user)
{
    (void)user;
    fprintf(stderr, "\rsrmesh remesh: %-10s %3.0f%%", stage, 100.0 * fraction);
    if (fraction >= 1.0) fputc('\n', stderr);
    fflush(stderr);
}

static double peak_rss_mb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? (double)ru.ru_maxrss / 1024.0 : 0.0;
}

static void json_real(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.9g", x);
    else
        fputs("null", f);
}

/* The initial seed count the run asked for: --base, or what the --final-base search found
 * (the target itself where it could not search). */
static uint32_t seeds_asked(const remesh_args *a, const srm_remesh_stats *s)
{
    if (!a->final_base) return a->opt.chart.base_vertices;
    return s->final_base_seeds ? s->final_base_seeds : a->final_base;
}

static void write_stats_json(FILE *f, const remesh_args *a, const srm_remesh_stats *s,
                             double read_s, double write_s, double total_s)
{
    fprintf(f, "{\n  \"input\": {\"file\": ");
    cli_json_string(f, a->input);
    fprintf(f, ", \"vertices\": %zu, \"faces\": %zu, \"components\": %zu, \"genus\": ",
            s->input.vertices, s->input.faces, s->input.components);
    if (s->input.genus >= 0) fprintf(f, "%ld", s->input.genus);
    else fputs("null", f);
    fprintf(f, ", \"euler\": %ld, \"boundary_loops\": %zu, \"ears_split\": %u, \"long_edges_split\": %u, "
            "\"long_edges_kept\": %u, \"chart_reruns\": %u, \"long_edge_limit\": ", s->input.euler,
            s->input.boundary_loops, s->ears_split, s->long_edges_split, s->long_edges_kept, s->chart_reruns);
    json_real(f, s->long_edge_limit);
    fprintf(f, ", \"bbox_diagonal\": ");
    json_real(f, s->input.bbox_diagonal);
    fprintf(f,
            "},\n  \"options\": {\"base\": %u, \"level\": %u, \"h\": %g, \"delta0\": %g, "
            "\"delta1\": %g, \"normal_eps\": %g, \"passes\": %u, \"stretch\": %g, \"density\": %g, "
            "\"aniso\": %g, "
            "\"snap\": %g, \"snap_edges\": %g, \"fit\": %s, \"final_base\": %u, \"seed\": %llu},\n",
            seeds_asked(a, s), a->opt.level, a->opt.h, a->opt.delta0, a->opt.delta1,
            a->opt.chart.normal_eps, a->opt.passes, a->opt.stretch, a->opt.density, a->opt.aniso,
            a->opt.snap, a->opt.snap_edges, a->opt.fit ? "true" : "false", a->final_base,
            (unsigned long long)a->opt.chart.seed);
    fprintf(f, "  \"base\": {\"vertices\": %u, \"edges\": %u, \"faces\": %u},\n", s->base.vertices,
            s->base.edges, s->base.faces);
    fprintf(f, "  \"chart\": {\"initial_seeds\": %u, \"iterations\": %u, \"converged\": %s, "
               "\"coarse_rounds\": %u, \"refine_rounds\": %u, \"refined_vertices\": %u, \"seeds_added\": {",
            s->chart.initial_seeds, s->chart.iterations, s->chart.converged ? "true" : "false", s->coarse_rounds,
            s->chart.refine_rounds, s->chart.refined_vertices);
    for (int c = 0; c < SRM_CHART_CONDITIONS; c++)
        fprintf(f, "%s\"%s\": %u", c ? ", " : "", srm_chart_condition_name((srm_chart_condition)c),
                s->chart.seeds_added[c]);
    fprintf(f, "}},\n  \"output\": {\"level\": %u, \"vertices\": %u, \"faces\": %u, "
               "\"irregular_vertices\": %u, \"folded_faces_resampled\": %u, \"folded_faces\": %u, "
               "\"unfolded_vertices\": %u, \"snapped_vertices\": %u, \"snapped_to_edges\": %u},\n",
            s->output.level, s->output.vertices, s->output.faces, s->output.irregular_vertices,
            s->output.folded_faces_resampled, s->output.folded_faces, s->output.unfolded_vertices,
            s->output.snapped_vertices, s->output.snapped_to_edges);
    fprintf(f, "  \"param\": {\"energy_initial\": ");
    json_real(f, s->param.energy_initial);
    fprintf(f, ", \"energy_final\": ");
    json_real(f, s->param.energy_final);
    fprintf(f, ", \"flipped_triangles\": %u, \"degenerate_triangles\": %u, \"uncovered_samples\": %u, "
               "\"rejected_regions\": %u, \"untangled_regions\": %u},\n",
            s->param.flipped_triangles, s->param.degenerate_triangles, s->param.uncovered_samples,
            s->param.rejected_regions, s->param.untangled_regions);
    fprintf(f,
            "  \"seconds\": {\"read\": %.4f, \"chartify\": %.4f, \"param_init\": %.4f, "
            "\"optimize\": %.4f, \"resample\": %.4f, \"write\": %.4f, \"total\": %.4f, "
            "\"edge_regions\": %.4f, \"vertex_regions\": %.4f, \"untangle\": %.4f, "
            "\"snap\": %.4f, \"fit\": %.4f, \"final_base_search\": %.4f},\n",
            read_s, s->seconds.chartify, s->seconds.param_init, s->seconds.optimize,
            s->seconds.resample, write_s, total_s, s->seconds.edge_regions,
            s->seconds.vertex_regions, s->seconds.untangle, s->seconds.snap, s->seconds.fit,
            s->seconds.final_base_search);
    fprintf(f, "  \"fit\": {\"moved\": %u, \"limited\": %u, \"rms_before_rel\": ", s->fit.moved,
            s->fit.limited);
    json_real(f, s->fit.rms_before_rel);
    fprintf(f, ", \"offset_rms_rel\": ");
    json_real(f, s->fit.offset_rms_rel);
    fprintf(f, ", \"offset_max_rel\": ");
    json_real(f, s->fit.offset_max_rel);
    fprintf(f, "},\n");
    fprintf(f, "  \"small_components\": {\"mode\": \"%s\", \"min_vertices\": %d, \"components\": %zu, "
               "\"vertices\": %zu, \"faces\": %zu},\n",
            SMALL_MODE_NAMES[a->small_mode], SMALL_COMPONENT_VERTICES, a->split.small_components,
            a->split.small_vertices, a->split.small_faces);
    fprintf(f, "  \"peak_rss_mb\": %.1f\n}\n", peak_rss_mb());
}

/* OUT.EXT → OUT.l.EXT (or OUT.l when there is no extension). */
static void level_path(const char *out, uint32_t level, char *buf, size_t size)
{
    const char *dot = strrchr(out, '.'), *slash = strrchr(out, '/');
    if (!dot || (slash && dot < slash)) {
        snprintf(buf, size, "%s.%u", out, level);
        return;
    }
    snprintf(buf, size, "%.*s.%u%s", (int)(dot - out), out, level, dot);
}

/* Notes a file this run wrote (st == SRM_OK), to be removed if a later one fails. */
static srm_status wrote(remesh_args *a, const char *path, srm_status st)
{
    if (st == SRM_OK && a->written_count < MAX_OUTPUTS)
        snprintf(a->written[a->written_count++], PATH_SIZE, "%s", path);
    return st;
}

/* Writes m, followed by the small components set aside when they are kept. */
static srm_status write_output(remesh_args *a, const char *path, const srm_mesh *m, srm_error *err)
{
    if (a->small_mode != SMALL_KEEP || a->small.face_count == 0) return wrote(a, path, srm_write_mesh(path, m, NULL, err));
    srm_mesh joined;
    srm_status st = cli_join_meshes(m, &a->small, &joined, err);
    if (st == SRM_OK) st = wrote(a, path, srm_write_mesh(path, &joined, NULL, err));
    srm_mesh_free(&joined);
    return st;
}

static srm_status write_levels(remesh_args *a, const srm_result *r, srm_error *err)
{
    srm_status st = write_output(a, a->output, &r->mesh, err);
    for (uint32_t l = 0; st == SRM_OK && a->all_levels && l <= r->level; l++) {
        char path[4096];
        srm_mesh m;
        level_path(a->output, l, path, sizeof path);
        st = srm_result_level(r, l, &m);
        if (st == SRM_OK) st = write_output(a, path, &m, err);
        srm_mesh_free(&m);
    }
    return st;
}

/* An output must be creatable: its directory exists and is writable, and it is not itself a
 * directory. Checked before the (long) remesh so that a typo does not cost the run, and so that a
 * late failure cannot leave some outputs written and others not. */
static bool output_writable(const char *path)
{
    if (!path) return true;
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        cli_error(CMD, "%s: cannot write the output: it is a directory", path);
        return false;
    }
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, sizeof dir, ".");
    else if (slash == path) snprintf(dir, sizeof dir, "/");
    else snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (access(dir, W_OK) != 0) {
        cli_error(CMD, "%s: cannot write the output: directory '%s': %s", path, dir, strerror(errno));
        return false;
    }
    return true;
}

/* A mesh output needs an extension that names a format. */
static bool mesh_format_known(const char *option, const char *path)
{
    if (!path || srm_format_from_path(path) != SRM_FORMAT_AUTO) return true;
    cli_error(CMD, "%s: %s: unknown mesh format (the extension must be .obj, .off, .ply or .stl)", path, option);
    return false;
}

/* Every file the run writes: -o, its level files under --all-levels, --save-base, --save-tiles,
 * --stats. Returns how many were put in paths (each at most PATH_SIZE characters). */
static unsigned list_outputs(const remesh_args *a, char paths[MAX_OUTPUTS][PATH_SIZE])
{
    unsigned n = 0;
    const char *single[4] = {a->output, a->save_base, a->save_tiles, a->stats};
    for (int k = 0; k < 4; k++)
        if (single[k]) snprintf(paths[n++], PATH_SIZE, "%s", single[k]);
    for (uint32_t l = 0; a->all_levels && l <= a->opt.level; l++) level_path(a->output, l, paths[n++], PATH_SIZE);
    return n;
}

/* Two outputs may not be one file: the later would overwrite the earlier (--stats naming the
 * -o file left the statistics where the mesh should be). Compared by their name and their
 * directory's device and inode, so that "x.obj" and "./d/../x.obj" are seen to be one. */
static bool same_file(const char *p, const char *q)
{
    const char *sp = strrchr(p, '/'), *sq = strrchr(q, '/');
    if (strcmp(sp ? sp + 1 : p, sq ? sq + 1 : q)) return false;
    char dp[PATH_SIZE], dq[PATH_SIZE];
    snprintf(dp, sizeof dp, "%.*s", sp ? (int)(sp - p) + 1 : 1, sp ? p : ".");
    snprintf(dq, sizeof dq, "%.*s", sq ? (int)(sq - q) + 1 : 1, sq ? q : ".");
    struct stat a, b;
    if (stat(dp, &a) != 0 || stat(dq, &b) != 0) return !strcmp(dp, dq);
    return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

static bool outputs_distinct(char paths[MAX_OUTPUTS][PATH_SIZE], unsigned n)
{
    for (unsigned i = 0; i < n; i++)
        for (unsigned j = i + 1; j < n; j++)
            if (same_file(paths[i], paths[j])) {
                cli_usage_error(CMD, "two outputs are the same file: '%s' and '%s'", paths[i], paths[j]);
                return false;
            }
    return true;
}

/* All checked before the (long) remesh, so that a late failure is only an I/O error. */
static int check_outputs(const remesh_args *a)
{
    static char paths[MAX_OUTPUTS][PATH_SIZE];
    const unsigned n = list_outputs(a, paths);
    if (!outputs_distinct(paths, n)) return EXIT_USAGE;
    if (!mesh_format_known("-o", a->output) || !mesh_format_known("--save-base", a->save_base))
        return EXIT_FAILURE_INPUT;
    if (a->save_tiles && srm_format_from_path(a->save_tiles) != SRM_FORMAT_PLY) {
        cli_error(CMD, "%s: --save-tiles writes PLY (per-vertex colours): the name must end in .ply", a->save_tiles);
        return EXIT_FAILURE_INPUT;
    }
    for (unsigned i = 0; i < n; i++)
        if (!output_writable(paths[i])) return EXIT_FAILURE_INPUT;
    return 0;
}


/* --small-components drop|keep: the mesh keeps its large components, the rest goes aside. */
static int set_aside_small_components(remesh_args *a, srm_mesh *mesh)
{
    if (a->small_mode == SMALL_ERROR) return 0;
    srm_mesh big;
    srm_error err;
    srm_error_clear(&err);
    srm_status st = cli_split_components(mesh, SMALL_COMPONENT_VERTICES, &big, &a->small, &a->split, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        srm_mesh_free(mesh);
        return EXIT_FAILURE_INPUT;
    }
    srm_mesh_free(mesh);
    *mesh = big;
    if (mesh->face_count == 0) {
        cli_error(CMD, "%s: all %zu connected components have fewer than %d vertices: nothing to remesh",
                  a->input, a->split.components, SMALL_COMPONENT_VERTICES);
        srm_mesh_free(mesh);
        srm_mesh_free(&a->small);
        return EXIT_FAILURE_INPUT;
    }
    if (!a->quiet && a->split.small_components)
        cli_error(CMD, "warning: %s: %zu of %zu connected components have fewer than %d vertices (%zu vertices, "
                  "%zu faces in all); they are %s", a->input, a->split.small_components, a->split.components,
                  SMALL_COMPONENT_VERTICES, a->split.small_vertices, a->split.small_faces,
                  a->small_mode == SMALL_KEEP ? "copied unchanged into the output" : "left out of the output");
    return 0;
}

static srm_status write_stats_file(const remesh_args *a, const srm_remesh_stats *s, double read_s,
                                   double write_s, double total_s, srm_error *err)
{
    srm_atomic_file af;
    srm_status st = srm_atomic_begin(&af, a->stats, err);
    if (st != SRM_OK) return st;
    write_stats_json(af.fp, a, s, read_s, write_s, total_s);
    return srm_atomic_commit(&af, err);
}

/* Drops the faces that repeat a vertex index (no area, no place in a manifold; zero-area
 * faces with three distinct vertices are kept: removing them would open holes). */
static size_t drop_repeated_index_faces(srm_mesh *m)
{
    size_t w = 0;
    for (size_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = m->triangles + 3 * f;
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
        if (w != f) memmove(m->triangles + 3 * w, t, 3 * sizeof *t);
        w++;
    }
    size_t dropped = m->face_count - w;
    m->face_count = w;
    return dropped;
}

static int load_input(const remesh_args *a, srm_mesh *mesh)
{
    srm_error err;
    srm_error_clear(&err);
    srm_status st = srm_load_mesh(a->input, mesh, NULL, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    srm_clean_report cr;
    srm_clean_options co;
    srm_clean_options_default(&co);
    co.weld_coincident_vertices = a->weld;
    if (a->weld) {
        st = srm_mesh_clean(mesh, &co, &cr, &err); /* welding first can make faces repeat a vertex */
        if (st != SRM_OK) {
            cli_report(CMD, st, &err);
            srm_mesh_free(mesh);
            return EXIT_FAILURE_INPUT;
        }
        if (!a->quiet && cr.welded_vertices)
            cli_error(CMD, "%s: welded %zu vertices into others at the same position", a->input, cr.welded_vertices);
    }
    size_t repeated = drop_repeated_index_faces(mesh);
    st = srm_mesh_clean(mesh, &co, &cr, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        srm_mesh_free(mesh);
        return EXIT_FAILURE_INPUT;
    }
    if (!a->quiet) {
        if (repeated)
            cli_error(CMD, "warning: %s: dropped %zu faces that repeat a vertex", a->input, repeated);
        if (cr.removed_unreferenced_vertices)
            cli_error(CMD, "warning: %s: dropped %zu vertices no face uses", a->input, cr.removed_unreferenced_vertices);
        if (cr.removed_duplicate_faces)
            cli_error(CMD, "warning: %s: dropped %zu duplicate faces", a->input, cr.removed_duplicate_faces);
        if (cr.flipped)
            cli_error(CMD, "warning: %s: the closed mesh faced inward; its faces were flipped", a->input);
    }
    return 0;
}

/* --remove-handles: cut and cap the small handles, then drop the vertices left unused. */
static int remove_handles(const remesh_args *a, srm_mesh *mesh)
{
    if (!(a->handles > 0)) return 0;
    srm_error err;
    srm_error_clear(&err);
    srm_mesh_report before;
    size_t removed = 0;
    srm_status st = srm_mesh_analyze(mesh, &before, &err);
    double diag = st == SRM_OK ? before.bbox_diagonal : 0.0;
    long euler = st == SRM_OK ? before.euler : 0;
    if (st == SRM_OK) srm_mesh_report_free(&before);
    if (st == SRM_OK) st = srm_remove_handles(mesh, a->handles * diag, &removed, &err);
    if (st == SRM_OK) st = srm_mesh_clean(mesh, NULL, NULL, &err);
    if (st != SRM_OK) {
        cli_error(CMD, "%s: removing handles: %s", a->input, err.message[0] ? err.message : srm_status_str(st));
        srm_mesh_free(mesh);
        return EXIT_FAILURE_INPUT;
    }
    if (!a->quiet)
        cli_error(CMD, "%s: removed %zu handles (Euler characteristic %ld -> %ld)", a->input, removed, euler,
                  euler + 2 * (long)removed);
    return 0;
}

/* The file's index of each vertex of the cleaned mesh: cleaning keeps the vertices some proper
 * face (no repeated index) uses, in order. NULL when --weld, --small-components drop|keep or
 * --remove-handles renumbered it further. */
static uint32_t *file_vertex_numbers(const remesh_args *a, const srm_mesh *raw, size_t cleaned_count)
{
    if (a->weld || a->small_mode != SMALL_ERROR || a->handles > 0) return NULL;
    uint8_t *used = calloc(raw->vertex_count + 1, 1);
    uint32_t *number = malloc((cleaned_count + 1) * sizeof *number);
    size_t n = 0;
    if (used && number) {
        for (size_t f = 0; f < raw->face_count; f++) {
            const uint32_t *t = raw->triangles + 3 * f;
            if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue; /* dropped before cleaning */
            for (int k = 0; k < 3; k++)
                if (t[k] < raw->vertex_count) used[t[k]] = 1;
        }
        for (size_t v = 0; v < raw->vertex_count && n < cleaned_count; v++)
            if (used[v]) number[n++] = (uint32_t)v;
    }
    free(used);
    if (n != cleaned_count) {
        free(number);
        return NULL;
    }
    return number;
}

/* Appends to out the file's faces (at most 3) that hold the edge a-b, in the direction a->b
 * only when directed: cleaning drops and renumbers faces, so they are found by their vertices. */
static void faces_with_edge(const srm_mesh *raw, uint32_t a, uint32_t b, bool directed, char *out, size_t size)
{
    size_t len = strlen(out);
    int found = 0;
    for (size_t f = 0; f < raw->face_count && found < 3; f++) {
        const uint32_t *t = raw->triangles + 3 * f;
        bool hit = false;
        for (int k = 0; k < 3; k++) {
            uint32_t u = t[k], v = t[(k + 1) % 3];
            hit = hit || (u == a && v == b) || (!directed && u == b && v == a);
        }
        if (hit && len < size)
            len += (size_t)snprintf(out + len, size - len, "%s%zu", found++ ? ", " : " (faces ", f);
    }
    if (found && len < size) snprintf(out + len, size - len, ")");
}

/* After a topology error: the remesher's indices are those of the cleaned mesh (unused vertices
 * and repeated faces dropped), not the file's; its defect is named again in the file's own
 * numbering (0-based, as `srmesh info`). */
static void name_defect_in_file(const remesh_args *a, const srm_mesh *cleaned)
{
    srm_mesh_report r;
    srm_mesh raw;
    if (a->input[0] == '@' || srm_load_mesh(a->input, &raw, NULL, NULL) != SRM_OK) return;
    if (srm_mesh_analyze(cleaned, &r, NULL) != SRM_OK) {
        srm_mesh_free(&raw);
        return;
    }
    uint32_t *number = file_vertex_numbers(a, &raw, cleaned->vertex_count);
    const char *obj = srm_format_from_path(a->input) == SRM_FORMAT_OBJ ? "; add 1 for the OBJ's numbering" : "";
    char faces[128] = "";
    if (number && r.non_manifold_edge_count) {
        uint32_t u = number[r.example_non_manifold_edge[0]], v = number[r.example_non_manifold_edge[1]];
        faces_with_edge(&raw, u, v, false, faces, sizeof faces);
        cli_error(CMD, "%s: in the file's numbering (from 0%s): edge %u-%u%s", a->input, obj, u, v, faces);
    } else if (number && r.inconsistent_edge_count) {
        uint32_t u = number[r.example_inconsistent_edge[0]], v = number[r.example_inconsistent_edge[1]];
        faces_with_edge(&raw, u, v, true, faces, sizeof faces);
        cli_error(CMD, "%s: in the file's numbering (from 0%s): edge %u->%u%s", a->input, obj, u, v, faces);
    } else if (number && r.non_manifold_vertex_count) {
        cli_error(CMD, "%s: in the file's numbering (from 0%s): vertex %u", a->input, obj,
                  number[r.example_non_manifold_vertex]);
    }
    free(number);
    srm_mesh_report_free(&r);
    srm_mesh_free(&raw);
}

/* Output faces left folded against the input, above which the run warns: the repairs leave at
 * most 1 in 4·10⁴ on the real test models, thousands in 10⁴ where the parameterization could
 * not lay the surface out (a band thinner than its tiles, in needles longer than a tile that
 * the library did not split: srm_remesh_stats.long_edges_kept). */
#define FOLDED_WARNING_SHARE 1e-3

/* Warnings on a result that exists but may not be what the user wants. */
static void warn_quality(const remesh_args *a, const srm_remesh_stats *s)
{
    if (!s->chart.converged)
        cli_error(CMD, "warning: %s: chartification: %s", a->input, s->chart.reason);
    if (!(s->output.faces && s->output.folded_faces > FOLDED_WARNING_SHARE * s->output.faces)) return;
    char why[400];
    if (s->long_edges_kept)
        snprintf(why, sizeof why,
                 "%u input edges are longer than %.3g, a third of a tile, which the charts hold "
                 "poorly, and splitting them would take too many vertices (over 10 times the "
                 "input's and 400 per base vertex): fewer base vertices (--base) or a finer input help",
                 s->long_edges_kept, s->long_edge_limit);
    else
        snprintf(why, sizeof why, "the parameterization could not lay this surface out well");
    cli_error(CMD, "warning: %s: %u of %u output faces (%.2g %%) are folded against the input: %s",
              a->input, s->output.folded_faces, s->output.faces,
              100.0 * s->output.folded_faces / s->output.faces, why);
}

int cmd_remesh(int argc, char **argv)
{
    remesh_args a;
    int r = parse_args(argc, argv, &a);
    if (r) return r < 0 ? EXIT_OK : r;
    if (!a.quiet && cli_stderr_is_tty()) a.opt.progress = show_progress;
    if ((r = check_outputs(&a))) return r;
    double t0 = srm_now();
    srm_mesh mesh;
    if ((r = load_input(&a, &mesh))) return r;
    if ((r = set_aside_small_components(&a, &mesh))) return r;
    if ((r = remove_handles(&a, &mesh))) return r;
    double read_s = srm_now() - t0;
    a.opt.final_base = a.final_base;
    srm_result *res = NULL;
    srm_error err;
    srm_error_clear(&err);
    srm_status st = srm_remesh(&mesh, &a.opt, &res, &err);
    if (st != SRM_OK) {
        cli_error(CMD, "%s: %s%s", a.input, err.message[0] ? err.message : srm_status_str(st),
                  a.small_mode == SMALL_ERROR && strstr(err.message, "component")
                      ? " (--small-components drop|keep sets small components aside)" : "");
        if (st == SRM_ERR_TOPOLOGY) name_defect_in_file(&a, &mesh);
        srm_mesh_free(&mesh);
        srm_mesh_free(&a.small);
        return EXIT_FAILURE_INPUT;
    }
    double t1 = srm_now();
    st = write_levels(&a, res, &err);
    if (st == SRM_OK && a.save_base) st = wrote(&a, a.save_base, srm_write_mesh(a.save_base, &res->base, NULL, &err));
    if (st == SRM_OK && a.save_tiles)
        st = wrote(&a, a.save_tiles, cli_write_tiles(a.save_tiles, &mesh, &res->base, res->tile_of_vertex, &err));
    double write_s = srm_now() - t1, total_s = srm_now() - t0;
    if (st == SRM_OK && a.stats) st = wrote(&a, a.stats, write_stats_file(&a, &res->stats, read_s, write_s, total_s, &err));
    if (st == SRM_OK && a.json) write_stats_json(stdout, &a, &res->stats, read_s, write_s, total_s);
    if (st == SRM_OK) report_seed_search(&a, &res->stats);
    const uint32_t asked = st == SRM_OK ? seeds_asked(&a, &res->stats) : 0;
    if (st == SRM_OK && !a.quiet && res->stats.chart.initial_seeds < asked)
        cli_error(CMD,
                  "warning: %s: %s %u is too many for %zu vertices; started from %u base vertices "
                  "(at most one per 16 input vertices)",
                  a.input, a.final_base ? "--final-base" : "--base", asked,
                  res->stats.input.vertices, res->stats.chart.initial_seeds);
    if (st == SRM_OK && !a.quiet && res->stats.coarse_rounds)
        cli_error(CMD, "%s: %zu vertices are too few for a base mesh; the input was split 1-to-4 %u time%s first "
                  "(the surface is unchanged)", a.input, res->stats.input.vertices, res->stats.coarse_rounds,
                  res->stats.coarse_rounds == 1 ? "" : "s");
    if (st == SRM_OK && !a.quiet && res->stats.chart.refine_rounds)
        cli_error(CMD, "%s: the topology squeezed tiles below %u vertices; the input was refined there "
                  "(%u round%s, %u edge midpoints added; the surface is unchanged)", a.input,
                  a.opt.chart.min_tile_vertices, res->stats.chart.refine_rounds,
                  res->stats.chart.refine_rounds == 1 ? "" : "s", res->stats.chart.refined_vertices);
    if (st == SRM_OK && !a.quiet) warn_quality(&a, &res->stats);
    if (st == SRM_OK && !a.quiet && res->stats.param.uncovered_samples)
        cli_error(CMD, "warning: %u samples were covered by no chart (nearest-triangle fallback used)",
                  res->stats.param.uncovered_samples);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        /* no partial set of outputs: the files this run wrote go (each was written to a
         * temporary and renamed, so none is half written; files it did not reach are as they
         * were) */
        for (unsigned k = 0; k < a.written_count; k++) unlink(a.written[k]);
    }
    srm_result_free(res);
    srm_mesh_free(&mesh);
    srm_mesh_free(&a.small);
    return st == SRM_OK ? EXIT_OK : EXIT_FAILURE_INPUT;
}
