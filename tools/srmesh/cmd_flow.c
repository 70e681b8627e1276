/* srmesh smooth IN -o OUT --time T and srmesh exaggerate IN -o OUT --aniso A: the two steps of
 * the anisotropic extension (paper §5) on their own: implicit mean-curvature flow of a mesh
 * (Desbrun et al. 1999), and the exaggerated mesh X~ = (1 + A) X - A X_A, X_A the flow to time
 * A * time-scale. Both share their options, their run and their report. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

typedef struct flow_args {
    const char *cmd;  /* "smooth" or "exaggerate" */
    bool exaggerate;
    const char *in, *out;
    double amount;    /* --time (smooth) or --aniso (exaggerate); < 0 until given */
    bool json, quiet;
    srm_flow_options opt;
} flow_args;

static void print_help(const flow_args *a)
{
    if (a->exaggerate)
        printf("usage: srmesh exaggerate IN -o OUT --aniso A [options]\n\n"
               "Writes the exaggerated mesh of the anisotropic extension: X~ = (1 + A) X - A X_A,\n"
               "where X_A is the implicit mean-curvature flow of IN to time A * S (S = --time-scale),\n"
               "measured on the mesh scaled to unit bounding-box diagonal (see 'srmesh smooth').\n"
               "High-curvature features are pushed out; boundary and unused vertices stay. A = 0\n"
               "writes the positions unchanged. A sphere fitting its box collapses at time 1/48 and\n"
               "thin parts much earlier, hence the small default S.\n\n"
               "options:\n"
               "  -o, --output OUT     output mesh (required)\n"
               "  --aniso A            anisotropy, >= 0 (required)\n"
               "  --time-scale S       flow to time A * S (default 1e-3)\n");
    else
        printf("usage: srmesh smooth IN -o OUT --time T [options]\n\n"
               "Moves the vertices of IN (a file or a built-in @model) by implicit mean-curvature\n"
               "flow to time T and writes the result to OUT (format from its extension; same\n"
               "connectivity). Time is measured on the mesh scaled to unit bounding-box diagonal:\n"
               "a round sphere of normalized radius r has r^2 - 4T left (it collapses at r^2/4; a\n"
               "sphere fitting its box has r^2 = 1/12). Thin parts collapse much earlier.\n"
               "Surface-boundary vertices are kept fixed; vertices used by no face are kept.\n\n"
               "options:\n"
               "  -o, --output OUT     output mesh (required)\n"
               "  --time T             flow time, >= 0 (required)\n");
    printf("  --steps K            implicit Euler steps of equal length (default %d)\n"
           "  --preserve-volume    rescale a closed mesh to its initial volume after each step\n"
           "  --max-cot W          clamp of sliver cotangent weights (default 1e4)\n"
           "  --json               print the flow report as JSON on stdout\n"
           "  --quiet              print nothing but errors\n"
           "  --help               show this help\n\n"
           "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n",
           SRM_FLOW_DEFAULT_STEPS);
}

static void print_json(const flow_args *a, const srm_flow_report *r)
{
    printf("{\"output\": ");
    cli_json_string(stdout, a->out);
    if (a->exaggerate) printf(", \"aniso\": %.17g", a->amount);
    printf(", \"steps\": %u, \"step_time\": %.17g, \"bbox_diagonal\": %.17g, "
           "\"free_vertices\": %zu, \"fixed_vertices\": %zu, \"clamped_edges\": %zu, "
           "\"clamped_edges_max_per_step\": %zu, \"volume_preserved\": %s, \"seconds\": %.6f}\n",
           r->steps, r->step_time, r->bbox_diagonal, r->free_vertex_count, r->fixed_vertex_count,
           r->clamped_edge_count, r->clamped_edge_max, r->volume_preserved ? "true" : "false",
           r->seconds);
}

/* One option at argv[*i]; 0 to go on, else the exit code. */
static int parse_option(flow_args *a, int argc, char **argv, int *i)
{
    const char *s = argv[*i], *amount_name = a->exaggerate ? "--aniso" : "--time";
    bool has_value = *i + 1 < argc;
    long k;
    if (!strcmp(s, "-o") || !strcmp(s, "--output")) {
        if (!has_value) return cli_usage_error(a->cmd, "%s needs a file name", s);
        a->out = argv[++*i];
    } else if (!strcmp(s, amount_name)) {
        if (!has_value || !cli_parse_double(argv[++*i], &a->amount) || a->amount < 0)
            return cli_usage_error(a->cmd, "%s needs a number >= 0", amount_name);
    } else if (a->exaggerate && !strcmp(s, "--time-scale")) {
        if (!has_value || !cli_parse_double(argv[++*i], &a->opt.time_scale) || a->opt.time_scale <= 0)
            return cli_usage_error(a->cmd, "--time-scale needs a number > 0");
    } else if (!strcmp(s, "--steps")) {
        if (!has_value || !cli_parse_long(argv[++*i], 1, 1000000, &k))
            return cli_usage_error(a->cmd, "--steps needs an integer in [1, 1000000]");
        a->opt.steps = (uint32_t)k;
    } else if (!strcmp(s, "--max-cot")) {
        if (!has_value || !cli_parse_double(argv[++*i], &a->opt.max_cot_weight) || a->opt.max_cot_weight <= 0)
            return cli_usage_error(a->cmd, "--max-cot needs a number > 0");
    } else if (!strcmp(s, "--preserve-volume")) {
        a->opt.preserve_volume = 1;
    } else if (!strcmp(s, "--json")) {
        a->json = true;
    } else if (!strcmp(s, "--quiet") || !strcmp(s, "-q")) {
        a->quiet = true;
    } else {
        return cli_usage_error(a->cmd, "unknown option '%s'", s);
    }
    return 0;
}

