/* srmesh compare A B: Metro-style two-sided surface distance (srm_mesh_distance,
 * DESIGN.md §7). */
#include "cli.h"

#include <math.h>
#include <string.h>

static const char *const CMD = "compare";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: srmesh compare A B [options]\n\n"
            "Measures the distance between the surfaces A and B (files or built-in '@models'),\n"
            "Metro-style: each mesh is sampled at its vertices, along its edges and over its\n"
            "faces (uniformly by area), and every sample's exact distance to the other surface\n"
            "is found. Reports, for A->B (forward), B->A (backward) and both: max (Hausdorff),\n"
            "mean and rms distance, the same relative to A's bounding-box diagonal, and\n"
            "psnr = 20 log10(diag / rms). The two-sided values are the larger of the two\n"
            "directions. Results are identical for a seed whatever the thread count.\n\n"
            "options:\n"
            "  --samples N   samples per direction (default 10 x the larger face count, at most 10^9)\n"
            "  --seed S      sampling seed (default 1)\n"
            "  --threads T   threads (default: all processors)\n"
            "  --json        print the result as JSON: top-level keys are the two-sided values,\n"
            "                `forward` and `backward` hold each direction\n"
            "  -q, --quiet   print nothing but errors and the result\n"
            "  -h, --help    this help\n\n"
            "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n");
}

static void json_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}

static void json_stats_fields(FILE *f, const srm_distance_stats *s, const char *indent)
{
    const char *names[] = {"max", "mean", "rms", "max_rel", "mean_rel", "rms_rel", "psnr"};
    const double values[] = {s->max, s->mean, s->rms, s->max_rel, s->mean_rel, s->rms_rel, s->psnr};
    for (int i = 0; i < 7; i++) {
        fprintf(f, "%s\"%s\": ", indent, names[i]);
        json_number(f, values[i]);
        fputs(",\n", f);
    }
    fprintf(f, "%s\"samples\": %zu", indent, s->samples);
}

static void print_json(const char *a, const char *b, const srm_distance_result *r)
{
    printf("{\n  \"a\": ");
    cli_json_string(stdout, a);
    printf(",\n  \"b\": ");
    cli_json_string(stdout, b);
    printf(",\n  \"diag\": ");
    json_number(stdout, r->diag);
    printf(",\n");
    json_stats_fields(stdout, &r->both, "  ");
    printf(",\n  \"seconds\": %.3f,\n  \"forward\": {\n", r->seconds);
    json_stats_fields(stdout, &r->forward, "    ");
    printf("\n  },\n  \"backward\": {\n");
    json_stats_fields(stdout, &r->backward, "    ");
    printf("\n  }\n}\n");
}

static void print_row(const char *name, const srm_distance_stats *s)
{
    printf("%-9s %12.6g %12.6g %12.6g %11.4e %11.4e %11.4e %8.2f %10zu\n", name, s->max, s->mean,
           s->rms, s->max_rel, s->mean_rel, s->rms_rel, s->psnr, s->samples);
}

static void print_text(const char *a, const char *b, const srm_distance_result *r)
{
    printf("A: %s\nB: %s\ndiag (A's bounding box): %.9g\n\n", a, b, r->diag);
    printf("%-9s %12s %12s %12s %11s %11s %11s %8s %10s\n", "", "max", "mean", "rms", "max_rel",
           "mean_rel", "rms_rel", "psnr dB", "samples");
    print_row("A->B", &r->forward);
    print_row("B->A", &r->backward);
    print_row("both", &r->both);
}

static int parse_args(int argc, char **argv, const char **paths, srm_distance_options *opt,
                      bool *json, bool *quiet)
{
    int npaths = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        long v;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        } else if (!strcmp(a, "--json")) {
            *json = true;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            *quiet = true;
        } else if (!strcmp(a, "--samples") || !strcmp(a, "--seed") || !strcmp(a, "--threads")) {
            if (i + 1 >= argc) return cli_usage_error(CMD, "%s needs a value", a);
            const char *val = argv[++i];
            /* --samples: 10⁹ per direction take about 10 minutes on 2 cores (4 µs per sample
             * and thread); more would run for hours and say nothing new, the sampling error
             * of the RMS being about 1/√N */
            long max = !strcmp(a, "--threads") ? 1024 : !strcmp(a, "--samples") ? 1000000000L
                                                                                 : 0x7fffffffffffffffL;
            long min = !strcmp(a, "--seed") ? 0 : 1;
            if (!cli_parse_long(val, min, max, &v))
                return cli_usage_error(CMD, "%s: '%s' is not an integer in [%ld, %ld]", a, val, min,
                                       max);
            if (!strcmp(a, "--samples"))
                opt->samples = (size_t)v;
            else if (!strcmp(a, "--seed"))
                opt->seed = (uint64_t)v;
            else
                opt->threads = (int)v;
        } else if (a[0] == '-' && a[1] != 0) {
            return cli_usage_error(CMD, "unknown option '%s'", a);
        } else if (npaths < 2) {
            paths[npaths++] = a;
        } else {
            return cli_usage_error(CMD, "too many arguments ('%s')", a);
        }
    }
    if (npaths != 2) return cli_usage_error(CMD, "expected two meshes A and B");
    return 0;
}

int cmd_compare(int argc, char **argv)
{
    const char *paths[2] = {NULL, NULL};
    srm_distance_options opt;
    srm_distance_options_default(&opt);
    bool json = false, quiet = false;
    int rc = parse_args(argc, argv, paths, &opt, &json, &quiet);
    if (rc < 0) return EXIT_OK;
    if (rc > 0) return rc;
    srm_mesh mesh[2];
    memset(mesh, 0, sizeof mesh);
    srm_error err;
    memset(&err, 0, sizeof err);
    for (int i = 0; i < 2; i++) {
        srm_status st = srm_load_mesh(paths[i], &mesh[i], NULL, &err);
        if (st != SRM_OK) {
            cli_report(CMD, st, &err);
            srm_mesh_free(&mesh[0]);
            return EXIT_FAILURE_INPUT;
        }
    }
    srm_distance_result r;
    srm_status st = srm_mesh_distance(&mesh[0], &mesh[1], &opt, &r, &err);
    srm_mesh_free(&mesh[0]);
    srm_mesh_free(&mesh[1]);
    if (st != SRM_OK) {
        /* the library names the meshes "mesh A" and "mesh B": say which files they are */
        cli_error(CMD, "%s (A: %s, B: %s)", err.message[0] ? err.message : srm_status_str(st), paths[0], paths[1]);
        return EXIT_FAILURE_INPUT;
    }
    if (json)
        print_json(paths[0], paths[1], &r);
    else
        print_text(paths[0], paths[1], &r);
    if (!quiet && !json && cli_stderr_is_tty()) fprintf(stderr, "(%.2f s)\n", r.seconds);
    return EXIT_OK;
}
