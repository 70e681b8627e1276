/* Per-sample shading of srm_render (deferred: the z-buffer keeps only the nearest face, whose
 * barycentric coordinates are recomputed at the sample): two-sided Lambert lighting with a
 * headlight, base colours by mode, the checker texture, and the box-filter resolve of the
 * supersamples into output pixels. */
#include "render/render.h"

#include <math.h>

#define AMBIENT 0.22
#define CHECKER_DARK 0.38 /* brightness of the dark checker squares relative to the light ones */

static const float wire_rgb[3] = {0.08f, 0.08f, 0.10f};

/* Barycentric coordinates of the sample centre in the projected face (screen-space
 * interpolation is exact for an orthographic camera). */
static void barycentric(const srm_shade_ctx *ctx, const uint32_t *t, double x, double y,
                        double w[3])
{
    const double *a = ctx->screen + 3 * (size_t)t[0], *b = ctx->screen + 3 * (size_t)t[1];
    const double *c = ctx->screen + 3 * (size_t)t[2];
    double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    w[0] = ((c[0] - b[0]) * (y - b[1]) - (c[1] - b[1]) * (x - b[0])) / area;
    w[1] = ((a[0] - c[0]) * (y - c[1]) - (a[1] - c[1]) * (x - c[0])) / area;
    for (int k = 0; k < 2; k++) w[k] = w[k] < 0 ? 0 : w[k] > 1 ? 1 : w[k];
    w[2] = 1 - w[0] - w[1];
    if (w[2] < 0) w[2] = 0;
}

static void face_normal(const srm_mesh *m, const uint32_t *t, double n[3])
{
    const double *a = m->positions + 3 * (size_t)t[0], *b = m->positions + 3 * (size_t)t[1];
    const double *c = m->positions + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

static double lighting(const srm_shade_ctx *ctx, size_t f, const double w[3])
{
    const uint32_t *t = ctx->mesh->triangles + 3 * f;
    double n[3] = {0, 0, 0};
    if (ctx->normals)
        for (int k = 0; k < 3; k++) {
            const uint32_t *idx = ctx->normals->corner ? ctx->normals->corner + 3 * f : t;
            const float *cn = ctx->normals->normals + 3 * (size_t)idx[k];
            for (int c = 0; c < 3; c++) n[c] += w[k] * cn[c];
        }
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 1e-12)) {
        face_normal(ctx->mesh, t, n);
        len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    if (!(len > 0)) return 1.0;
    const double *l = ctx->view->light;
    double lambert = fabs(n[0] * l[0] + n[1] * l[1] + n[2] * l[2]) / len; /* two-sided */
    return AMBIENT + (1 - AMBIENT) * lambert;
}

static void base_color(const srm_shade_ctx *ctx, const uint32_t *t, const double w[3],
                       float rgb[3])
{
    if (ctx->vertex_rgb && ctx->nearest_corner) {
        int k = w[0] >= w[1] && w[0] >= w[2] ? 0 : w[1] >= w[2] ? 1 : 2;
        for (int c = 0; c < 3; c++) rgb[c] = ctx->vertex_rgb[3 * (size_t)t[k] + (size_t)c];
    } else if (ctx->vertex_rgb) {
        for (int c = 0; c < 3; c++) {
            double sum = 0;
            for (int k = 0; k < 3; k++) sum += w[k] * ctx->vertex_rgb[3 * (size_t)t[k] + (size_t)c];
            rgb[c] = (float)sum;
        }
    } else {
        double s = 0;
        for (int k = 0; k < 3; k++) s += w[k] * ctx->scalars[t[k]];
        double range = ctx->scalar_max - ctx->scalar_min;
        srm_colormap(range > 0 ? (s - ctx->scalar_min) / range : 0, rgb);
    }
    if (ctx->checker) {
        double u = 0, v = 0;
        for (int k = 0; k < 3; k++) {
            u += w[k] * ctx->mesh->texcoords[2 * (size_t)t[k]];
            v += w[k] * ctx->mesh->texcoords[2 * (size_t)t[k] + 1];
        }
        double cu = floor(u * ctx->checker_scale), cv = floor(v * ctx->checker_scale);
        if (fmod(fabs(cu + cv), 2.0) == 1.0)
            for (int c = 0; c < 3; c++) rgb[c] = (float)(rgb[c] * CHECKER_DARK);
    }
}

static void shade_sample(const srm_shade_ctx *ctx, size_t i, int x, int y, double acc[3])
{
    const srm_samples *s = ctx->samples;
    if (s->wire[i]) {
        const float *rgb = s->wire[i] == SRM_WIRE_MESH ? wire_rgb : ctx->overlay_rgb;
        for (int c = 0; c < 3; c++) acc[c] += rgb[c];
        return;
    }
    uint32_t f = s->face[i];
    if (f == SRM_NONE) {
        for (int c = 0; c < 3; c++) acc[c] += 1.0;
        return;
    }
    const uint32_t *t = ctx->mesh->triangles + 3 * (size_t)f;
    double w[3];
    barycentric(ctx, t, x + 0.5, y + 0.5, w);
    float rgb[3];
    base_color(ctx, t, w, rgb);
    double light = lighting(ctx, f, w);
    for (int c = 0; c < 3; c++) acc[c] += rgb[c] * light;
}

static uint8_t to_byte(double v)
{
    if (!(v > 0)) return 0;
    if (v >= 1) return 255;
    return (uint8_t)(v * 255.0 + 0.5);
}

void srm_shade_rows(const srm_shade_ctx *ctx, uint8_t *dst, size_t stride, int pixel_width,
                    int row0, int row1)
{
    int ss = ctx->supersample;
    const srm_samples *s = ctx->samples;
    for (int py = row0; py < row1; py++) {
        uint8_t *out = dst + (size_t)py * stride;
        for (int px = 0; px < pixel_width; px++) {
            double acc[3] = {0, 0, 0};
            for (int sy = py * ss; sy < (py + 1) * ss; sy++)
                for (int sx = px * ss; sx < (px + 1) * ss; sx++)
                    shade_sample(ctx, (size_t)sy * (size_t)s->width + (size_t)sx, sx, sy, acc);
            for (int c = 0; c < 3; c++) out[3 * px + c] = to_byte(acc[c] / (ss * ss));
        }
    }
}
