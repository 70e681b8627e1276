/* srmesh info MESH [--json]: counts, topology (components, boundary loops, Euler characteristic,
 * genus), orientation, bounding box and every validation finding of srm_mesh_analyze. */
#include "cli.h"

#include <math.h>
#include <string.h>
#include <time.h>

static const char *const CMD = "info";

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: srmesh info MESH [--json] [--timing]\n\n"
        "Reads MESH (OBJ, OFF, PLY, STL, or a built-in '@model', see 'srmesh --help') and prints\n"
        "its counts, connected components, boundary loops, Euler characteristic V - E + F (used\n"
        "vertices only), genus (for a single manifold component; per component otherwise),\n"
        "orientation (signed volume; only indicative for open meshes), bounding box and every\n"
        "validation finding: non-manifold edges and vertices, inconsistent orientation,\n"
        "degenerate faces (repeated index, or height below 1e-12 of the longest edge), duplicate\n"
        "faces, unreferenced and non-finite vertices, coincident positions. Nothing is changed.\n\n"
        "options:\n"
        "  --json        print the result as one JSON object\n"
        "  --timing      print the read and analysis times on stderr\n"
        "  -h, --help    this help\n\n"
        "Exit codes: 0 success (whatever the findings), 1 the mesh cannot be read, 2 bad usage.\n");
}

static void json_double(double x)
{
    if (isfinite(x))
        printf("%.17g", x);
    else
        printf("null");
}

static void json_vec3(const double *v)
{
    printf("[");
    for (int k = 0; k < 3; k++) {
        if (k) printf(", ");
        json_double(v[k]);
    }
    printf("]");
}

static const char *json_bool(int b)
{
    return b ? "true" : "false";
}

static void json_components(const srm_mesh_report *r)
{
    printf("  \"component_genus\": [");
    for (size_t c = 0; c < r->component_count; c++) {
        if (c) printf(", ");
        if (r->components[c].genus_defined)
            printf("%ld", r->components[c].genus);
        else
            printf("null");
    }
    printf("],\n  \"component_faces\": [");
    for (size_t c = 0; c < r->component_count; c++)
        printf("%s%zu", c ? ", " : "", r->components[c].face_count);
    printf("],\n  \"component_euler\": [");
    for (size_t c = 0; c < r->component_count; c++)
        printf("%s%ld", c ? ", " : "", r->components[c].euler);
    printf("],\n  \"component_boundary_loops\": [");
    for (size_t c = 0; c < r->component_count; c++)
        printf("%s%zu", c ? ", " : "", r->components[c].boundary_loop_count);
    printf("],\n");
}

static void print_json(const char *spec, const srm_read_report *rr, const srm_mesh_report *r)
{
    printf("{\n  \"mesh\": ");
    cli_json_string(stdout, spec);
    printf(",\n  \"format\": ");
    cli_json_string(stdout, spec[0] == '@' ? "builtin" : srm_format_name(rr->format));
    printf(",\n  \"bytes\": %zu,\n", rr->bytes);
    printf("  \"vertices\": %zu,\n  \"used_vertices\": %zu,\n  \"faces\": %zu,\n  \"edges\": %zu,\n"
           "  \"boundary_edges\": %zu,\n  \"components\": %zu,\n  \"boundary_loops\": %zu,\n"
           "  \"euler\": %ld,\n  \"genus\": ",
           r->vertex_count, r->used_vertex_count, r->face_count, r->edge_count,
           r->boundary_edge_count, r->component_count, r->boundary_loop_count, r->euler);
    if (r->genus_defined)
        printf("%ld,\n", r->genus);
    else
        printf("null,\n");
    json_components(r);
    printf(
        "  \"manifold\": %s,\n  \"closed\": %s,\n  \"oriented\": %s,\n  \"orientation\": \"%s\",\n"
        "  \"signed_volume\": ",
        json_bool(r->manifold), json_bool(r->closed), json_bool(r->oriented),
        srm_orientation_str(r->orientation));
    json_double(r->signed_volume);
    printf(",\n  \"non_manifold_edges\": %zu,\n  \"non_manifold_vertices\": %zu,\n"
           "  \"inconsistent_edges\": %zu,\n  \"degenerate_faces\": %zu,\n"
           "  \"repeated_index_faces\": %zu,\n  \"duplicate_faces\": %zu,\n"
           "  \"unreferenced_vertices\": %zu,\n  \"nonfinite_vertices\": %zu,\n"
           "  \"invalid_faces\": %zu,\n  \"coincident_vertices\": %zu,\n",
           r->non_manifold_edge_count, r->non_manifold_vertex_count, r->inconsistent_edge_count,
           r->degenerate_face_count, r->repeated_index_face_count, r->duplicate_face_count,
           r->unreferenced_vertex_count, r->nonfinite_vertex_count, r->invalid_face_count,
           r->coincident_vertex_count);
    printf("  \"bbox_min\": ");
    json_vec3(r->bbox_min);
    printf(",\n  \"bbox_max\": ");
    json_vec3(r->bbox_max);
    printf(",\n  \"bbox_diagonal\": ");
    json_double(r->bbox_diagonal);
    printf(",\n  \"mean_edge_length\": ");
    json_double(r->mean_edge_length);
    printf(",\n  \"polygons_triangulated\": %zu,\n  \"welded_vertices\": %zu\n}\n",
           rr->polygons_triangulated, rr->welded_vertices);
}

