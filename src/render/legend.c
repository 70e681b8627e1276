/* Legends of srm_render drawn with the bitmap font (core/font.h) in a panel at the right side
 * of the picture: the valence classes, or the colour bar of a scalar map with its scale. */
#include "render/render.h"

#include <stdio.h>

#include "core/font.h"

static const uint8_t text_rgb[3] = {20, 20, 20};

static int font_scale(const srm_render_options *opt)
{
    int side = opt->width < opt->height ? opt->width : opt->height;
    int s = side / 400;
    return s < 1 ? 1 : s;
}

static int has_legend(const srm_render_options *opt)
{
    return opt->legend && (opt->color == SRM_RENDER_VALENCE || opt->color == SRM_RENDER_SCALAR);
}

static void scalar_labels(double lo, double hi, char labels[3][32])
{
    snprintf(labels[0], sizeof labels[0], "%.3g", hi);
    snprintf(labels[1], sizeof labels[1], "%.3g", 0.5 * (lo + hi));
    snprintf(labels[2], sizeof labels[2], "%.3g", lo);
}

static int max_int(int a, int b)
{
    return a > b ? a : b;
}

static const char *scalar_title(const srm_render_options *opt)
{
    return opt->scalar_label ? opt->scalar_label : "value";
}

int srm_legend_width(const srm_render_options *opt, double scalar_min, double scalar_max)
{
    if (!has_legend(opt)) return 0;
    int fs = font_scale(opt), margin = 6 * fs, text = 0;
    if (opt->color == SRM_RENDER_VALENCE) {
        text = srm_font_text_width("valence", fs);
        text = max_int(text, srm_font_text_width("(boundary+2)", fs));
        text = max_int(text, 10 * fs + srm_font_text_width(">=8", fs));
    } else {
        char labels[3][32];
        scalar_labels(scalar_min, scalar_max, labels);
        for (int i = 0; i < 3; i++)
            text = max_int(text, 14 * fs + srm_font_text_width(labels[i], fs));
        text = max_int(text, srm_font_text_width(scalar_title(opt), fs));
    }
    int w = text + 2 * margin;
    return w < opt->width / 2 ? w : 0; /* no room: better no legend than no picture */
}

static void fill_rect(uint8_t *rgb, int width, int height, int x0, int y0, int w, int h,
                      const float color[3])
{
    for (int y = y0; y < y0 + h; y++)
        for (int x = x0; x < x0 + w; x++) {
            if (x < 0 || y < 0 || x >= width || y >= height) continue;
            uint8_t *p = rgb + 3 * ((size_t)y * (size_t)width + (size_t)x);
            for (int c = 0; c < 3; c++) p[c] = (uint8_t)(color[c] * 255.0f + 0.5f);
        }
}

static void draw_valence(uint8_t *rgb, int width, int height, int x, int fs)
{
    int y = height / 2 - 40 * fs;
    srm_font_draw(rgb, width, height, x, y, "valence", fs, text_rgb);
    y += 12 * fs;
    for (int i = 0; i < srm_valence_legend_count(); i++) {
        float c[3];
        const char *label = srm_valence_legend_entry(i, c);
        fill_rect(rgb, width, height, x, y, 7 * fs, 7 * fs, c);
        srm_font_draw(rgb, width, height, x + 10 * fs, y, label, fs, text_rgb);
        y += 11 * fs;
    }
    srm_font_draw(rgb, width, height, x, y + 2 * fs, "(boundary+2)", fs, text_rgb);
}

static void draw_scalar_bar(uint8_t *rgb, int width, int height, int x, int fs,
                            const srm_render_options *opt, double lo, double hi)
{
    int top = height / 5, bar_h = height - 2 * top, bar_w = 10 * fs;
    srm_font_draw(rgb, width, height, x, top - 14 * fs, scalar_title(opt), fs, text_rgb);
    for (int y = 0; y < bar_h; y++) {
        float c[3];
        srm_colormap(bar_h > 1 ? 1.0 - (double)y / (bar_h - 1) : 0, c);
        fill_rect(rgb, width, height, x, top + y, bar_w, 1, c);
    }
    char labels[3][32];
    scalar_labels(lo, hi, labels);
    int half_glyph = SRM_FONT_GLYPH_H * fs / 2;
    int ys[3] = {top - half_glyph, top + bar_h / 2 - half_glyph, top + bar_h - 1 - half_glyph};
    for (int i = 0; i < 3; i++) /* no tick marks: they would read as minus signs */
        srm_font_draw(rgb, width, height, x + 14 * fs, ys[i], labels[i], fs, text_rgb);
}

void srm_legend_draw(uint8_t *rgb, int width, int height, int panel_width,
                     const srm_render_options *opt, double scalar_min, double scalar_max)
{
    if (panel_width <= 0) return;
    int fs = font_scale(opt), x = width - panel_width + 6 * fs;
    if (opt->color == SRM_RENDER_VALENCE)
        draw_valence(rgb, width, height, x, fs);
    else
        draw_scalar_bar(rgb, width, height, x, fs, opt, scalar_min, scalar_max);
}
