/* srmesh render: draws a mesh into a PNG with the library's software rasterizer (srm_render,
 * issue 11), optionally coloured by per-vertex colours, valence, or distance to a reference
 * surface (via the closest-point BVH of core/bvh.h), with a checker texture or another
 * mesh's edges on top. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/bvh.h"

static const char *const CMD = "render";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: srmesh render MESH -o FILE.png [options]\n\n"
            "Draws MESH (a file or a built-in '@model') into a PNG picture: orthographic view\n"
            "fitted to the bounding box, Lambert shading with a headlight, white background,\n"
            "2x2 supersampling.\n\n"
            "options:\n"
            "  -o, --output FILE.png  the picture to write (required)\n"
            "  --size WxH             image size in pixels (default 1024x1024)\n"
            "  --view NAME            front|back|left|right|top|bottom|iso (default front)\n"
            "  --azimuth DEG          view direction around the vertical axis (default 0 = front,\n"
            "                         90 = right)\n"
            "  --elevation DEG        view direction above the horizon (default 0; 90 = top)\n"
            "  --grid                 four views in one image: front, right, top, iso\n"
            "  --color MODE           shade (default): grey;\n"
            "                         tiles: the mesh's per-vertex colours (PLY red/green/blue)\n"
            "                         as labels: crisp regions, each point takes its face's\n"
            "                         nearest corner's colour (e.g. chartify --tiles);\n"
            "                         vertex: the same colours interpolated smoothly;\n"
            "                         valence: 6 (boundary 4) grey, <=4 blue, 5 cyan, 7 orange,\n"
            "                         >=8 red, with a legend;\n"
            "                         distance: distance of each vertex to --reference, with a\n"
            "                         colour bar\n"
            "  --reference MESH       the reference surface of --color distance\n"
            "  --range MAX            distance colour bar from 0 to MAX (default: the largest)\n"
            "  --texture NAME         none (default) or checker: a checkerboard of the mesh's\n"
            "                         texture coordinates (shows a parameterization)\n"
            "  --checker-scale S      checker squares per unit of texture coordinate (default:\n"
            "                         6 across the larger extent of the texture coordinates)\n"
            "  --wireframe            draw the mesh's edges\n"
            "  --overlay MESH2        draw MESH2's edges (red) over the picture, e.g. a base mesh;\n"
            "                         they follow the surface (split and moved to closest points)\n"
            "  --overlay-straight     draw the overlay's edges as straight segments instead\n"
            "  --overlay-color R,G,B  colour of the overlay's edges, 0..255 each (default black\n"
            "                         with --color tiles, else red 230,30,25)\n"
            "  --flat                 flat shading (default: smooth, with vertex normals)\n"
            "  --crease DEG           smooth shading keeps edges sharper than DEG degrees sharp\n"
            "                         (default 60; 180 blends everything)\n"
            "  --line-width PX        width of drawn edges in pixels (default 1; overlay: twice)\n"
            "  --supersample N        samples per pixel side, 1..4 (default 2)\n"
            "  --no-legend            no legend or colour bar\n"
            "  -q, --quiet            no message on success\n"
            "  -h, --help             this help\n\n"
            "Exit codes: 0 success, 1 bad input or failure, 2 bad usage.\n");
}

typedef struct render_args {
    const char *input, *output, *reference, *overlay;
    const char *color, *texture;
    double range;
    int quiet, overlay_color_given;
    srm_render_options opt;
} render_args;

static int parse_size(const char *text, int *w, int *h)
{
    char *end;
    long a = strtol(text, &end, 10);
    if (end == text || (*end != 'x' && *end != 'X')) return 0;
    const char *rest = end + 1;
    long b = strtol(rest, &end, 10);
    if (end == rest || *end || a < 1 || b < 1 || a > 16384 || b > 16384) return 0;
    *w = (int)a;
    *h = (int)b;
    return 1;
}

static int parse_rgb(const char *text, uint8_t rgb[3])
{
    const char *p = text;
    for (int c = 0; c < 3; c++) {
        char *end;
        long v = strtol(p, &end, 10);
        if (end == p || v < 0 || v > 255 || *end != (c < 2 ? ',' : '\0')) return 0;
        rgb[c] = (uint8_t)v;
        p = end + 1;
    }
    return 1;
}

/* Value of an option given as "--name VALUE" or "--name=VALUE"; NULL when argv[*i] is not
 * that option. Sets *missing when the value is absent. */
static const char *option_value(int argc, char **argv, int *i, const char *name, int *missing)
{
    size_t n = strlen(name);
    const char *a = argv[*i];
    if (strncmp(a, name, n)) return NULL;
    if (a[n] == '=') return a + n + 1;
    if (a[n]) return NULL;
    if (*i + 1 >= argc) {
        *missing = 1;
        return NULL;
    }
    return argv[++*i];
}

static int parse_number(const char *name, const char *text, double lo, double hi, double *out)
{
    if (!cli_parse_double(text, out) || *out < lo || *out > hi) {
        cli_usage_error(CMD, "%s: '%s' is not a number in [%g, %g]", name, text, lo, hi);
        return 0;
    }
    return 1;
}