static void print_genus(const srm_mesh_report *r)
{
    if (r->genus_defined) {
        printf("genus                %ld\n", r->genus);
        return;
    }
    if (r->component_count == 1 || r->component_count == 0) {
        printf("genus                undefined (%s)\n",
               r->component_count ? "not a consistently oriented manifold" : "no faces");
        return;
    }
    printf("genus                per component, largest first:");
    size_t shown = r->component_count < 12 ? r->component_count : 12;
    for (size_t c = 0; c < shown; c++) {
        if (r->components[c].genus_defined)
            printf(" %ld", r->components[c].genus);
        else
            printf(" -");
    }
    printf("%s\n", shown < r->component_count ? " ..." : "");
}

static void print_counts(const char *spec, const srm_read_report *rr, const srm_mesh_report *r)
{
    if (spec[0] == '@')
        printf("%s: built-in model\n", spec);
    else
        printf("%s: %s, %zu bytes%s\n", spec, srm_format_name(rr->format), rr->bytes,
               rr->binary ? " (binary)" : "");
    printf("vertices             %zu (%zu used)\n", r->vertex_count, r->used_vertex_count);
    printf("faces                %zu\n", r->face_count);
    printf("edges                %zu (%zu on the boundary)\n", r->edge_count,
           r->boundary_edge_count);
    printf("components           %zu", r->component_count);
    if (r->component_count > 1)
        printf(" (largest: %zu vertices, %zu faces)", r->components[0].vertex_count,
               r->components[0].face_count);
    printf("\nboundary loops       %zu\n", r->boundary_loop_count);
    printf("Euler characteristic %ld\n", r->euler);
    print_genus(r);
    printf("orientation          %s (signed volume %.6g%s)\n", srm_orientation_str(r->orientation),
           r->signed_volume, r->orientation == SRM_ORIENTATION_OPEN ? ", only indicative" : "");
    printf("bounding box         [%.6g, %.6g, %.6g] - [%.6g, %.6g, %.6g]\n", r->bbox_min[0],
           r->bbox_min[1], r->bbox_min[2], r->bbox_max[0], r->bbox_max[1], r->bbox_max[2]);
    printf("diagonal             %.6g (mean edge length %.6g)\n", r->bbox_diagonal,
           r->mean_edge_length);
}

