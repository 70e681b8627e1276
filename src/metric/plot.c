/* Histogram picture of `srmesh quality --png`: three panels (roundness, relative area,
 * valence with interior and boundary vertices stacked), each with a title, labelled axes and a
 * min/median/max line, drawn into an RGB buffer with the bitmap font and written as PNG. */
#include "srmesh.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/font.h"
#include "core/png.h"
#include "metric.h"

enum {
    PANEL_W = 440,
    PANEL_H = 360,
    MARGIN_L = 78, /* room for the count labels */
    MARGIN_R = 16,
    MARGIN_T = 68, /* title and legend */
    MARGIN_B = 74, /* tick labels and the summary line */
    FONT = 2
};

typedef struct canvas {
    uint8_t *rgb;
    int w, h;
} canvas;

static const uint8_t BLACK[3] = {0, 0, 0}, GREY[3] = {200, 200, 200}, BLUE[3] = {52, 101, 164},
                     ORANGE[3] = {230, 140, 30}, GREEN[3] = {78, 154, 6};

static void fill_rect(canvas *c, int x0, int y0, int x1, int y1, const uint8_t col[3])
{
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > c->w) x1 = c->w;
    if (y1 > c->h) y1 = c->h;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            memcpy(c->rgb + 3 * ((size_t)y * c->w + x), col, 3);
}

static void text(canvas *c, int x, int y, const char *s, const uint8_t col[3])
{
    srm_font_draw(c->rgb, c->w, c->h, x, y, s, FONT, col);
}

/* Text centred horizontally on x. */
static void text_centered(canvas *c, int x, int y, const char *s, const uint8_t col[3])
{
    text(c, x - srm_font_text_width(s, FONT) / 2, y, s, col);
}

typedef struct panel {
    const char *title;
    const srm_value_stats *main;  /* drawn in main_color */
    const srm_value_stats *extra; /* optional, stacked on top in ORANGE */
    const char *main_name, *extra_name;
    const uint8_t *main_color;
    int integer_ticks; /* valence: a label under every third bin centre */
} panel;

static void format_value(char *buf, size_t n, double v)
{
    if (v == floor(v) && fabs(v) < 1e9)
        snprintf(buf, n, "%.0f", v);
    else
        snprintf(buf, n, "%.3g", v);
}

static void draw_ticks_x(canvas *c, const panel *p, int px, int py, int pw, int ph)
{
    const srm_histogram *h = &p->main->hist;
    char buf[32];
    int y = py + ph + 6;
    if (p->integer_ticks) {
        for (int i = 0; i < SRM_HISTOGRAM_BINS; i += 3) {
            int x = px + (int)((i + 0.5) * pw / SRM_HISTOGRAM_BINS);
            fill_rect(c, x, py + ph, x + 1, py + ph + 4, BLACK);
            snprintf(buf, sizeof buf, i == SRM_HISTOGRAM_BINS - 1 ? "%d+" : "%d", i);
            text_centered(c, x, y, buf, BLACK);
        }
        return;
    }
    for (int i = 0; i <= 4; i++) {
        double v = h->lo + (h->hi - h->lo) * i / 4;
        int x = px + i * pw / 4;
        fill_rect(c, x, py + ph, x + 1, py + ph + 4, BLACK);
        format_value(buf, sizeof buf, v);
        if (i == 4 && p->main->max > h->hi) strcat(buf, "+");
        text_centered(c, x, y, buf, BLACK);
    }
}

