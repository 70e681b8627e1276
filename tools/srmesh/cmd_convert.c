/* srmesh convert IN OUT: reads any supported mesh (or a built-in '@model') and writes it in the
 * format named by OUT's extension. */
#include "cli.h"

#include <string.h>

static void print_help(FILE *f)
{
    fprintf(f,
            "usage: srmesh convert IN OUT [options]\n\n"
            "Reads the mesh IN (a file, or a built-in model such as @icosphere) and writes it to\n"
            "OUT in the format named by OUT's extension:\n"
            "  .obj  Wavefront OBJ (vt when the mesh has texture coordinates, v x y z r g b with\n"
            "        colours)\n"
            "  .off  OFF (COFF/STOFF with colours/texture coordinates)\n"
            "  .ply  PLY, binary little endian unless --ascii (colours as red/green/blue, texture\n"
            "        coordinates as s/t)\n"
            "  .stl  binary STL (float32 positions)\n"
            "Input formats: OBJ, OFF, PLY (ascii, binary little/big endian), STL (ascii, binary;\n"
            "positions are welded). Polygons are fan-triangulated. OUT is written to a temporary\n"
            "file and renamed, so a failure never leaves a partial or damaged file.\n\n"
            "options:\n"
            "  --ascii   write PLY as ascii (default: binary little endian)\n"
            "  --quiet   print nothing but errors\n"
            "  --help    show this help\n\n"
            "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n");
}

static void print_notes(const char *in, const srm_read_report *rep)
{
    if (rep->polygons_triangulated)
        fprintf(stderr, "srmesh convert: note: %s: %zu polygons were fan-triangulated\n", in,
                rep->polygons_triangulated);
    if (rep->welded_vertices)
        fprintf(stderr, "srmesh convert: note: %s: %zu duplicate STL corners were welded\n", in,
                rep->welded_vertices);
    if (rep->texcoords_dropped)
        fprintf(stderr,
                "srmesh convert: note: %s: texture coordinates dropped (%zu vertices have "
                "several or missing vt)\n",
                in, rep->texcoords_dropped);
}

int cmd_convert(int argc, char **argv)
{
    const char *paths[2] = {NULL, NULL};
    int npaths = 0;
    bool quiet = false;
    srm_write_options wopt;
    srm_write_options_default(&wopt);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            print_help(stdout);
            return EXIT_OK;
        } else if (!strcmp(a, "--ascii")) {
            wopt.ascii = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = true;
        } else if (a[0] == '-' && a[1] != 0) {
            return cli_usage_error("convert", "unknown option '%s'", a);
        } else if (npaths < 2) {
            paths[npaths++] = a;
        } else {
            return cli_usage_error("convert", "too many arguments ('%s')", a);
        }
    }
    if (npaths != 2) return cli_usage_error("convert", "expected IN and OUT");
    if (srm_format_from_path(paths[1]) == SRM_FORMAT_AUTO)
        return cli_usage_error("convert", "cannot tell the format of '%s' (use .obj, .off, "
                                          ".ply or .stl)",
                               paths[1]);
    srm_mesh mesh;
    srm_read_report rep;
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_status st = srm_load_mesh(paths[0], &mesh, &rep, &err);
    if (st != SRM_OK) {
        cli_report("convert", st, &err);
        return EXIT_FAILURE_INPUT;
    }
    if (!quiet) print_notes(paths[0], &rep);
    st = srm_write_mesh(paths[1], &mesh, &wopt, &err);
    if (st != SRM_OK) {
        cli_report("convert", st, &err);
        srm_mesh_free(&mesh);
        return EXIT_FAILURE_INPUT;
    }
    if (!quiet)
        printf("%s: %zu vertices, %zu triangles%s%s\n", paths[1], mesh.vertex_count,
               mesh.face_count, mesh.texcoords ? ", texture coordinates" : "",
               mesh.colors ? ", colours" : "");
    srm_mesh_free(&mesh);
    return EXIT_OK;
}