/* One line per finding; returns how many were printed. */
static int print_findings(const srm_read_report *rr, const srm_mesh_report *r)
{
    int n = 0;
    printf("findings:\n");
#define FINDING(...) (n++, printf("  - " __VA_ARGS__), printf("\n"))
    if (r->invalid_face_count)
        FINDING("%zu faces refer to a vertex index out of range (e.g. face %u)",
                r->invalid_face_count, r->example_invalid_face);
    if (r->non_manifold_edge_count)
        FINDING("%zu non-manifold edges with more than 2 faces (e.g. edge %u-%u)",
                r->non_manifold_edge_count, r->example_non_manifold_edge[0],
                r->example_non_manifold_edge[1]);
    if (r->non_manifold_vertex_count)
        FINDING(
            "%zu non-manifold (pinched) vertices whose faces form several fans (e.g. vertex %u)",
            r->non_manifold_vertex_count, r->example_non_manifold_vertex);
    if (r->inconsistent_edge_count)
        FINDING("%zu edges with inconsistent orientation: both faces run them the same way (e.g. "
                "%u->%u)",
                r->inconsistent_edge_count, r->example_inconsistent_edge[0],
                r->example_inconsistent_edge[1]);
    if (r->degenerate_face_count)
        FINDING("%zu degenerate faces: %zu repeat a vertex, %zu have zero area (e.g. face %u)",
                r->degenerate_face_count, r->repeated_index_face_count,
                r->degenerate_face_count - r->repeated_index_face_count,
                r->example_degenerate_face);
    if (r->duplicate_face_count)
        FINDING("%zu duplicate faces with the vertices of an earlier face (e.g. face %u)",
                r->duplicate_face_count, r->example_duplicate_face);
    if (r->unreferenced_vertex_count)
        FINDING("%zu unreferenced vertices, used by no face (e.g. vertex %u)",
                r->unreferenced_vertex_count, r->example_unreferenced_vertex);
    if (r->nonfinite_vertex_count)
        FINDING("%zu vertices with a NaN or infinite coordinate (e.g. vertex %u)",
                r->nonfinite_vertex_count, r->example_nonfinite_vertex);
    if (r->coincident_vertex_count)
        FINDING("%zu vertices repeat the exact position of another vertex (vertices - distinct "
                "positions)",
                r->coincident_vertex_count);
    if (r->component_count > 1) FINDING("%zu connected components", r->component_count);
    if (r->orientation == SRM_ORIENTATION_IN)
        FINDING("closed and wound inward (negative signed volume); cleaning flips it outward");
    if (rr->polygons_triangulated)
        FINDING("%zu polygons were fan-triangulated on reading", rr->polygons_triangulated);
    if (rr->welded_vertices)
        FINDING("%zu STL corners were welded into shared vertices on reading", rr->welded_vertices);
    if (rr->texcoords_dropped)
        FINDING("texture coordinates were not read (%zu vertices with several or missing vt)",
                rr->texcoords_dropped);
#undef FINDING
    if (!n)
        printf("  none: a manifold, consistently oriented mesh without degenerate or duplicate "
               "faces\n");
    return n;
}

static double clock_seconds(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct stamp {
    double wall, cpu;
} stamp;

/* Wall and process CPU time: on a shared machine the CPU time is the steadier measure. */
static stamp now(void)
{
    return (stamp){clock_seconds(CLOCK_MONOTONIC), clock_seconds(CLOCK_PROCESS_CPUTIME_ID)};
}

int cmd_info(int argc, char **argv)
{
    const char *spec = NULL;
    bool json = false, timing = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return EXIT_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = true;
        } else if (!strcmp(argv[i], "--timing")) {
            timing = true;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage_error(CMD, "unknown option '%s'", argv[i]);
        } else if (spec) {
            return cli_usage_error(CMD, "one MESH only (got '%s' and '%s')", spec, argv[i]);
        } else {
            spec = argv[i];
        }
    }
    if (!spec) return cli_usage_error(CMD, "missing MESH");
    srm_mesh mesh;
    srm_read_report rr;
    srm_mesh_report r;
    srm_error err;
    memset(&err, 0, sizeof err);
    stamp t0 = now();
    srm_status st = srm_load_mesh(spec, &mesh, &rr, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    stamp t1 = now();
    st = srm_mesh_analyze(&mesh, &r, &err);
    stamp t2 = now();
    srm_mesh_free(&mesh);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    if (json) {
        print_json(spec, &rr, &r);
    } else {
        print_counts(spec, &rr, &r);
        print_findings(&rr, &r);
    }
    if (timing)
        fprintf(stderr, "srmesh info: read %.3f s (cpu %.3f s), analysis %.3f s (cpu %.3f s)\n",
                t1.wall - t0.wall, t1.cpu - t0.cpu, t2.wall - t1.wall, t2.cpu - t1.cpu);
    srm_mesh_report_free(&r);
    return EXIT_OK;
}
