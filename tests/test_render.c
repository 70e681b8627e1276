/* srm_render checked by properties (issue 11), never against stored images: covered pixel
 * rectangles of a known camera fit, hidden surfaces, wireframe coverage, colour modes, the
 * PNG container, the bitmap font, determinism and input validation. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/core.h"
#include "core/font.h"
#include "render/render.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* ---- meshes built in code ------------------------------------------------------------- */

static void make_cube(srm_mesh *m, int reversed)
{
    static const double p[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    static const uint32_t t[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                      {0, 1, 5}, {0, 5, 4}, {3, 7, 6}, {3, 6, 2},
                                      {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
    SRM_ASSERT_OK(srm_mesh_init(m, 8, 12));
    memcpy(m->positions, p, sizeof p);
    for (int f = 0; f < 12; f++)
        for (int k = 0; k < 3; k++) m->triangles[3 * f + k] = t[f][reversed ? 2 - k : k];
}

/* n x n squares over [0,1]^2 in the plane z = 0, each split by the diagonal (i,j)-(i+1,j+1):
 * interior vertices have valence 6. Texture coordinates = (x, y). */
static void make_grid(srm_mesh *m, int n)
{
    size_t side = (size_t)n + 1;
    SRM_ASSERT_OK(srm_mesh_init(m, side * side, 2 * (size_t)n * (size_t)n));
    m->texcoords = srm_alloc_array(2 * side * side, sizeof(double));
    assert_non_null(m->texcoords);
    for (size_t j = 0; j < side; j++)
        for (size_t i = 0; i < side; i++) {
            size_t v = j * side + i;
            m->positions[3 * v] = (double)i / n;
            m->positions[3 * v + 1] = (double)j / n;
            m->positions[3 * v + 2] = 0;
            m->texcoords[2 * v] = (double)i / n;
            m->texcoords[2 * v + 1] = (double)j / n;
        }
    size_t f = 0;
    for (size_t j = 0; j < (size_t)n; j++)
        for (size_t i = 0; i < (size_t)n; i++) {
            uint32_t a = (uint32_t)(j * side + i), b = a + 1, c = a + (uint32_t)side + 1,
                     d = a + (uint32_t)side;
            uint32_t *t = m->triangles + 6 * f++;
            t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
        }
}

static void set_colors(srm_mesh *m, uint8_t r, uint8_t g, uint8_t b)
{
    srm_free(m->colors);
    m->colors = srm_alloc(3 * m->vertex_count);
    assert_non_null(m->colors);
    for (size_t v = 0; v < m->vertex_count; v++) {
        m->colors[3 * v] = r;
        m->colors[3 * v + 1] = g;
        m->colors[3 * v + 2] = b;
    }
}

static const uint8_t *pixel(const srm_image *img, int x, int y)
{
    return img->rgb + 3 * ((size_t)y * (size_t)img->width + (size_t)x);
}

static int is_white(const uint8_t *p)
{
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

static void render_ok(const srm_mesh *m, const srm_render_options *o, srm_image *img)
{
    srm_error err;
    srm_status st = srm_render(m, o, img, &err);
    if (st != SRM_OK) fail_msg("srm_render: %s", err.message);
    assert_int_equal(img->width, o->width);
    assert_int_equal(img->height, o->height);
}

/* ---- geometry ------------------------------------------------------------------------- */

/* Front view of the unit cube at W x H: the box fills SRM_RENDER_FILL of the smaller side,
 * centred, so the face z = 1 covers [W/2 - 0.45 s, W/2 + 0.45 s] (s = min side). */
static void cube_rectangle(int reversed, int w, int h)
{
    srm_mesh m = {0};
    make_cube(&m, reversed);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = w;
    o.height = h;
    srm_image img;
    render_ok(&m, &o, &img);
    int xmin = w, xmax = -1, ymin = h, ymax = -1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (!is_white(pixel(&img, x, y))) {
                if (x < xmin) xmin = x;
                if (x > xmax) xmax = x;
                if (y < ymin) ymin = y;
                if (y > ymax) ymax = y;
            }
    double side = SRM_RENDER_FILL * (w < h ? w : h);
    SRM_ASSERT_NEAR(xmin, 0.5 * w - 0.5 * side, 2);
    SRM_ASSERT_NEAR(xmax + 1, 0.5 * w + 0.5 * side, 2);
    SRM_ASSERT_NEAR(ymin, 0.5 * h - 0.5 * side, 2);
    SRM_ASSERT_NEAR(ymax + 1, 0.5 * h + 0.5 * side, 2);
    /* inside it is fully covered, and not black even when the faces point inwards */
    for (int y = ymin + 2; y <= ymax - 2; y += 7)
        for (int x = xmin + 2; x <= xmax - 2; x += 7) {
            const uint8_t *p = pixel(&img, x, y);
            assert_false(is_white(p));
            assert_true(p[0] > 100 && p[1] > 100 && p[2] > 100);
        }
    srm_image_free(&img);
    srm_mesh_free(&m);
}

static void test_cube_front_rectangle(void **state)
{
    (void)state;
    cube_rectangle(0, 200, 200);
    cube_rectangle(0, 300, 160); /* wide: fitted to the height */
    cube_rectangle(1, 200, 200); /* inward-facing */
}

/* Smooth shading keeps the cube's 90-degree edges sharp at the default crease angle (every
 * face then shades as flat as with flat shading); blending everything (180) darkens the faces
 * towards the corners, whose normals point along the diagonals. */
static void test_crease_angle(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_cube(&m, 0);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 100;
    o.azimuth = 30;
    o.elevation = 20;
    srm_image flat, sharp, blended;
    o.flat = 1;
    render_ok(&m, &o, &flat);
    o.flat = 0;
    render_ok(&m, &o, &sharp);
    o.crease_angle = 180;
    render_ok(&m, &o, &blended);
    int differ = 0;
    for (int i = 0; i < 3 * 100 * 100; i++) {
        assert_true(abs(flat.rgb[i] - sharp.rgb[i]) <= 1);
        differ += abs(flat.rgb[i] - blended.rgb[i]) > 8;
    }
    assert_true(differ > 1000);
    srm_image_free(&flat);
    srm_image_free(&sharp);
    srm_image_free(&blended);
    srm_mesh_free(&m);
}

static void test_views_of_cube_are_squares(void **state)
{
    (void)state;
    const char *names[] = {"back", "left", "right", "top", "bottom"};
    srm_mesh m = {0};
    make_cube(&m, 0);
    for (int i = 0; i < 5; i++) {
        srm_render_options o;
        srm_render_options_default(&o);
        o.width = o.height = 100;
        assert_true(srm_render_view_angles(names[i], &o.azimuth, &o.elevation));
        srm_image img;
        render_ok(&m, &o, &img);
        int count = 0;
        for (int y = 0; y < 100; y++)
            for (int x = 0; x < 100; x++) count += !is_white(pixel(&img, x, y));
        SRM_ASSERT_NEAR(count, 90 * 90, 2 * 4 * 90);
        srm_image_free(&img);
    }
    double az, el;
    assert_false(srm_render_view_angles("sideways", &az, &el));
    srm_mesh_free(&m);
}

/* A red triangle at z = 1 in front of a larger blue one at z = 0, in either face order, also
 * far from the origin (where float depths relative to the origin could not tell them apart). */
static void test_hidden_triangle(void **state)
{
    (void)state;
    for (int order = 0; order < 4; order++) {
        srm_mesh m = {0};
        SRM_ASSERT_OK(srm_mesh_init(&m, 6, 2));
        const double p[6][3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0},
                                {-0.3, -0.3, 1}, {0.3, -0.3, 1}, {0, 0.3, 1}};
        memcpy(m.positions, p, sizeof p);
        if (order >= 2)
            for (int i = 0; i < 18; i++) m.positions[i] += 1e8; /* float spacing 8 there */
        uint32_t back[3] = {0, 1, 2}, front[3] = {3, 4, 5};
        memcpy(m.triangles + (order % 2 ? 3 : 0), back, sizeof back);
        memcpy(m.triangles + (order % 2 ? 0 : 3), front, sizeof front);
        set_colors(&m, 0, 0, 255);
        for (int v = 3; v < 6; v++) m.colors[3 * v] = 255, m.colors[3 * v + 2] = 0;
        srm_render_options o;
        srm_render_options_default(&o);
        o.width = o.height = 100;
        o.color = SRM_RENDER_VERTEX;
        srm_image img;
        render_ok(&m, &o, &img);
        const uint8_t *c = pixel(&img, 50, 50); /* centre: both triangles */
        assert_true(c[0] > 100 && c[1] == 0 && c[2] == 0);
        const uint8_t *b = pixel(&img, 50, 85); /* bottom: only the back one */
        assert_true(b[0] == 0 && b[1] == 0 && b[2] > 100);
        srm_image_free(&img);
        srm_mesh_free(&m);
    }
}

/* ---- wireframe ------------------------------------------------------------------------ */

/* 8 x 8 grid at 400 x 400: the square spans pixels [20, 380); its edges are 9 + 9 lines of
 * 360 px and 64 diagonals of 45 sqrt 2 px. With 1 px lines the covered area (each pixel's
 * coverage recovered from its colour between the surface/background and the line colour) is
 * that length, less the small overlaps where lines meet. */
static double wire_coverage(double line_width)
{
    srm_mesh m = {0};
    make_grid(&m, 8);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 400;
    o.flat = 1;
    srm_image plain, wire;
    render_ok(&m, &o, &plain);
    o.wireframe = 1;
    o.line_width = line_width;
    render_ok(&m, &o, &wire);
    double surface = pixel(&plain, 200, 203)[1], line = 0.08 * 255, coverage = 0;
    for (int y = 0; y < 400; y++)
        for (int x = 0; x < 400; x++) {
            int inside = x >= 20 && x < 380 && y >= 20 && y < 380;
            double ref = inside ? surface : 255.0;
            if (inside) assert_int_equal(pixel(&plain, x, y)[1], (int)surface);
            coverage += (ref - pixel(&wire, x, y)[1]) / (ref - line);
        }
    srm_image_free(&plain);
    srm_image_free(&wire);
    srm_mesh_free(&m);
    return coverage;
}

static void test_wireframe_grid_pixels(void **state)
{
    (void)state;
    double length = 18 * 360 + 64 * 45 * sqrt(2.0);
    double c1 = wire_coverage(1.0), c2 = wire_coverage(2.0);
    assert_true(c1 > 0.90 * length && c1 < 1.05 * length);
    assert_true(c2 > 0.90 * 2 * length && c2 < 1.05 * 2 * length);
}

/* Edges of faces hidden behind the front of a cube are not drawn: the front view of a
 * wireframe cube shows the square's outline and its one diagonal only. */
static void test_wireframe_hidden_edges(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_cube(&m, 0);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 200;
    o.wireframe = 1;
    o.flat = 1;
    srm_image img;
    render_ok(&m, &o, &img);
    /* the front face z = 1 is split by the diagonal (4)-(6): from (0,0) to (1,1), i.e. image
     * bottom-left to top-right; the back face's diagonal (0)-(2) is the same line, the hidden
     * side faces' diagonals are edges on screen; so check the other diagonal is clean */
    int dark_other = 0, dark_main = 0;
    for (int k = 30; k < 170; k++) {
        dark_other += pixel(&img, k, k)[1] < 100;           /* top-left to bottom-right */
        dark_main += pixel(&img, k, 199 - k)[1] < 100;      /* bottom-left to top-right */
    }
    assert_int_equal(dark_other, 0);
    assert_true(dark_main > 120);
    srm_image_free(&img);
    srm_mesh_free(&m);
}

/* ---- colour modes --------------------------------------------------------------------- */

static void test_valence_colors(void **state)
{
    (void)state;
    float c[3], n[3];
    srm_valence_color(6, 0, n);
    for (int k = 0; k < 3; k++) assert_true(n[k] == srm_render_neutral[k]);
    srm_valence_color(4, 1, c); /* regular boundary vertex */
    assert_memory_equal(c, n, sizeof c);
    srm_valence_color(3, 0, c);
    assert_true(c[2] > c[0] && c[2] > c[1]); /* blue */
    srm_valence_color(4, 0, c);
    assert_true(c[2] > c[0] && c[2] > c[1]);
    srm_valence_color(5, 0, c);
    assert_true(c[1] > 0.5f && c[2] > 0.5f && c[0] < 0.2f); /* cyan */
    srm_valence_color(7, 0, c);
    assert_true(c[0] > 0.9f && c[1] > 0.4f && c[1] < 0.8f && c[2] < 0.3f); /* orange */
    srm_valence_color(9, 0, c);
    assert_true(c[0] > 0.7f && c[1] < 0.3f && c[2] < 0.3f); /* red */
    srm_valence_color(6, 1, c); /* boundary valence 6 counts as 8 */
    assert_true(c[0] > 0.7f && c[1] < 0.3f);
}

static void test_vertex_valence_of_grid(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_grid(&m, 4);
    uint32_t val[25];
    uint8_t bnd[25];
    SRM_ASSERT_OK(srm_vertex_valence(&m, val, bnd, NULL));
    for (int j = 0; j <= 4; j++)
        for (int i = 0; i <= 4; i++) {
            int v = 5 * j + i, edge = i == 0 || i == 4 || j == 0 || j == 4;
            assert_int_equal(bnd[v], edge);
            if (!edge) assert_int_equal(val[v], 6);
        }
    assert_int_equal(val[0], 3);  /* corner on the diagonal */
    assert_int_equal(val[4], 2);  /* corner off it */
    assert_int_equal(val[2], 4);  /* regular boundary vertex */
    srm_mesh_free(&m);
    /* a subdivided icosahedron: closed, 12 vertices of valence 5, all others 6 */
    SRM_ASSERT_OK(srm_procedural("@icosphere:2", &m, NULL));
    uint32_t *v = malloc(m.vertex_count * sizeof *v);
    uint8_t *b = malloc(m.vertex_count);
    assert_true(v && b);
    SRM_ASSERT_OK(srm_vertex_valence(&m, v, b, NULL));
    int fives = 0;
    for (size_t i = 0; i < m.vertex_count; i++) {
        assert_int_equal(b[i], 0);
        assert_true(v[i] == 5 || v[i] == 6);
        fives += v[i] == 5;
    }
    assert_int_equal(fives, 12);
    free(v);
    free(b);
    srm_mesh_free(&m);
}

/* Valence mode on the regular grid: its interior is neutral, i.e. looks exactly like shade. */
static void test_valence_render_neutral(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_grid(&m, 6);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 200;
    srm_image shade, val;
    render_ok(&m, &o, &shade);
    o.color = SRM_RENDER_VALENCE;
    o.legend = 0;
    render_ok(&m, &o, &val);
    assert_memory_equal(pixel(&shade, 100, 100), pixel(&val, 100, 100), 3);
    assert_memory_equal(pixel(&shade, 60, 120), pixel(&val, 60, 120), 3);
    /* the corner of valence 2 (bottom right, x = 1, y = 0) is red: valence 2 + 2 = 4 -> blue */
    const uint8_t *corner = pixel(&val, 187, 187);
    assert_true(corner[2] > corner[0]);
    srm_image_free(&shade);
    srm_image_free(&val);
    /* with the legend, the image keeps its size and the panel holds non-white text */
    o.legend = 1;
    render_ok(&m, &o, &val);
    int dark = 0;
    for (int y = 0; y < 200; y++)
        for (int x = 150; x < 200; x++) dark += pixel(&val, x, y)[1] < 60;
    assert_true(dark > 20);
    srm_image_free(&val);
    srm_mesh_free(&m);
}

static void test_vertex_and_scalar_colors(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_grid(&m, 2);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 100;
    srm_image shade, img;
    render_ok(&m, &o, &shade);
    double light = pixel(&shade, 50, 50)[1] / (255.0 * srm_render_neutral[1]);
    assert_true(light > 0.5 && light <= 1.0);

    set_colors(&m, 255, 0, 0);
    o.color = SRM_RENDER_VERTEX;
    render_ok(&m, &o, &img);
    const uint8_t *p = pixel(&img, 50, 50);
    SRM_ASSERT_NEAR(p[0], 255 * light, 1.5);
    assert_int_equal(p[1], 0);
    assert_int_equal(p[2], 0);
    srm_image_free(&img);

    double scalars[9];
    for (int v = 0; v < 9; v++) scalars[v] = 3.0;
    o.color = SRM_RENDER_SCALAR;
    o.scalars = scalars;
    o.legend = 0;
    for (int end = 0; end < 2; end++) {
        o.scalar_min = end ? 0.0 : 3.0;
        o.scalar_max = end ? 3.0 : 6.0; /* 3 is the top of [0,3], the bottom of [3,6] */
        render_ok(&m, &o, &img);
        float c[3];
        srm_colormap(end ? 1.0 : 0.0, c);
        p = pixel(&img, 50, 50);
        for (int k = 0; k < 3; k++) SRM_ASSERT_NEAR(p[k], 255 * c[k] * light, 1.5);
        srm_image_free(&img);
    }
    srm_image_free(&shade);
    srm_mesh_free(&m);
}

/* Tiles (labels) versus interpolated vertex colours on a 1 x 1 grid (two triangles) whose
 * left corners are red and right corners blue: label mode shows only pure red or blue
 * (shaded), split along lines; interpolation blends them to purple in the middle. */
static void test_tiles_are_crisp(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_grid(&m, 1);
    set_colors(&m, 255, 0, 0);
    for (int v = 1; v < 4; v += 2) m.colors[3 * v] = 0, m.colors[3 * v + 2] = 255; /* x = 1 */
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 100;
    o.flat = 1;
    srm_image tiles, smooth;
    o.color = SRM_RENDER_TILES;
    render_ok(&m, &o, &tiles);
    o.color = SRM_RENDER_VERTEX;
    render_ok(&m, &o, &smooth);
    /* near corners (0,1) and (1,0); pixel of (x, y): 5 + 90 x, 95 - 90 y */
    const uint8_t *left = pixel(&tiles, 10, 10), *right = pixel(&tiles, 89, 89);
    assert_true(left[0] > 150 && left[2] == 0);
    assert_true(right[2] > 150 && right[0] == 0);
    int mixed = 0;
    for (int y = 10; y < 90; y++)
        for (int x = 10; x < 90; x++) {
            const uint8_t *p = pixel(&tiles, x, y);
            mixed += p[0] > 0 && p[2] > 0;
        }
    assert_true(mixed <= 4 * 80); /* only the antialiased pixels along the splits */
    const uint8_t *mid = pixel(&smooth, 50, 30);
    assert_true(mid[0] > 60 && mid[2] > 60);
    SRM_ASSERT_NEAR(mid[0], mid[2], 8);
    srm_image_free(&tiles);
    srm_image_free(&smooth);
    srm_mesh_free(&m);
}

static void test_colormap_ends_and_order(void **state)
{
    (void)state;
    float lo[3], hi[3], c[3];
    srm_colormap(0, lo);
    srm_colormap(1, hi);
    double prev = -1;
    for (int i = 0; i <= 20; i++) { /* brightness increases along the map */
        srm_colormap(i / 20.0, c);
        double luma = 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2];
        assert_true(luma > prev);
        prev = luma;
    }
    srm_colormap(-5, c);
    assert_memory_equal(c, lo, sizeof c);
    srm_colormap(7, c);
    assert_memory_equal(c, hi, sizeof c);
    srm_colormap(NAN, c);
    assert_memory_equal(c, lo, sizeof c);
}

/* Checker texture with 2 squares per unit over u = x, v = y in [0,1]: the square [0,.5)^2
 * is light (as without texture), its neighbours are dark, the diagonal one light. */
static void test_checker_texture(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_grid(&m, 4);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 200;
    srm_image shade, img;
    render_ok(&m, &o, &shade);
    o.texture = SRM_TEXTURE_CHECKER;
    o.checker_scale = 2;
    render_ok(&m, &o, &img);
    /* pixel of (x, y): 10 + 180 x, 190 - 180 y */
    int light_xy[2][2] = {{55, 145}, {145, 55}}, dark_xy[2][2] = {{145, 145}, {55, 55}};
    for (int i = 0; i < 2; i++) {
        assert_memory_equal(pixel(&img, light_xy[i][0], light_xy[i][1]),
                            pixel(&shade, light_xy[i][0], light_xy[i][1]), 3);
        const uint8_t *d = pixel(&img, dark_xy[i][0], dark_xy[i][1]);
        const uint8_t *s = pixel(&shade, dark_xy[i][0], dark_xy[i][1]);
        assert_true(d[1] < 0.5 * s[1]);
    }
    srm_image_free(&img);
    /* automatic scale: 6 squares across [0,1], i.e. 30 px each; along the row y = 1/12 the
     * squares alternate light, dark, light, ... starting light at x = 0 */
    o.checker_scale = 0;
    render_ok(&m, &o, &img);
    for (int k = 0; k < 6; k++) {
        int x = 10 + 30 * k + 15, y = 190 - 15;
        const uint8_t *p = pixel(&img, x, y), *s = pixel(&shade, x, y);
        if (k % 2)
            assert_true(p[1] < 0.5 * s[1]);
        else
            assert_memory_equal(p, s, 3);
    }
    srm_image_free(&img);
    srm_image_free(&shade);
    srm_mesh_free(&m);
}

static void test_overlay_edges_drawn(void **state)
{
    (void)state;
    srm_mesh m = {0}, base = {0};
    make_grid(&m, 8);
    make_grid(&base, 1); /* two triangles: outline and one diagonal */
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 200;
    o.overlay = &base;
    srm_image img;
    render_ok(&m, &o, &img);
    const uint8_t *d = pixel(&img, 100, 100); /* on the diagonal (0,0)-(1,1) */
    assert_true(d[0] > 150 && d[1] < 80 && d[2] < 80);
    srm_image_free(&img);
    o.overlay_color[0] = 0, o.overlay_color[1] = 200, o.overlay_color[2] = 0;
    render_ok(&m, &o, &img);
    d = pixel(&img, 100, 100);
    assert_true(d[0] < 80 && d[1] > 150 && d[2] < 80); /* mostly covered by the 2 px line */
    const uint8_t *off = pixel(&img, 60, 100);
    assert_true(off[0] == off[1] || abs(off[0] - off[1]) < 10);
    srm_image_free(&img);
    srm_mesh_free(&base);
    srm_mesh_free(&m);
}

/* An icosahedron's edges over the sphere it is inscribed in: straight, they are chords under
 * the surface and only their ends show; snapped onto the surface they show along their whole
 * length (the front half of the 30 edges). */
static int red_pixels(const srm_image *img)
{
    int n = 0;
    for (int i = 0; i < img->width * img->height; i++) {
        const uint8_t *p = img->rgb + 3 * i;
        n += p[0] > 150 && p[1] < 90 && p[2] < 90;
    }
    return n;
}

static void test_overlay_snapped_onto_surface(void **state)
{
    (void)state;
    srm_mesh sphere = {0}, ico = {0};
    SRM_ASSERT_OK(srm_procedural("@icosphere:4", &sphere, NULL));
    SRM_ASSERT_OK(srm_procedural("@icosphere:0", &ico, NULL));
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 200;
    o.overlay = &ico;
    srm_image snapped, straight;
    render_ok(&sphere, &o, &snapped);
    o.overlay_snap = 0;
    render_ok(&sphere, &o, &straight);
    /* the sphere's radius is 90 px: an edge (63.4 degrees of arc) is ~100 px long, drawn 2 px
     * wide; about 15 edges face the camera, foreshortened */
    int a = red_pixels(&snapped), b = red_pixels(&straight);
    assert_true(a > 1500);
    assert_true(b * 3 < a);
    srm_image_free(&snapped);
    srm_image_free(&straight);
    srm_mesh_free(&sphere);
    srm_mesh_free(&ico);
}

/* ---- grid, PNG, determinism, validation ----------------------------------------------- */

static void test_grid_views(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_cube(&m, 0);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = 200;
    o.height = 160;
    o.grid = 1;
    srm_image img;
    render_ok(&m, &o, &img);
    for (int q = 0; q < 4; q++) { /* each quadrant's centre shows the cube */
        int x = (q % 2) * 100 + 50, y = (q / 2) * 80 + 40;
        assert_false(is_white(pixel(&img, x, y)));
        assert_true(is_white(pixel(&img, (q % 2) * 100 + 1, (q / 2) * 80 + 1)));
    }
    srm_image_free(&img);
    srm_mesh_free(&m);
}

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static void test_png_written(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_cube(&m, 0);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = 123;
    o.height = 45;
    srm_image img;
    render_ok(&m, &o, &img);
    const char *path = srm_test_tmpfile("cube.png");
    SRM_ASSERT_OK(srm_image_write_png(&img, path, NULL));
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    uint8_t head[33];
    assert_int_equal(fread(head, 1, sizeof head, f), sizeof head);
    fclose(f);
    static const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    assert_memory_equal(head, signature, 8);
    assert_int_equal(be32(head + 8), 13);
    assert_memory_equal(head + 12, "IHDR", 4);
    assert_int_equal(be32(head + 16), 123);
    assert_int_equal(be32(head + 20), 45);
    assert_int_equal(head[24], 8); /* bit depth */
    assert_int_equal(head[25], 2); /* RGB */
    srm_error err;
    srm_image empty = {0};
    assert_int_equal(srm_image_write_png(&empty, path, &err), SRM_ERR_INVALID);
    assert_int_equal(srm_image_write_png(&img, "/nonexistent-dir/x.png", &err), SRM_ERR_IO);
    srm_image_free(&img);
    srm_mesh_free(&m);
}

static void test_deterministic_across_threads(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_grid(&m, 12);
    for (size_t v = 0; v < m.vertex_count; v++) /* a bumpy, self-occluding sheet */
        m.positions[3 * v + 2] = 0.3 * sin(9 * m.positions[3 * v]) * cos(7 * m.positions[3 * v + 1]);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 150;
    o.wireframe = 1;
    o.azimuth = 30;
    o.elevation = 50;
    srm_image a, b;
    render_ok(&m, &o, &a);
#ifdef _OPENMP
    int threads = omp_get_max_threads();
    omp_set_num_threads(threads > 1 ? 1 : 3);
#endif
    render_ok(&m, &o, &b);
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    assert_memory_equal(a.rgb, b.rgb, 3 * 150 * 150);
    srm_image_free(&a);
    srm_image_free(&b);
    srm_mesh_free(&m);
}

static void test_invalid_inputs(void **state)
{
    (void)state;
    srm_mesh m = {0};
    make_cube(&m, 0);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 32;
    srm_image img;
    srm_error err;
    o.color = SRM_RENDER_VERTEX; /* the cube has no colours */
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "colour"));
    assert_null(img.rgb);
    o.color = SRM_RENDER_SCALAR;
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    o.color = SRM_RENDER_SHADE;
    o.texture = SRM_TEXTURE_CHECKER;
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "texture"));
    o.texture = SRM_TEXTURE_NONE;
    o.width = 0;
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    o.width = 32;
    o.supersample = 9;
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    o.supersample = 2;
    m.triangles[5] = 8;
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    assert_non_null(strstr(err.message, "face 1"));
    m.triangles[5] = 1;
    m.positions[4] = NAN;
    assert_int_equal(srm_render(&m, &o, &img, &err), SRM_ERR_INVALID);
    srm_mesh_free(&m);
    /* an empty mesh gives a white picture */
    srm_mesh empty = {0};
    render_ok(&empty, &o, &img);
    for (int i = 0; i < 32 * 32; i++) assert_true(is_white(img.rgb + 3 * i));
    srm_image_free(&img);
}