/* -1 to run, else the exit code (0 after --help). */
static int parse_args(flow_args *a, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
            print_help(a);
            return EXIT_OK;
        }
        if (s[0] == '-' && s[1] != 0) {
            int r = parse_option(a, argc, argv, &i);
            if (r) return r;
        } else if (!a->in) {
            a->in = s;
        } else {
            return cli_usage_error(a->cmd, "too many arguments ('%s')", s);
        }
    }
    if (!a->in) return cli_usage_error(a->cmd, "expected an input mesh IN");
    if (!a->out) return cli_usage_error(a->cmd, "expected an output file (-o OUT)");
    if (a->amount < 0) return cli_usage_error(a->cmd, "expected %s", a->exaggerate ? "--aniso A" : "--time T");
    if (srm_format_from_path(a->out) == SRM_FORMAT_AUTO)
        return cli_usage_error(a->cmd, "cannot tell the format of '%s' (use .obj, .off, .ply or .stl)", a->out);
    return -1;
}

static void print_text(const flow_args *a, const srm_flow_report *r)
{
    if (a->exaggerate)
        printf("%s: exaggerated with a = %g (flow to time %g in %u steps, %zu vertices moved, "
               "%zu boundary vertices fixed, %zu sliver edges clamped) in %.2f s\n",
               a->out, a->amount, a->amount * a->opt.time_scale, r->steps, r->free_vertex_count,
               r->fixed_vertex_count, r->clamped_edge_count, r->seconds);
    else
        printf("%s: flowed to time %g in %u steps (%zu vertices moved, %zu boundary vertices "
               "fixed, %zu sliver edges clamped) in %.2f s\n",
               a->out, a->amount, r->steps, r->free_vertex_count, r->fixed_vertex_count,
               r->clamped_edge_count, r->seconds);
}

static int run(flow_args *a, int argc, char **argv)
{
    srm_flow_options_default(&a->opt);
    a->amount = -1;
    int code = parse_args(a, argc, argv);
    if (code >= 0) return code;
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_mesh mesh;
    srm_status st = srm_load_mesh(a->in, &mesh, NULL, &err);
    if (st != SRM_OK) {
        cli_report(a->cmd, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    double *x = malloc((3 * mesh.vertex_count + 1) * sizeof *x);
    if (!x) {
        cli_error(a->cmd, "out of memory");
        srm_mesh_free(&mesh);
        return EXIT_FAILURE_INPUT;
    }
    srm_flow_report rep;
    st = a->exaggerate ? srm_exaggerate(&mesh, a->amount, &a->opt, x, &rep, &err)
                       : srm_mean_curvature_flow(&mesh, a->amount, &a->opt, x, &rep, &err);
    if (st == SRM_OK) {
        srm_mesh moved = mesh;
        moved.positions = x;
        st = srm_write_mesh(a->out, &moved, NULL, &err);
    }
    code = EXIT_OK;
    if (st != SRM_OK) {
        cli_report(a->cmd, st, &err);
        code = EXIT_FAILURE_INPUT;
    } else if (a->json) {
        print_json(a, &rep);
    } else if (!a->quiet) {
        print_text(a, &rep);
    }
    if (st == SRM_OK && !a->quiet && a->opt.preserve_volume && !rep.volume_preserved && a->amount > 0)
        fprintf(stderr, "srmesh %s: note: the mesh has a boundary, the volume was not preserved\n", a->cmd);
    free(x);
    srm_mesh_free(&mesh);
    return code;
}

int cmd_smooth(int argc, char **argv)
{
    flow_args a = {.cmd = "smooth", .exaggerate = false};
    return run(&a, argc, argv);
}

int cmd_exaggerate(int argc, char **argv)
{
    flow_args a = {.cmd = "exaggerate", .exaggerate = true};
    return run(&a, argc, argv);
}
