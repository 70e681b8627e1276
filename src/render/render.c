/* srm_render: pictures of a mesh without any viewer (issue 11). Validates the inputs, derives
 * per-vertex data once (normals, base colours), renders one view or a 2x2 grid of views
 * (camera.c, raster.c, shade.c) and adds the legend (legend.c). Threads work on bands of
 * rows; every band sees the same faces in the same order, so the output is deterministic. */
#include "render/render.h"

#include <math.h>
#include <string.h>

#include "core/font.h"
#include "core/png.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define MAX_SIDE 16384
#define MAX_SAMPLES 268435456.0 /* 2^28 samples: 2.4 GB of sample buffers */
#define WIRE_BIAS 1e-3 /* own-edge depth tolerance, relative to the bounding-box diagonal */
#define AUTO_CHECKER 6.0 /* checker squares across the texture coordinates by default */
#define OVERLAY_PIECES 256.0 /* snapped overlay edges: pieces at most diagonal / this long */

void srm_render_options_default(srm_render_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->width = 1024;
    opt->height = 1024;
    opt->line_width = 1.0;
    opt->crease_angle = 60.0;
    opt->color = SRM_RENDER_SHADE;
    opt->texture = SRM_TEXTURE_NONE;
    opt->checker_scale = 0.0;
    opt->overlay_snap = 1;
    opt->overlay_color[0] = 230;
    opt->overlay_color[1] = 30;
    opt->overlay_color[2] = 25;
    opt->overlay_bias = 0.003;
    opt->supersample = 2;
    opt->legend = 1;
}

int srm_render_view_angles(const char *name, double *azimuth, double *elevation)
{
    static const struct {
        const char *name;
        double az, el;
    } views[] = {{"front", 0, 0},   {"back", 180, 0},  {"left", -90, 0},
                 {"right", 90, 0},  {"top", 0, 90},    {"bottom", 0, -90},
                 {"iso", 45, 35.264389682754654}}; /* atan(1/sqrt 2): the cube's diagonal */
    for (size_t i = 0; i < sizeof views / sizeof views[0]; i++)
        if (!strcmp(name, views[i].name)) {
            *azimuth = views[i].az;
            *elevation = views[i].el;
            return 1;
        }
    return 0;
}

void srm_image_free(srm_image *image)
{
    if (!image) return;
    srm_free(image->rgb);
    image->rgb = NULL;
    image->width = image->height = 0;
}

srm_status srm_image_write_png(const srm_image *image, const char *path, srm_error *err)
{
    if (!image || !image->rgb || image->width <= 0 || image->height <= 0)
        return srm_fail(err, SRM_ERR_INVALID, "cannot write an empty image to '%s'", path);
    return srm_png_write(path, image->width, image->height, image->rgb, err);
}

/* ---- validation ---------------------------------------------------------------------- */

static srm_status check_mesh(const srm_mesh *m, const char *what, srm_error *err)
{
    if (m->vertex_count > UINT32_MAX)
        return srm_fail(err, SRM_ERR_INVALID, "%s has too many vertices to render", what);
    if ((m->face_count && !m->triangles) || (m->vertex_count && !m->positions))
        return srm_fail(err, SRM_ERR_INVALID, "%s has no position or triangle array", what);
    for (size_t i = 0; i < 3 * m->face_count; i++)
        if (m->triangles[i] >= m->vertex_count)
            return srm_fail(err, SRM_ERR_INVALID,
                            "%s: face %zu uses vertex %u, but there are only %zu vertices", what,
                            i / 3, m->triangles[i], m->vertex_count);
    for (size_t i = 0; i < 3 * m->vertex_count; i++)
        if (!isfinite(m->positions[i]))
            return srm_fail(err, SRM_ERR_INVALID, "%s: vertex %zu has a non-finite coordinate",
                            what, i / 3);
    return SRM_OK;
}

