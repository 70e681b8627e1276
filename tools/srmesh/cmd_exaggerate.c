/* srmesh exaggerate IN -o OUT --aniso A: the exaggerated mesh X~ = (1 + A) X - A X_A of the
 * anisotropic extension (paper §5), X_A being the mean-curvature flow to time A. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static void print_help(FILE *f)
{
    fprintf(f,
            "usage: srmesh exaggerate IN -o OUT --aniso A [options]\n\n"
            "Writes the exaggerated mesh of the anisotropic extension: X~ = (1 + A) X - A X_A,\n"
            "where X_A is the implicit mean-curvature flow of IN to time A * S (S = --time-scale),\n"
            "measured on the mesh scaled to unit bounding-box diagonal (see 'srmesh smooth').\n"
            "High-curvature features are pushed out; boundary and unused vertices stay. A = 0\n"
            "writes the positions unchanged. Note that a sphere fitting its box collapses at\n"
            "time 1/48 and thin parts much earlier, so with S = 1 only small A are meaningful.\n\n"
            "options:\n"
            "  -o, --output OUT     output mesh (required)\n"
            "  --aniso A            anisotropy, >= 0 (required)\n"
            "  --time-scale S       flow to time A * S (default 1e-3)\n"
            "  --steps K            implicit Euler steps of equal length (default %d)\n"
            "  --preserve-volume    rescale a closed mesh to its initial volume after each step\n"
            "  --max-cot W          clamp of sliver cotangent weights (default 1e4)\n"
            "  --json               print the flow report as JSON on stdout\n"
            "  --quiet              print nothing but errors\n"
            "  --help               show this help\n\n"
            "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n",
            SRM_FLOW_DEFAULT_STEPS);
}

static void print_json(const char *out, double aniso, const srm_flow_report *r)
{
    printf("{\"output\": ");
    cli_json_string(stdout, out);
    printf(", \"aniso\": %.17g", aniso);
    printf(", \"steps\": %u, \"step_time\": %.17g, \"bbox_diagonal\": %.17g, "
           "\"free_vertices\": %zu, \"fixed_vertices\": %zu, \"clamped_edges\": %zu, "
           "\"clamped_edges_max_per_step\": %zu, \"volume_preserved\": %s, \"seconds\": %.6f}\n",
           r->steps, r->step_time, r->bbox_diagonal, r->free_vertex_count, r->fixed_vertex_count,
           r->clamped_edge_count, r->clamped_edge_max, r->volume_preserved ? "true" : "false",
           r->seconds);
}

int cmd_exaggerate(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    double aniso = -1;
    bool json = false, quiet = false;
    srm_flow_options opt;
    srm_flow_options_default(&opt);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has_value = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            print_help(stdout);
            return EXIT_OK;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!has_value) return cli_usage_error("exaggerate", "%s needs a file name", a);
            out = argv[++i];
        } else if (!strcmp(a, "--aniso")) {
            if (!has_value || !cli_parse_double(argv[++i], &aniso) || aniso < 0)
                return cli_usage_error("exaggerate", "--aniso needs a number >= 0");
        } else if (!strcmp(a, "--time-scale")) {
            if (!has_value || !cli_parse_double(argv[++i], &opt.time_scale) || opt.time_scale <= 0)
                return cli_usage_error("exaggerate", "--time-scale needs a number > 0");
        } else if (!strcmp(a, "--steps")) {
            long k;
            if (!has_value || !cli_parse_long(argv[++i], 1, 1000000, &k))
                return cli_usage_error("exaggerate", "--steps needs an integer in [1, 1000000]");
            opt.steps = (uint32_t)k;
        } else if (!strcmp(a, "--max-cot")) {
            if (!has_value || !cli_parse_double(argv[++i], &opt.max_cot_weight) || opt.max_cot_weight <= 0)
                return cli_usage_error("exaggerate", "--max-cot needs a number > 0");
        } else if (!strcmp(a, "--preserve-volume")) {
            opt.preserve_volume = 1;
        } else if (!strcmp(a, "--json")) {
            json = true;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = true;
        } else if (a[0] == '-' && a[1] != 0) {
            return cli_usage_error("exaggerate", "unknown option '%s'", a);
        } else if (!in) {
            in = a;
        } else {
            return cli_usage_error("exaggerate", "too many arguments ('%s')", a);
        }
    }
    if (!in) return cli_usage_error("exaggerate", "expected an input mesh IN");
    if (!out) return cli_usage_error("exaggerate", "expected an output file (-o OUT)");
    if (aniso < 0) return cli_usage_error("exaggerate", "expected --aniso A");
    if (srm_format_from_path(out) == SRM_FORMAT_AUTO)
        return cli_usage_error("exaggerate", "cannot tell the format of '%s' (use .obj, .off, .ply or .stl)", out);

    srm_error err;
    memset(&err, 0, sizeof err);
    srm_mesh mesh;
    srm_status st = srm_load_mesh(in, &mesh, NULL, &err);
    if (st != SRM_OK) {
        cli_report("exaggerate", st, &err);
        return EXIT_FAILURE_INPUT;
    }
    double *x = malloc((3 * mesh.vertex_count + 1) * sizeof *x);
    if (!x) {
        cli_error("exaggerate", "out of memory");
        srm_mesh_free(&mesh);
        return EXIT_FAILURE_INPUT;
    }
    srm_flow_report rep;
    st = srm_exaggerate(&mesh, aniso, &opt, x, &rep, &err);
    if (st == SRM_OK) {
        srm_mesh exaggerated = mesh;
        exaggerated.positions = x;
        st = srm_write_mesh(out, &exaggerated, NULL, &err);
    }
    int code = EXIT_OK;
    if (st != SRM_OK) {
        cli_report("exaggerate", st, &err);
        code = EXIT_FAILURE_INPUT;
    } else if (json) {
        print_json(out, aniso, &rep);
    } else if (!quiet) {
        printf("%s: exaggerated with a = %g (flow to time %g in %u steps, %zu vertices moved, "
               "%zu boundary vertices fixed, %zu sliver edges clamped) in %.2f s\n",
               out, aniso, aniso * opt.time_scale, rep.steps, rep.free_vertex_count,
               rep.fixed_vertex_count, rep.clamped_edge_count, rep.seconds);
    }
    if (st == SRM_OK && !quiet && opt.preserve_volume && !rep.volume_preserved && aniso > 0)
        fprintf(stderr, "srmesh exaggerate: note: the mesh has a boundary, the volume was not preserved\n");
    free(x);
    srm_mesh_free(&mesh);
    return code;
}