/* Returns -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, render_args *a)
{
    srm_render_options_default(&a->opt);
    a->color = "shade";
    a->texture = "none";
    int view_given = 0, angle_given = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *v;
        int missing = 0;
        double x;
        if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) {
            usage(stdout);
            return EXIT_OK;
        } else if (!strcmp(arg, "--grid")) {
            a->opt.grid = 1;
        } else if (!strcmp(arg, "--wireframe")) {
            a->opt.wireframe = 1;
        } else if (!strcmp(arg, "--flat")) {
            a->opt.flat = 1;
        } else if (!strcmp(arg, "--overlay-straight")) {
            a->opt.overlay_snap = 0;
        } else if (!strcmp(arg, "--no-legend")) {
            a->opt.legend = 0;
        } else if (!strcmp(arg, "-q") || !strcmp(arg, "--quiet")) {
            a->quiet = 1;
        } else if ((v = option_value(argc, argv, &i, "-o", &missing)) ||
                   (v = option_value(argc, argv, &i, "--output", &missing))) {
            a->output = v;
        } else if ((v = option_value(argc, argv, &i, "--size", &missing))) {
            if (!parse_size(v, &a->opt.width, &a->opt.height))
                return cli_usage_error(CMD, "--size: '%s' is not WxH (1..16384 each)", v);
        } else if ((v = option_value(argc, argv, &i, "--view", &missing))) {
            if (!srm_render_view_angles(v, &a->opt.azimuth, &a->opt.elevation))
                return cli_usage_error(
                    CMD, "--view: '%s' is not front, back, left, right, top, bottom or iso", v);
            view_given = 1;
        } else if ((v = option_value(argc, argv, &i, "--azimuth", &missing))) {
            if (!parse_number("--azimuth", v, -3600, 3600, &a->opt.azimuth)) return EXIT_USAGE;
            angle_given = 1;
        } else if ((v = option_value(argc, argv, &i, "--elevation", &missing))) {
            if (!parse_number("--elevation", v, -90, 90, &a->opt.elevation)) return EXIT_USAGE;
            angle_given = 1;
        } else if ((v = option_value(argc, argv, &i, "--color", &missing))) {
            a->color = v;
        } else if ((v = option_value(argc, argv, &i, "--reference", &missing))) {
            a->reference = v;
        } else if ((v = option_value(argc, argv, &i, "--range", &missing))) {
            if (!parse_number("--range", v, 1e-300, 1e300, &a->range)) return EXIT_USAGE;
        } else if ((v = option_value(argc, argv, &i, "--texture", &missing))) {
            a->texture = v;
        } else if ((v = option_value(argc, argv, &i, "--checker-scale", &missing))) {
            if (!parse_number("--checker-scale", v, 1e-6, 1e6, &a->opt.checker_scale))
                return EXIT_USAGE;
        } else if ((v = option_value(argc, argv, &i, "--overlay-color", &missing))) {
            if (!parse_rgb(v, a->opt.overlay_color))
                return cli_usage_error(CMD, "--overlay-color: '%s' is not R,G,B (0..255 each)", v);
            a->overlay_color_given = 1;
        } else if ((v = option_value(argc, argv, &i, "--overlay", &missing))) {
            a->overlay = v;
        } else if ((v = option_value(argc, argv, &i, "--crease", &missing))) {
            if (!parse_number("--crease", v, 0, 180, &a->opt.crease_angle)) return EXIT_USAGE;
        } else if ((v = option_value(argc, argv, &i, "--line-width", &missing))) {
            if (!parse_number("--line-width", v, 0.05, 100, &a->opt.line_width)) return EXIT_USAGE;
        } else if ((v = option_value(argc, argv, &i, "--supersample", &missing))) {
            if (!parse_number("--supersample", v, 1, 4, &x) || x != floor(x))
                return cli_usage_error(CMD, "--supersample: '%s' is not 1, 2, 3 or 4", v);
            a->opt.supersample = (int)x;
        } else if (missing) {
            return cli_usage_error(CMD, "%s needs a value", arg);
        } else if (arg[0] == '-' && arg[1]) {
            return cli_usage_error(CMD, "unknown option '%s'", arg);
        } else if (!a->input) {
            a->input = arg;
        } else {
            return cli_usage_error(CMD, "unexpected argument '%s' (one MESH only)", arg);
        }
        if (missing) return cli_usage_error(CMD, "%s needs a value", arg);
    }
    if (!a->input) return cli_usage_error(CMD, "no MESH given");
    if (!a->output) return cli_usage_error(CMD, "no output given (-o FILE.png)");
    if (view_given && angle_given)
        return cli_usage_error(CMD, "give either --view or --azimuth/--elevation, not both");
    if (!strcmp(a->color, "shade"))
        a->opt.color = SRM_RENDER_SHADE;
    else if (!strcmp(a->color, "tiles"))
        a->opt.color = SRM_RENDER_TILES;
    else if (!strcmp(a->color, "vertex"))
        a->opt.color = SRM_RENDER_VERTEX;
    else if (!strcmp(a->color, "valence"))
        a->opt.color = SRM_RENDER_VALENCE;
    else if (!strcmp(a->color, "distance"))
        a->opt.color = SRM_RENDER_SCALAR;
    else
        return cli_usage_error(
            CMD, "--color: '%s' is not shade, tiles, vertex, valence or distance", a->color);
    if (!a->overlay_color_given && a->opt.color == SRM_RENDER_TILES)
        a->opt.overlay_color[0] = a->opt.overlay_color[1] = a->opt.overlay_color[2] = 0;
    if (a->opt.color == SRM_RENDER_SCALAR && !a->reference)
        return cli_usage_error(CMD, "--color distance needs --reference MESH");
    if (a->reference && a->opt.color != SRM_RENDER_SCALAR)
        return cli_usage_error(CMD, "--reference is only used with --color distance");
    if (!strcmp(a->texture, "checker"))
        a->opt.texture = SRM_TEXTURE_CHECKER;
    else if (strcmp(a->texture, "none"))
        return cli_usage_error(CMD, "--texture: '%s' is not none or checker", a->texture);
    return -1;
}

/* Unsigned distance of every vertex of mesh to the reference surface. */
static srm_status vertex_distances(const srm_mesh *mesh, const srm_mesh *ref, double *dist,
                                   srm_error *err)
{
    srm_bvh3 bvh;
    srm_status st = srm_bvh3_build(&bvh, ref->positions, ref->vertex_count, ref->triangles,
                                   ref->face_count, NULL, 0, err);
    if (st != SRM_OK) return st;
    long long n = (long long)mesh->vertex_count;
    int missed = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(| : missed)
    for (long long v = 0; v < n; v++) {
        srm_bvh3_hit hit;
        if (srm_bvh3_closest(&bvh, mesh->positions + 3 * v, INFINITY, &hit))
            dist[v] = sqrt(hit.dist2);
        else
            missed = 1;
    }
    srm_bvh3_free(&bvh);
    if (missed)
        return srm_fail(err, SRM_ERR_INVALID, "the reference mesh has no faces to measure to");
    return SRM_OK;
}