static srm_status check_options(const srm_mesh *m, const srm_render_options *o, srm_error *err)
{
    if (o->width < 1 || o->height < 1 || o->width > MAX_SIDE || o->height > MAX_SIDE)
        return srm_fail(err, SRM_ERR_INVALID, "image size %dx%d is outside 1..%d", o->width,
                        o->height, MAX_SIDE);
    if (o->grid && (o->width < 2 || o->height < 2))
        return srm_fail(err, SRM_ERR_INVALID, "a grid of views needs at least 2x2 pixels");
    if (o->supersample < 1 || o->supersample > 4)
        return srm_fail(err, SRM_ERR_INVALID, "supersampling %d is outside 1..4", o->supersample);
    double samples = (double)o->width * o->height * o->supersample * o->supersample;
    if (samples > MAX_SAMPLES)
        return srm_fail(err, SRM_ERR_INVALID,
                        "%dx%d pixels with %dx%d supersampling is more than %.0f samples; "
                        "lower the size or the supersampling",
                        o->width, o->height, o->supersample, o->supersample, MAX_SAMPLES);
    if (!(o->crease_angle >= 0 && o->crease_angle <= 180))
        return srm_fail(err, SRM_ERR_INVALID, "crease angle %g is outside [0, 180] degrees",
                        o->crease_angle);
    if (!(o->line_width > 0 && o->line_width <= 100))
        return srm_fail(err, SRM_ERR_INVALID, "line width %g is outside (0, 100]", o->line_width);
    if (!isfinite(o->azimuth) || !isfinite(o->elevation))
        return srm_fail(err, SRM_ERR_INVALID, "view angles must be finite");
    if (!(o->overlay_bias >= 0 && o->overlay_bias <= 1))
        return srm_fail(err, SRM_ERR_INVALID, "overlay bias %g is outside [0, 1]", o->overlay_bias);
    if (o->color < SRM_RENDER_SHADE || o->color > SRM_RENDER_TILES)
        return srm_fail(err, SRM_ERR_INVALID, "unknown colour mode %d", (int)o->color);
    if ((o->color == SRM_RENDER_VERTEX || o->color == SRM_RENDER_TILES) && !m->colors &&
        m->vertex_count)
        return srm_fail(err, SRM_ERR_INVALID,
                        "colour modes 'vertex' and 'tiles' need a mesh with per-vertex colours "
                        "(e.g. a PLY with red/green/blue)");
    if (o->color == SRM_RENDER_SCALAR && !o->scalars && m->vertex_count)
        return srm_fail(err, SRM_ERR_INVALID, "colour mode 'scalar' needs per-vertex scalars");
    if (o->color == SRM_RENDER_SCALAR)
        for (size_t v = 0; v < m->vertex_count; v++)
            if (isnan(o->scalars[v]))
                return srm_fail(err, SRM_ERR_INVALID, "scalar of vertex %zu is NaN", v);
    if (o->texture != SRM_TEXTURE_NONE && o->texture != SRM_TEXTURE_CHECKER)
        return srm_fail(err, SRM_ERR_INVALID, "unknown texture %d", (int)o->texture);
    if (o->texture == SRM_TEXTURE_CHECKER && !m->texcoords && m->vertex_count)
        return srm_fail(err, SRM_ERR_INVALID,
                        "the checker texture needs a mesh with texture coordinates");
    if (o->texture == SRM_TEXTURE_CHECKER && !(o->checker_scale >= 0 && isfinite(o->checker_scale)))
        return srm_fail(err, SRM_ERR_INVALID, "checker scale %g must be positive (or 0: auto)",
                        o->checker_scale);
    if (o->scalar_min > o->scalar_max || !isfinite(o->scalar_min) || !isfinite(o->scalar_max))
        return srm_fail(err, SRM_ERR_INVALID, "scalar range [%g, %g] is empty", o->scalar_min,
                        o->scalar_max);
    return SRM_OK;
}

/* ---- per-vertex data shared by the views ----------------------------------------------- */