/* Degenerate faces (a repeated corner, collinear corners) and an unused far-away vertex are
 * drawn without trouble in every mode (ASan/UBSan watch), and the far vertex does not shrink
 * the fitted picture: the good triangle still spans the fitted width. */
static void test_degenerate_faces(void **state)
{
    (void)state;
    srm_mesh m = {0};
    SRM_ASSERT_OK(srm_mesh_init(&m, 6, 4));
    const double p[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 0, 0}, {1e6, 1e6, 1e6}};
    const uint32_t t[4][3] = {{0, 1, 2}, {0, 0, 1}, {1, 3, 4}, {2, 2, 2}};
    memcpy(m.positions, p, sizeof p);
    memcpy(m.triangles, t, sizeof t);
    set_colors(&m, 10, 200, 10);
    srm_render_options o;
    srm_render_options_default(&o);
    o.width = o.height = 80;
    for (int mode = 0; mode < 5; mode++) {
        o.color = (srm_render_color)mode;
        double scalars[6] = {0, 1, 2, 3, 4, 5};
        o.scalars = scalars;
        o.wireframe = mode % 2;
        o.overlay = mode == 3 ? &m : NULL;
        srm_image img;
        render_ok(&m, &o, &img);
        int xmin = 80, xmax = -1;
        for (int y = 0; y < 80; y++)
            for (int x = 0; x < 80; x++)
                if (!is_white(pixel(&img, x, y))) {
                    if (x < xmin) xmin = x;
                    if (x > xmax) xmax = x;
                }
        SRM_ASSERT_NEAR(xmin, 4, 2); /* the corners span x in [0, 3]: 72 px from 4 to 76 */
        if (!o.wireframe) assert_true(xmax < 40); /* only the triangle over [0, 1] has area;
                                                   * edges of the others are drawn though */
        srm_image_free(&img);
    }
    srm_mesh_free(&m);
}

