/* Internal pieces of the software rasterizer behind srm_render (include/srmesh.h): camera
 * fitting, z-buffer rasterization of triangles and depth-tested edges into a supersampled
 * buffer, per-sample shading and the colour maps and legends. */
#ifndef SRM_RENDER_H
#define SRM_RENDER_H

#include "core/core.h"

/* ---- camera (camera.c) ---------------------------------------------------------------- */

/* An orthographic view. Screen coordinates are in samples (x right, y down); depth is the
 * distance along `dir` (towards the camera) from the mesh's centre, so larger is nearer. */
typedef struct srm_view {
    double right[3], up[3], dir[3];
    double light[3];        /* headlight: towards the camera, slightly from the upper left */
    double scale;           /* samples per model unit */
    double center_r, center_u; /* projected centre of the bounding box */
    double center_d;        /* its depth: subtracted, so float depths keep their precision
                             * far from the origin */
    double half_w, half_h;  /* viewport centre in samples */
} srm_view;

/* Sets up the view from (azimuth, elevation) in degrees, with the screen-space bounding box
 * of the mesh's faces filling SRM_RENDER_FILL of the viewport (width x height samples). */
void srm_view_setup(srm_view *view, double azimuth, double elevation, const srm_mesh *mesh,
                    int width, int height);
/* Projects p to (x, y, depth). */
void srm_view_project(const srm_view *view, const double p[3], double out[3]);

/* ---- sample buffer and rasterization (raster.c) ---------------------------------------- */

enum { SRM_WIRE_NONE = 0, SRM_WIRE_MESH = 1, SRM_WIRE_OVERLAY = 2 };

typedef struct srm_samples {
    int width, height; /* in samples */
    float *depth;      /* -INFINITY where nothing was drawn */
    uint32_t *face;    /* SRM_NONE where nothing was drawn */
    uint8_t *wire;     /* SRM_WIRE_* of the edge drawn over each sample */
} srm_samples;

srm_status srm_samples_init(srm_samples *s, int width, int height, srm_error *err);
void srm_samples_free(srm_samples *s);

/* Draws the faces into the z-buffer, restricted to sample rows [row0, row1) (one band per
 * thread: every band sees the faces in index order, so the result does not depend on the
 * banding). `screen` holds projected (x, y, depth) per vertex. Nearest face wins; on equal
 * depth the first face. Zero-area faces are skipped. */
void srm_raster_faces(srm_samples *s, const double *screen, const uint32_t *triangles,
                      size_t face_count, int row0, int row1);

/* Marks the samples within half_width of the mesh's edges with `mark` where the edge is
 * visible: the sample shows one of the edge's own faces, shows nothing, or the edge is at
 * most `bias` behind the sample's depth. Face f draws its side k (from corner k to k + 1)
 * when bit k of owned[f] is set. Rows [row0, row1) only. */
void srm_raster_edges(srm_samples *s, const double *screen, const uint32_t *triangles,
                      size_t face_count, const uint8_t *owned, double half_width,
                      double bias, uint8_t mark, int row0, int row1);
/* Which face draws each edge: the lowest-numbered face having both its vertices (whatever the
 * orientation), so every edge is drawn once. */
srm_status srm_edge_owners(const srm_mesh *mesh, uint8_t *owned, srm_error *err);

/* Marks the samples within half_width of the segments (pairs of indices into screen) where
 * they are at most `bias` behind the sample's depth or over the background. */
void srm_raster_segments(srm_samples *s, const double *screen, const uint32_t *segments,
                         size_t segment_count, double half_width, double bias, uint8_t mark,
                         int row0, int row1);

/* ---- overlay (overlay.c) --------------------------------------------------------------- */

typedef struct srm_polylines {
    double *points; /* 3 per point */
    size_t point_count;
    uint32_t *segments; /* 2 point indices per segment */
    size_t segment_count;
} srm_polylines;

/* The overlay's unique edges as segments. With snap, every edge is split into pieces of at
 * most `piece` (model units) whose points, and the overlay's vertices, are moved to their
 * closest points on `surface`. */
