/* srmesh quality MESH: triangle roundness, relative area and valence statistics with
 * histograms (srm_mesh_quality, DESIGN.md §7), optionally drawn into a PNG. */
#include "cli.h"

#include <math.h>
#include <string.h>

static const char *const CMD = "quality";

static void usage(FILE *f)
{
    fprintf(
        f, "usage: srmesh quality MESH [options]\n\n"
           "Measures the triangles and vertices of MESH (a file or a built-in '@model'):\n"
           "  roundness  2 inradius / circumradius of each non-degenerate face (1 = equilateral)\n"
           "  area       each face's area divided by the mean face area\n"
           "  valence    neighbours of each used vertex, interior and boundary vertices apart\n"
           "             (regular: 6 inside, 4 on the boundary)\n"
           "with min, median, mean, max and 20-bin histograms (roundness over [0,1], area over\n"
           "[0,4], valence bins 0..19, the last one holding 19 and more), the fraction of regular\n"
           "vertices and the number of degenerate faces (repeated index or zero area).\n\n"
           "options:\n"
           "  --json        print the result as JSON\n"
           "  --png FILE    draw the three histograms with labelled axes into FILE\n"
           "  -q, --quiet   print nothing but errors (with --png: just write the picture)\n"
           "  -h, --help    this help\n\n"
           "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n");
}

static void json_stats(const char *name, const srm_value_stats *s, bool last)
{
    printf("  \"%s\": {\"count\": %zu, \"min\": %.17g, \"median\": %.17g, \"mean\": %.17g, "
           "\"max\": %.17g,\n    \"histogram\": {\"lo\": %.17g, \"hi\": %.17g, \"counts\": [",
           name, s->count, s->min, s->median, s->mean, s->max, s->hist.lo, s->hist.hi);
    for (int i = 0; i < SRM_HISTOGRAM_BINS; i++)
        printf("%s%zu", i ? ", " : "", s->hist.count[i]);
    printf("]}}%s\n", last ? "" : ",");
}

static void print_json(const char *path, const srm_quality_result *q)
{
    printf("{\n  \"mesh\": ");
    cli_json_string(stdout, path);
    printf(",\n  \"faces\": %zu,\n  \"vertices\": %zu,\n  \"interior_vertices\": %zu,\n"
           "  \"boundary_vertices\": %zu,\n  \"degenerate_faces\": %zu,\n"
           "  \"regular_fraction\": %.17g,\n  \"regular_boundary_fraction\": %.17g,\n",
           q->faces, q->vertices, q->interior_vertices, q->boundary_vertices, q->degenerate_faces,
           q->regular_fraction, q->regular_boundary_fraction);
    json_stats("roundness", &q->roundness, false);
    json_stats("area", &q->area, false);
    json_stats("valence", &q->valence, false);
    json_stats("valence_interior", &q->valence_interior, false);
    json_stats("valence_boundary", &q->valence_boundary, true);
    printf("}\n");
}

static void text_stats(const char *name, const srm_value_stats *s)
{
    printf("%-18s min %-10.4g median %-10.4g mean %-10.4g max %-10.4g (%zu)\n", name, s->min,
           s->median, s->mean, s->max, s->count);
}

static void text_hist(const srm_value_stats *s, int integer)
{
    double w = (s->hist.hi - s->hist.lo) / SRM_HISTOGRAM_BINS;
    for (int i = 0; i < SRM_HISTOGRAM_BINS; i++) {
        if (!s->hist.count[i]) continue;
        if (integer)
            printf("    %2d%s %zu\n", i, i == SRM_HISTOGRAM_BINS - 1 ? "+" : " ", s->hist.count[i]);
        else
            printf("    [%5.2f, %5.2f%s %zu\n", s->hist.lo + i * w, s->hist.lo + (i + 1) * w,
                   i < SRM_HISTOGRAM_BINS - 1 ? ") " : (s->max > s->hist.hi ? "+]" : "] "),
                   s->hist.count[i]);
    }
}

static void print_text(const char *path, const srm_quality_result *q)
{
    printf("%s: %zu faces (%zu degenerate), %zu vertices (%zu interior, %zu boundary)\n", path,
           q->faces, q->degenerate_faces, q->vertices, q->interior_vertices, q->boundary_vertices);
    text_stats("roundness", &q->roundness);
    text_hist(&q->roundness, 0);
    text_stats("area / mean", &q->area);
    text_hist(&q->area, 0);
    text_stats("valence", &q->valence);
    text_stats("valence interior", &q->valence_interior);
    text_hist(&q->valence_interior, 1);
    if (q->boundary_vertices) {
        text_stats("valence boundary", &q->valence_boundary);
        text_hist(&q->valence_boundary, 1);
    }
    printf("regular vertices: %.2f%% of interior (valence 6)", 100 * q->regular_fraction);
    if (q->boundary_vertices)
        printf(", %.2f%% of boundary (valence 4)", 100 * q->regular_boundary_fraction);
    printf("\n");
}

int cmd_quality(int argc, char **argv)
{
    const char *path = NULL, *png = NULL;
    bool json = false, quiet = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return EXIT_OK;
        } else if (!strcmp(a, "--json")) {
            json = true;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = true;
        } else if (!strcmp(a, "--png")) {
            if (i + 1 >= argc) return cli_usage_error(CMD, "--png needs a file name");
            png = argv[++i];
        } else if (a[0] == '-' && a[1] != 0) {
            return cli_usage_error(CMD, "unknown option '%s'", a);
        } else if (!path) {
            path = a;
        } else {
            return cli_usage_error(CMD, "too many arguments ('%s')", a);
        }
    }
    if (!path) return cli_usage_error(CMD, "expected a mesh");
    srm_mesh mesh;
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_status st = srm_load_mesh(path, &mesh, NULL, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    srm_quality_result q;
    st = srm_mesh_quality(&mesh, &q, &err);
    srm_mesh_free(&mesh);
    if (st == SRM_OK && png) st = srm_quality_write_png(&q, png, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    if (json)
        print_json(path, &q);
    else if (!quiet)
        print_text(path, &q);
    return EXIT_OK;
}