typedef struct render_ctx {
    const srm_mesh *mesh;
    const srm_render_options *opt;
    double lo[3], hi[3], diagonal;
    srm_normals normals; /* smooth shading */
    float *vertex_rgb; /* all modes but scalar */
    double scalar_min, scalar_max;
    double *screen, *overlay_screen;
    srm_polylines overlay_lines;
    double checker_scale;
    uint8_t *owned; /* wireframe: which face draws which edge */
} render_ctx;

static void bounding_box(const srm_mesh *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    for (size_t i = 0; i < 3 * m->face_count; i++) {
        const double *p = m->positions + 3 * (size_t)m->triangles[i];
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], p[k]);
            hi[k] = fmax(hi[k], p[k]);
        }
    }
    if (!(lo[0] <= hi[0]))
        for (int k = 0; k < 3; k++) lo[k] = hi[k] = 0; /* no faces: nothing to see */
}

static srm_status vertex_colors(render_ctx *ctx, srm_error *err)
{
    const srm_mesh *m = ctx->mesh;
    size_t n = m->vertex_count;
    ctx->vertex_rgb = srm_alloc_array(3 * n + 1, sizeof *ctx->vertex_rgb);
    if (!ctx->vertex_rgb) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for colours");
    if (ctx->opt->color == SRM_RENDER_VERTEX || ctx->opt->color == SRM_RENDER_TILES) {
        for (size_t i = 0; i < 3 * n; i++) ctx->vertex_rgb[i] = m->colors[i] / 255.0f;
    } else if (ctx->opt->color == SRM_RENDER_VALENCE) {
        uint32_t *valence = srm_alloc_array(n + 1, sizeof *valence);
        uint8_t *boundary = srm_alloc(n + 1);
        srm_status st = valence && boundary
                            ? srm_vertex_valence(m, valence, boundary, err)
                            : srm_fail(err, SRM_ERR_NOMEM, "out of memory for valences");
        for (size_t v = 0; st == SRM_OK && v < n; v++)
            srm_valence_color(valence[v], boundary[v], ctx->vertex_rgb + 3 * v);
        srm_free(valence);
        srm_free(boundary);
        return st;
    } else {
        for (size_t v = 0; v < n; v++) memcpy(ctx->vertex_rgb + 3 * v, srm_render_neutral, sizeof srm_render_neutral);
    }
    return SRM_OK;
}

static void scalar_range(render_ctx *ctx)
{
    const srm_render_options *o = ctx->opt;
    if (o->scalar_min < o->scalar_max) {
        ctx->scalar_min = o->scalar_min;
        ctx->scalar_max = o->scalar_max;
        return;
    }
    double lo = 0, hi = -INFINITY;
    for (size_t v = 0; v < ctx->mesh->vertex_count; v++) {
        if (isfinite(o->scalars[v])) {
            lo = fmin(lo, o->scalars[v]);
            hi = fmax(hi, o->scalars[v]);
        }
    }
    if (!(hi > lo)) hi = lo + 1; /* constant values: all at the bottom of the map */
    ctx->scalar_min = lo;
    ctx->scalar_max = hi;
}

/* The given scale, or AUTO_CHECKER squares across the larger extent of the texture
 * coordinates of the mesh's faces. */
static double checker_scale(const srm_mesh *m, const srm_render_options *o)
{
    if (o->checker_scale > 0) return o->checker_scale;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * m->face_count; i++)
        for (int k = 0; k < 2; k++) {
            double t = m->texcoords[2 * (size_t)m->triangles[i] + (size_t)k];
            if (!isfinite(t)) continue;
            lo[k] = fmin(lo[k], t);
            hi[k] = fmax(hi[k], t);
        }
    double extent = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    return extent > 0 && isfinite(extent) ? AUTO_CHECKER / extent : 1.0;
}

/* ---- one view ------------------------------------------------------------------------- */