static int load(const char *spec, srm_mesh *m)
{
    srm_error err;
    srm_status st = srm_load_mesh(spec, m, NULL, &err);
    if (st != SRM_OK) {
        cli_report(CMD, st, &err);
        return 0;
    }
    return 1;
}

static int run(render_args *a, srm_mesh *mesh, srm_mesh *ref, srm_mesh *overlay, double **dist)
{
    srm_error err;
    srm_status st;
    if (!load(a->input, mesh)) return EXIT_FAILURE_INPUT;
    if ((a->opt.color == SRM_RENDER_VERTEX || a->opt.color == SRM_RENDER_TILES) &&
        !mesh->colors) {
        cli_error(CMD, "%s has no per-vertex colours for --color %s (e.g. a PLY with "
                       "red/green/blue, as written by chartify --tiles)", a->input, a->color);
        return EXIT_FAILURE_INPUT;
    }
    if (a->opt.texture == SRM_TEXTURE_CHECKER && !mesh->texcoords) {
        cli_error(CMD, "%s has no texture coordinates for --texture checker", a->input);
        return EXIT_FAILURE_INPUT;
    }
    if (a->opt.color == SRM_RENDER_SCALAR) {
        if (!load(a->reference, ref)) return EXIT_FAILURE_INPUT;
        *dist = malloc((mesh->vertex_count + 1) * sizeof **dist);
        if (!*dist) {
            cli_error(CMD, "out of memory");
            return EXIT_FAILURE_INPUT;
        }
        if ((st = vertex_distances(mesh, ref, *dist, &err)) != SRM_OK) {
            cli_report(CMD, st, &err);
            return EXIT_FAILURE_INPUT;
        }
        a->opt.scalars = *dist;
        a->opt.scalar_label = "distance";
        if (a->range > 0) a->opt.scalar_max = a->range;
    }
    if (a->overlay) {
        if (!load(a->overlay, overlay)) return EXIT_FAILURE_INPUT;
        a->opt.overlay = overlay;
    }
    srm_image img;
    if ((st = srm_render(mesh, &a->opt, &img, &err)) != SRM_OK ||
        (st = srm_image_write_png(&img, a->output, &err)) != SRM_OK) {
        srm_image_free(&img);
        cli_report(CMD, st, &err);
        return EXIT_FAILURE_INPUT;
    }
    if (!a->quiet) fprintf(stderr, "wrote %s (%dx%d)\n", a->output, img.width, img.height);
    srm_image_free(&img);
    return EXIT_OK;
}

int cmd_render(int argc, char **argv)
{
    render_args a = {0};
    int code = parse_args(argc, argv, &a);
    if (code >= 0) return code;
    srm_mesh mesh = {0}, ref = {0}, overlay = {0};
    double *dist = NULL;
    code = run(&a, &mesh, &ref, &overlay, &dist);
    free(dist);
    srm_mesh_free(&mesh);
    srm_mesh_free(&ref);
    srm_mesh_free(&overlay);
    return code;
}