srm_status srm_overlay_polylines(const srm_mesh *overlay, const srm_mesh *surface, int snap,
                                 double piece, srm_polylines *out, srm_error *err);
void srm_polylines_free(srm_polylines *p);

/* ---- colours (colormap.c) -------------------------------------------------------------- */

/* The neutral surface colour of SRM_RENDER_SHADE (and of regular vertices by valence). */
extern const float srm_render_neutral[3];

/* Colour of a vertex of the given valence (boundary: 1 when on the boundary, where the
 * regular valence is 4 instead of 6). */
void srm_valence_color(uint32_t valence, int boundary, float rgb[3]);
/* Legend entries of the valence colours: count, and for entry i its label and colour. */
int srm_valence_legend_count(void);
const char *srm_valence_legend_entry(int i, float rgb[3]);

/* Valence (number of distinct neighbours) and boundary flag (1 when on an edge used by one
 * face) of every vertex. */
srm_status srm_vertex_valence(const srm_mesh *mesh, uint32_t *valence, uint8_t *boundary,
                              srm_error *err);

/* The colour map of SRM_RENDER_SCALAR for t in [0, 1] (clamped): dark blue - teal - yellow
 * (viridis-like, readable in grey). */
void srm_colormap(double t, float rgb[3]);

/* ---- shading normals (normals.c) ------------------------------------------------------- */

/* Faces around each vertex in face order: first[v] .. first[v + 1] index into faces (CSR;
 * first has vertex_count + 2 entries). Both freed by the caller with srm_free, also on
 * failure. */
srm_status srm_vertex_faces(const srm_mesh *mesh, uint32_t **first, uint32_t **faces,
                            srm_error *err);

/* Unit shading normals of the face corners: corner i (= 3 face + k) uses normals + 3 idx with
 * idx = corner[i], or idx = the corner's vertex when corner is NULL (a mesh without creases
 * needs no more than its vertex normals). */
typedef struct srm_normals {
    float *normals;
    uint32_t *corner;
} srm_normals;

/* Faces around a corner's vertex within crease_degrees of the corner's face are averaged
 * (area-weighted). A corner whose faces all have zero area gets a zero normal (shading then
 * falls back to the face normal). */
srm_status srm_corner_normals(const srm_mesh *mesh, double crease_degrees, srm_normals *out,
                              srm_error *err);
void srm_normals_free(srm_normals *n);

/* ---- shading (shade.c) ----------------------------------------------------------------- */

typedef struct srm_shade_ctx {
    const srm_mesh *mesh;
    const srm_view *view;
    const double *screen;       /* projected vertices */
    const srm_normals *normals; /* smooth shading; NULL for flat */
    const float *vertex_rgb;    /* 3 per vertex base colours, NULL in scalar mode */
    int nearest_corner;         /* colour of the face's nearest corner instead of interpolated
                                 * (valence: each vertex shows as a cell, not a blurred dot) */
    float overlay_rgb[3];
    const double *scalars;      /* scalar mode */
    double scalar_min, scalar_max;
    int checker;                /* texture checker on mesh->texcoords */
    double checker_scale;
    const srm_samples *samples;
    int supersample;
} srm_shade_ctx;

/* Resolves output pixel rows [row0, row1) of the view (each pixel the mean of its
 * supersample x supersample shaded samples) into the image region whose top-left pixel is
 * `dst` (image row stride `stride` bytes). */
void srm_shade_rows(const srm_shade_ctx *ctx, uint8_t *dst, size_t stride, int pixel_width,
                    int row0, int row1);

/* ---- legends (legend.c) ---------------------------------------------------------------- */

/* Width in pixels of the legend panel at the image's right side (0: no legend). */
int srm_legend_width(const srm_render_options *opt, double scalar_min, double scalar_max);
/* Draws the legend into the panel (the rightmost `panel_width` columns). */
void srm_legend_draw(uint8_t *rgb, int width, int height, int panel_width,
                     const srm_render_options *opt, double scalar_min, double scalar_max);

#endif