static int thread_count(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

static void project_all(const srm_view *view, const double *points, size_t count,
                        double *screen)
{
    long long n = (long long)count;
#pragma omp parallel for schedule(static)
    for (long long v = 0; v < n; v++) srm_view_project(view, points + 3 * v, screen + 3 * v);
}

static void raster_band(const render_ctx *ctx, const srm_view *view, srm_samples *s, int r0,
                        int r1)
{
    const srm_render_options *o = ctx->opt;
    const srm_mesh *m = ctx->mesh;
    srm_raster_faces(s, ctx->screen, m->triangles, m->face_count, r0, r1);
    if (o->wireframe)
        srm_raster_edges(s, ctx->screen, m->triangles, m->face_count, ctx->owned,
                         0.5 * o->line_width * o->supersample, WIRE_BIAS * ctx->diagonal,
                         SRM_WIRE_MESH, r0, r1);
    if (o->overlay)
        srm_raster_segments(s, ctx->overlay_screen, ctx->overlay_lines.segments,
                            ctx->overlay_lines.segment_count, o->line_width * o->supersample,
                            o->overlay_bias * ctx->diagonal, SRM_WIRE_OVERLAY, r0, r1);
    (void)view;
}

static srm_status render_view(render_ctx *ctx, double az, double el, srm_image *img, int px0,
                              int py0, int pw, int ph, srm_error *err)
{
    const srm_render_options *o = ctx->opt;
    int ss = o->supersample;
    srm_samples s;
    srm_status st = srm_samples_init(&s, pw * ss, ph * ss, err);
    if (st != SRM_OK) return st;
    srm_view view;
    srm_view_setup(&view, az, el, ctx->mesh, pw * ss, ph * ss);
    project_all(&view, ctx->mesh->positions, ctx->mesh->vertex_count, ctx->screen);
    if (o->overlay)
        project_all(&view, ctx->overlay_lines.points, ctx->overlay_lines.point_count,
                    ctx->overlay_screen);

    int bands = thread_count();
    if (bands > s.height) bands = s.height;
#pragma omp parallel for schedule(static, 1)
    for (int b = 0; b < bands; b++)
        raster_band(ctx, &view, &s, (int)((long long)s.height * b / bands),
                    (int)((long long)s.height * (b + 1) / bands));

    srm_shade_ctx sc = {ctx->mesh, &view, ctx->screen, o->flat ? NULL : &ctx->normals,
                        o->color == SRM_RENDER_SCALAR ? NULL : ctx->vertex_rgb,
                        o->color == SRM_RENDER_VALENCE || o->color == SRM_RENDER_TILES,
                        {o->overlay_color[0] / 255.0f, o->overlay_color[1] / 255.0f,
                         o->overlay_color[2] / 255.0f},
                        o->scalars,
                        ctx->scalar_min, ctx->scalar_max, o->texture == SRM_TEXTURE_CHECKER,
                        ctx->checker_scale, &s, ss};
    size_t stride = 3 * (size_t)img->width;
    uint8_t *dst = img->rgb + (size_t)py0 * stride + 3 * (size_t)px0;
#pragma omp parallel for schedule(dynamic, 8)
    for (int row = 0; row < ph; row++) srm_shade_rows(&sc, dst, stride, pw, row, row + 1);
    srm_samples_free(&s);
    return SRM_OK;
}

/* ---- entry point ---------------------------------------------------------------------- */

static srm_status render_all(render_ctx *ctx, srm_image *img, srm_error *err)
{
    const srm_render_options *o = ctx->opt;
    const srm_mesh *m = ctx->mesh;
    srm_status st;
    bounding_box(m, ctx->lo, ctx->hi);
    double d[3] = {ctx->hi[0] - ctx->lo[0], ctx->hi[1] - ctx->lo[1], ctx->hi[2] - ctx->lo[2]};
    ctx->diagonal = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!o->flat && (st = srm_corner_normals(m, o->crease_angle, &ctx->normals, err)) != SRM_OK)
        return st;
    if (o->color == SRM_RENDER_SCALAR)
        scalar_range(ctx);
    else if ((st = vertex_colors(ctx, err)) != SRM_OK)
        return st;
    ctx->screen = srm_alloc_array(3 * m->vertex_count + 1, sizeof *ctx->screen);
    if (o->overlay) {
        st = srm_overlay_polylines(o->overlay, m, o->overlay_snap, ctx->diagonal / OVERLAY_PIECES,
                                   &ctx->overlay_lines, err);
        if (st != SRM_OK) return st;
        ctx->overlay_screen =
            srm_alloc_array(3 * ctx->overlay_lines.point_count + 1, sizeof(double));
    }
    if (!ctx->screen || (o->overlay && !ctx->overlay_screen))
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for projected vertices");

    if (o->texture == SRM_TEXTURE_CHECKER) ctx->checker_scale = checker_scale(m, o);
    if (o->wireframe) {
        ctx->owned = srm_alloc(m->face_count + 1);
        if (!ctx->owned) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the wireframe");
        if ((st = srm_edge_owners(m, ctx->owned, err)) != SRM_OK) return st;
    }
    int panel = srm_legend_width(o, ctx->scalar_min, ctx->scalar_max);
    int cw = o->width - panel, ch = o->height;
    if (!o->grid) {
        st = render_view(ctx, o->azimuth, o->elevation, img, 0, 0, cw, ch, err);
    } else {
        static const double grid_views[4][2] = {{0, 0}, {90, 0}, {0, 90}, {45, 35.264389682754654}};
        static const char *const names[4] = {"front", "right", "top", "iso"};
        static const uint8_t label_rgb[3] = {90, 90, 90};
        int hw = cw / 2, hh = ch / 2, fs = (o->width < o->height ? o->width : o->height) / 400;
        st = SRM_OK;
        for (int i = 0; i < 4 && st == SRM_OK; i++) {
            int x0 = (i % 2) * hw, y0 = (i / 2) * hh;
            st = render_view(ctx, grid_views[i][0], grid_views[i][1], img, x0, y0,
                             i % 2 ? cw - hw : hw, i / 2 ? ch - hh : hh, err);
            if (hh >= 64) /* the view's name in its corner, where the fitted mesh leaves room */
                srm_font_draw(img->rgb, img->width, img->height, x0 + 4 * (fs + 1),
                              y0 + 4 * (fs + 1), names[i], fs < 1 ? 1 : fs, label_rgb);
        }
    }
    if (st == SRM_OK) srm_legend_draw(img->rgb, o->width, o->height, panel, o, ctx->scalar_min, ctx->scalar_max);
    return st;
}