/* ---- font ----------------------------------------------------------------------------- */

static void test_font(void **state)
{
    (void)state;
    int w = 40, h = 30;
    uint8_t *buf = calloc((size_t)(w * h * 3), 1);
    assert_non_null(buf);
    const uint8_t white[3] = {255, 255, 255};
    const uint8_t *glyph = srm_font_glyph('8');
    int bits = 0;
    for (int r = 0; r < SRM_FONT_GLYPH_H; r++)
        for (int c = 0; c < SRM_FONT_GLYPH_W; c++) bits += (glyph[r] >> c) & 1;
    assert_true(bits > 10);
    srm_font_draw(buf, w, h, 3, 4, "8", 2, white);
    int lit = 0, xmin = w, ymin = h;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (buf[3 * (y * w + x)]) {
                lit++;
                if (x < xmin) xmin = x;
                if (y < ymin) ymin = y;
            }
    assert_int_equal(lit, 4 * bits);
    assert_int_equal(ymin, 4);
    assert_true(xmin >= 3);
    /* clipped at the buffer's edges without writing outside it (ASan watches) */
    srm_font_draw(buf, w, h, -7, 25, "Wg~?\x01", 3, white);
    assert_int_equal(srm_font_text_width("ab", 1), 11);
    assert_int_equal(srm_font_text_width("ab\nlonger", 2), 2 * (6 * 6 - 1));
    assert_int_equal(srm_font_text_height("a\nb", 1), 9 + 7);
    assert_null(srm_font_glyph('\n'));
    for (char c = 32; c < 127; c++) assert_non_null(srm_font_glyph(c));
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cube_front_rectangle),
        cmocka_unit_test(test_views_of_cube_are_squares),
        cmocka_unit_test(test_crease_angle),
        cmocka_unit_test(test_hidden_triangle),
        cmocka_unit_test(test_wireframe_grid_pixels),
        cmocka_unit_test(test_wireframe_hidden_edges),
        cmocka_unit_test(test_valence_colors),
        cmocka_unit_test(test_vertex_valence_of_grid),
        cmocka_unit_test(test_valence_render_neutral),
        cmocka_unit_test(test_vertex_and_scalar_colors),
        cmocka_unit_test(test_tiles_are_crisp),
        cmocka_unit_test(test_colormap_ends_and_order),
        cmocka_unit_test(test_checker_texture),
        cmocka_unit_test(test_overlay_edges_drawn),
        cmocka_unit_test(test_overlay_snapped_onto_surface),
        cmocka_unit_test(test_grid_views),
        cmocka_unit_test(test_png_written),
        cmocka_unit_test(test_deterministic_across_threads),
        cmocka_unit_test(test_invalid_inputs),
        cmocka_unit_test(test_degenerate_faces),
        cmocka_unit_test(test_font),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