static void draw_panel(canvas *c, int x0, const panel *p)
{
    int px = x0 + MARGIN_L, py = MARGIN_T, pw = PANEL_W - MARGIN_L - MARGIN_R,
        ph = PANEL_H - MARGIN_T - MARGIN_B;
    text(c, x0 + 10, 8, p->title, BLACK);
    /* legend */
    int lx = x0 + 10, ly = 30;
    fill_rect(c, lx, ly, lx + 12, ly + 12, p->main_color);
    text(c, lx + 16, ly, p->main_name, BLACK);
    if (p->extra) {
        lx += 16 + srm_font_text_width(p->main_name, FONT) + 16;
        fill_rect(c, lx, ly, lx + 12, ly + 12, ORANGE);
        text(c, lx + 16, ly, p->extra_name, BLACK);
    }
    size_t top = 0;
    for (int i = 0; i < SRM_HISTOGRAM_BINS; i++) {
        size_t n = p->main->hist.count[i] + (p->extra ? p->extra->hist.count[i] : 0);
        if (n > top) top = n;
    }
    if (top == 0) top = 1;
    /* grid lines and count labels at 0, top/2, top */
    char buf[96];
    for (int k = 0; k <= 2; k++) {
        int y = py + ph - k * ph / 2;
        fill_rect(c, px, y, px + pw, y + 1, GREY);
        snprintf(buf, sizeof buf, "%zu", (size_t)((double)top * k / 2 + 0.5));
        text(c, px - 6 - srm_font_text_width(buf, FONT), y - 7, buf, BLACK);
    }
    /* bars */
    for (int i = 0; i < SRM_HISTOGRAM_BINS; i++) {
        int bx0 = px + i * pw / SRM_HISTOGRAM_BINS + 1,
            bx1 = px + (i + 1) * pw / SRM_HISTOGRAM_BINS - 1;
        size_t a = p->main->hist.count[i], b = p->extra ? p->extra->hist.count[i] : 0;
        int ha = (int)((double)a / (double)top * ph + 0.5),
            hb = (int)((double)(a + b) / (double)top * ph + 0.5);
        fill_rect(c, bx0, py + ph - ha, bx1, py + ph, p->main_color);
        if (b) fill_rect(c, bx0, py + ph - hb, bx1, py + ph - ha, ORANGE);
    }
    /* axes */
    fill_rect(c, px, py, px + 1, py + ph + 1, BLACK);
    fill_rect(c, px, py + ph, px + pw, py + ph + 1, BLACK);
    draw_ticks_x(c, p, px, py, pw, ph);
    /* summary line: min/median/max of `main` (the caller puts those of all values there) */
    char mn[16], md[16], mx[16];
    const srm_value_stats *sum = p->main;
    format_value(mn, sizeof mn, sum->min);
    format_value(md, sizeof md, sum->median);
    format_value(mx, sizeof mx, sum->max);
    snprintf(buf, sizeof buf, "min %s  med %s  max %s", mn, md, mx);
    text(c, px, py + ph + 34, buf, BLACK);
}

srm_status srm_quality_write_png(const srm_quality_result *q, const char *path, srm_error *err)
{
    canvas c = {NULL, 3 * PANEL_W, PANEL_H};
    c.rgb = srm_alloc_array((size_t)c.w * c.h, 3);
    if (!c.rgb) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the quality picture");
    memset(c.rgb, 255, (size_t)c.w * c.h * 3);
    panel round = {"roundness 2r/R", &q->roundness, NULL, "faces", NULL, BLUE, 0};
    panel area = {"area / mean area", &q->area, NULL, "faces", NULL, GREEN, 0};
    /* The valence panel stacks boundary on interior vertices; its summary line should be
     * that of all vertices, so `main` is a copy of the interior statistics carrying them. */
    srm_value_stats interior = q->valence_interior;
    interior.min = q->valence.min;
    interior.median = q->valence.median;
    interior.max = q->valence.max;
    panel val = {"valence",  &interior,  q->boundary_vertices ? &q->valence_boundary : NULL,
                 "interior", "boundary", BLUE,
                 1};
    draw_panel(&c, 0, &round);
    draw_panel(&c, PANEL_W, &area);
    draw_panel(&c, 2 * PANEL_W, &val);
    srm_status st = srm_png_write(path, c.w, c.h, c.rgb, err);
    srm_free(c.rgb);
    return st;
}