srm_status srm_render(const srm_mesh *mesh, const srm_render_options *opt, srm_image *image,
                      srm_error *err)
{
    if (!image) return srm_fail(err, SRM_ERR_INVALID, "srm_render: no output image");
    image->width = image->height = 0;
    image->rgb = NULL;
    if (!mesh || !opt) return srm_fail(err, SRM_ERR_INVALID, "srm_render: no mesh or options");
    srm_status st = check_mesh(mesh, "the mesh", err);
    if (st == SRM_OK && opt->overlay) st = check_mesh(opt->overlay, "the overlay mesh", err);
    if (st == SRM_OK) st = check_options(mesh, opt, err);
    if (st != SRM_OK) return st;

    size_t bytes = 3 * (size_t)opt->width * (size_t)opt->height;
    srm_image img = {opt->width, opt->height, srm_alloc(bytes)};
    if (!img.rgb) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for a %dx%d image", opt->width, opt->height);
    memset(img.rgb, 255, bytes);
    render_ctx ctx = {.mesh = mesh, .opt = opt};
    st = render_all(&ctx, &img, err);
    srm_normals_free(&ctx.normals);
    srm_free(ctx.owned);
    srm_free(ctx.vertex_rgb);
    srm_free(ctx.screen);
    srm_free(ctx.overlay_screen);
    srm_polylines_free(&ctx.overlay_lines);
    if (st != SRM_OK) {
        srm_image_free(&img);
        return st;
    }
    *image = img;
    return SRM_OK;
}
