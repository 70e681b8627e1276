/* srmesh — semi-regular remeshing of triangle meshes.
 *
 * The one public header of libsrmesh. Data structs are plain and transparent; every struct that
 * owns memory has a NULL-safe srm_*_free. Every fallible function returns srm_status and fills an
 * optional srm_error. The library never prints, exits or aborts on bad input.
 *
 * Conventions: positions are double[3] per vertex, triangles uint32_t[3] per face, counter-
 * clockwise seen from outside. Indices are 0-based.
 */
#ifndef SRMESH_H
#define SRMESH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SRM_VERSION_MAJOR 0
#define SRM_VERSION_MINOR 1
#define SRM_VERSION_PATCH 0
#define SRM_VERSION_STRING "0.1.0"

/* ------------------------------------------------------------------------------------------ */
/* Status and errors                                                                          */
/* ------------------------------------------------------------------------------------------ */

typedef enum srm_status {
    SRM_OK = 0,
    SRM_ERR_IO,          /* a file could not be opened, read or written */
    SRM_ERR_PARSE,       /* malformed file content */
    SRM_ERR_INVALID,     /* invalid argument or option value */
    SRM_ERR_NOMEM,       /* an allocation failed */
    SRM_ERR_TOPOLOGY,    /* the mesh's topology is not supported by the requested operation */
    SRM_ERR_UNSUPPORTED, /* a valid but unsupported feature (file variant, property type) */
    SRM_ERR_NUMERIC,     /* a numerical method failed (singular system, no convergence) */
    SRM_ERR_INTERNAL     /* a broken internal invariant: a bug, please report it */
} srm_status;

/* A short constant English name of a status, e.g. "parse error". */
const char *srm_status_str(srm_status status);

/* Filled by failing functions when the caller passes one. `message` is a complete sentence
 * that names the file, the place (line or byte offset) and the problem where they apply. */
typedef struct srm_error {
    srm_status status;
    char message[1024];
    char file[512]; /* file name, empty when not about a file */
    long line;      /* 1-based text line, 0 when not applicable */
    long long offset; /* byte offset in a binary file, -1 when not applicable */
} srm_error;

/* ------------------------------------------------------------------------------------------ */
/* Memory                                                                                     */
/* ------------------------------------------------------------------------------------------ */

/* Every allocation of the library goes through these hooks. Set them before any other call
 * (process-wide; meant for embedding applications and for failure-injection tests). NULL
 * restores the C library's malloc/realloc/free. */
typedef struct srm_allocator {
    void *(*malloc_fn)(size_t size, void *user);
    void *(*realloc_fn)(void *ptr, size_t size, void *user);
    void (*free_fn)(void *ptr, void *user);
    void *user;
} srm_allocator;
void srm_set_allocator(const srm_allocator *allocator);

/* ------------------------------------------------------------------------------------------ */
/* Mesh                                                                                       */
/* ------------------------------------------------------------------------------------------ */

typedef struct srm_mesh {
    size_t vertex_count;
    size_t face_count;
    double *positions;   /* 3 * vertex_count */
    uint32_t *triangles; /* 3 * face_count */
    double *texcoords;   /* optional (NULL): 2 per vertex */
    uint8_t *colors;     /* optional (NULL): RGB per vertex */
} srm_mesh;

/* Allocates positions and triangles (uninitialized) for the given counts; optional arrays
 * stay NULL. On failure the mesh is left empty. */
srm_status srm_mesh_init(srm_mesh *mesh, size_t vertex_count, size_t face_count);
/* Frees all arrays and zeroes the struct; NULL-safe. */
void srm_mesh_free(srm_mesh *mesh);
/* Deep copy (including optional arrays). */
srm_status srm_mesh_copy(srm_mesh *dst, const srm_mesh *src);

/* ------------------------------------------------------------------------------------------ */
/* Reading and writing mesh files (OBJ, OFF, PLY, STL)                                        */
/* ------------------------------------------------------------------------------------------ */

typedef enum srm_format {
    SRM_FORMAT_AUTO = 0, /* from the extension when reading a path, else from the content */
    SRM_FORMAT_OBJ,
    SRM_FORMAT_OFF,
    SRM_FORMAT_PLY,
    SRM_FORMAT_STL
} srm_format;

/* The format named by a path's extension (.obj .off .ply .stl, case-insensitive); AUTO when
 * the extension is none of these. */
srm_format srm_format_from_path(const char *path);
/* "obj", "off", "ply", "stl" or "auto". */
const char *srm_format_name(srm_format format);

/* What a reader did besides parsing. Readers keep unreferenced vertices and degenerate or
 * duplicate faces as they are (see validation and cleaning); only STL positions are welded. */
typedef struct srm_read_report {
    size_t polygons_triangulated; /* faces with more than 3 corners, fan-triangulated */
    size_t welded_vertices;       /* STL: corners merged into an existing vertex by exact position */
    int has_texcoords;            /* mesh->texcoords was filled */
    int has_colors;               /* mesh->colors was filled */
    srm_format format;            /* the format that was read */
    int binary;                   /* 1 for binary PLY/STL */
    size_t bytes;                 /* size of the input */
    size_t texcoords_dropped;     /* OBJ: vertices whose corners use different vt (texture seams),
                                   * or vt on some corners only; texcoords are then not read */
} srm_read_report;

/* Reads a mesh file whose format is given by its extension (by its content when the extension
 * is unknown). OBJ/OFF/PLY polygons are fan-triangulated. On failure the mesh is empty and err
 * names the file, the line (text) or byte offset (binary) and the problem. */
srm_status srm_read_mesh(const char *path, srm_mesh *mesh, srm_read_report *report /*nullable*/,
                         srm_error *err);
/* The same from memory; `format` AUTO detects it from the content; `name` is used in messages. */
srm_status srm_read_mesh_memory(const void *data, size_t size, srm_format format, const char *name,
                                srm_mesh *mesh, srm_read_report *report, srm_error *err);

typedef struct srm_write_options {
    int ascii; /* PLY: 0 = binary little endian (default), 1 = ascii. OBJ/OFF are always ASCII,
                * STL always binary. */
} srm_write_options;
void srm_write_options_default(srm_write_options *opt);
/* Writes in the format named by the path's extension, through a temporary file renamed into
 * place: a failure never leaves a partial file nor damages an existing one. ASCII numbers are
 * written with the fewest digits that read back exactly. Texcoords and colors are written when
 * present (OBJ vt and "v x y z r g b"; OFF as STOFF/COFF; PLY s/t and red/green/blue);
 * STL stores float32 positions. */
srm_status srm_write_mesh(const char *path, const srm_mesh *mesh, const srm_write_options *opt /*nullable*/,
                          srm_error *err);
/* A file path, or a built-in model spec starting with '@' (then calls srm_procedural). */
srm_status srm_load_mesh(const char *spec, srm_mesh *mesh, srm_read_report *report /*nullable*/,
                         srm_error *err);

/* SRM_SECTION_IO */

/* SRM_SECTION_TOPOLOGY */

/* SRM_SECTION_METRIC */

/* ------------------------------------------------------------------------------------------ */
/* Pictures: a small software rasterizer (z-buffer, Lambert headlight, wireframe, 2x2 SSAA)  */
/* ------------------------------------------------------------------------------------------ */

typedef enum srm_render_color {
    SRM_RENDER_SHADE = 0, /* light grey, shaded */
    SRM_RENDER_VERTEX,    /* the mesh's per-vertex colours (mesh->colors, e.g. tile labels) */
    SRM_RENDER_VALENCE,   /* valence: 6 (4 on the boundary) neutral grey; <=4 blue, 5 cyan,
                           * 7 orange, >=8 red (boundary vertices count 2 more); with a legend */
    SRM_RENDER_SCALAR     /* options.scalars per vertex through a colour map, with a colour bar */
} srm_render_color;

typedef enum srm_render_texture {
    SRM_TEXTURE_NONE = 0,
    SRM_TEXTURE_CHECKER /* checkerboard of mesh->texcoords (shows a parameterization) */
} srm_render_texture;

/* A picture's camera looks at the mesh from the direction (azimuth, elevation): azimuth 0,
 * elevation 0 looks at the front (from +z, +y up); azimuth 90 from +x (the right side);
 * elevation 90 from +y (the top). The projection is orthographic, fitted so that the mesh's
 * bounding box (projected) fills SRM_RENDER_FILL of the smaller image side, centred. */
#define SRM_RENDER_FILL 0.9

typedef struct srm_render_options {
    int width, height;         /* image size in pixels: 1024 x 1024 */
    double azimuth, elevation; /* degrees: 0, 0 (front) */
    int grid;                  /* 0; 1: four views (front, right, top, iso) in a 2x2 grid */
    int flat;                  /* 0: smooth shading (vertex normals); 1: flat (face normals) */
    int wireframe;             /* 0; 1: draw the mesh's edges */
    double line_width;         /* width of drawn edges in pixels: 1.0 */
    srm_render_color color;    /* SRM_RENDER_SHADE */
    const double *scalars;     /* SRM_RENDER_SCALAR: one value per vertex (NULL otherwise) */
    double scalar_min, scalar_max; /* colour-map range; both 0 (default): min(0, smallest) to
                                    * the largest value */
    const char *scalar_label;  /* colour-bar title, e.g. "distance": NULL (none) */
    srm_render_texture texture; /* SRM_TEXTURE_NONE */
    double checker_scale;      /* checker squares per unit of texture coordinate: 8 */
    const srm_mesh *overlay;   /* NULL; else this mesh's edges are drawn over the picture */
    double overlay_bias;       /* depth tolerance of overlay edges, relative to the bounding-box
                                * diagonal (coarse edges cut under the surface): 0.01 */
    int supersample;           /* samples per pixel side, 1..4: 2 (4 samples per pixel) */
    int legend;                /* 1: draw the colour mode's legend or colour bar, if any */
} srm_render_options;
void srm_render_options_default(srm_render_options *opt);

/* Named views: "front", "back", "left", "right", "top", "bottom", "iso". Returns false for
 * any other name. */
int srm_render_view_angles(const char *name, double *azimuth, double *elevation);

typedef struct srm_image {
    int width, height;
    uint8_t *rgb; /* 3 bytes per pixel, rows top to bottom */
} srm_image;
void srm_image_free(srm_image *image);

/* Renders the mesh (white background) into a new image. Fails with SRM_ERR_INVALID on bad
 * options, out-of-range indices, non-finite positions, or a colour mode / texture whose data
 * the mesh lacks (colors, texcoords, scalars). Deterministic whatever the thread count. */
srm_status srm_render(const srm_mesh *mesh, const srm_render_options *opt, srm_image *image,
                      srm_error *err);
/* Writes the image as PNG (atomically: a temporary file renamed into place). */
srm_status srm_image_write_png(const srm_image *image, const char *path, srm_error *err);

/* SRM_SECTION_RENDER */

/* SRM_SECTION_REMESH */

#ifdef __cplusplus
}
#endif
#endif /* SRMESH_H */
