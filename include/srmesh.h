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

/* ------------------------------------------------------------------------------------------ */
/* Built-in models, validation and cleaning                                                   */
/* ------------------------------------------------------------------------------------------ */

/* Built-in models: "@icosphere", "@icosphere:4", "@torus", "@genus:3", "@disk", "@cylinder",
 * "@bumpy", ... Parameters follow a ':' separated by ','; an empty or missing one takes its
 * default (srm_procedural_help lists them). Every model is manifold, free of degenerate
 * triangles and wound counter-clockwise seen from outside (the disk faces +z). Bad names or
 * parameters give SRM_ERR_INVALID with a message; on failure the mesh is empty. */
srm_status srm_procedural(const char *spec, srm_mesh *mesh, srm_error *err);
/* Multi-line list of the specs with their parameters and defaults (static text). */
const char *srm_procedural_help(void);

typedef enum srm_orientation {
    SRM_ORIENTATION_OPEN = 0, /* the mesh has boundary or non-manifold edges: not decided */
    SRM_ORIENTATION_OUT,      /* closed, consistently oriented, positive signed volume */
    SRM_ORIENTATION_IN,       /* closed, consistently oriented, negative signed volume */
    SRM_ORIENTATION_UNKNOWN   /* closed but inconsistently oriented, or zero (or overflowing) volume */
} srm_orientation;
/* "open", "out", "in", "unknown". */
const char *srm_orientation_str(srm_orientation orientation);

/* One connected component (faces connected through shared vertices). */
typedef struct srm_component_report {
    size_t vertex_count; /* vertices used by the component's faces */
    size_t face_count;
    size_t edge_count;
    size_t boundary_loop_count;
    long euler;         /* V - E + F of the component */
    int genus_defined;  /* 1 when the component is manifold and consistently oriented */
    long genus;         /* (2 - euler - boundary_loops) / 2 when genus_defined, else -1 */
    double signed_volume;
} srm_component_report;

/* Everything `srmesh info` prints. Filled by srm_mesh_analyze for any triangle soup.
 * Definitions:
 * - "proper" faces have three distinct in-range vertex indices; the topology (edges, fans,
 *   components, boundary loops, euler) is that of the proper faces. Faces with an index out of
 *   range are counted in invalid_faces and otherwise ignored.
 * - a face is degenerate when it repeats a vertex index or its area is zero up to the relative
 *   tolerance SRM_DEGENERATE_TOLERANCE: |(b-a) x (c-a)| <= tol * (longest edge)^2, i.e. its
 *   height is below tol times its longest edge. Faces with a non-finite corner are not tested.
 * - duplicate faces use the same vertex set as an earlier face (whatever the order); each copy
 *   after the first counts once.
 * - an edge with more than 2 faces is non-manifold; an edge with 2 faces that both run it in
 *   the same direction is inconsistently oriented.
 * - a vertex is non-manifold (pinched) when its faces, linked through the edges they share
 *   around it, form more than one fan (e.g. two cones touching at their apex, or two boundary
 *   fans at one vertex).
 * - boundary loops are the connected chains of edges that have exactly one face.
 * - euler = used vertices - edges + proper faces; genus is only defined for a single component
 *   that is manifold and consistently oriented (then (2 - euler - boundary_loops) / 2). */
#define SRM_DEGENERATE_TOLERANCE 1e-12
typedef struct srm_mesh_report {
    size_t vertex_count;
    size_t used_vertex_count;
    size_t face_count;
    size_t edge_count;          /* unique undirected edges of the proper faces */
    size_t boundary_edge_count; /* edges with exactly one face */
    size_t non_manifold_edge_count;
    size_t non_manifold_vertex_count;
    size_t inconsistent_edge_count;
    size_t degenerate_face_count;      /* repeated index or zero area */
    size_t repeated_index_face_count;  /* the part of degenerate_face_count that repeats an index */
    size_t duplicate_face_count;
    size_t unreferenced_vertex_count;
    size_t nonfinite_vertex_count;     /* a NaN or infinite coordinate (any vertex) */
    size_t invalid_face_count;         /* an index >= vertex_count */
    size_t coincident_vertex_count;    /* finite vertices repeating the exact position of an earlier
                                        * vertex (vertex count - distinct positions, over finite ones) */
    size_t component_count;
    size_t boundary_loop_count;
    long euler;
    int manifold;    /* 1: no non-manifold edge or vertex, no invalid face */
    int oriented;    /* 1: no inconsistently oriented edge */
    int closed;      /* 1: no boundary edge (and at least one face) */
    int genus_defined;
    long genus;      /* see above; -1 when not defined */
    srm_component_report *components; /* component_count entries, largest (by faces) first */
    double signed_volume; /* sum over proper faces with finite corners; meaningful when closed */
    srm_orientation orientation;
    double bbox_min[3], bbox_max[3]; /* over finite used vertices (all zero when none) */
    double bbox_diagonal;
    double mean_edge_length;         /* over edges with finite ends */
    /* One example of each defect, for messages (SRM_NONE = UINT32_MAX when there is none). */
    uint32_t example_non_manifold_edge[2];
    uint32_t example_inconsistent_edge[2];
    uint32_t example_non_manifold_vertex;
    uint32_t example_degenerate_face;
    uint32_t example_duplicate_face;    /* the later copy */
    uint32_t example_unreferenced_vertex;
    uint32_t example_nonfinite_vertex;
    uint32_t example_invalid_face;
} srm_mesh_report;

/* Analyzes any triangle soup in O(n) (expected; per-vertex sorts are of a vertex's own edges)
 * without requiring it to be manifold. On failure (out of memory; 2^32-1 vertices or (2^32-1)/3
 * faces or more) the report is zeroed. Free with srm_mesh_report_free. */
srm_status srm_mesh_analyze(const srm_mesh *mesh, srm_mesh_report *report, srm_error *err);
void srm_mesh_report_free(srm_mesh_report *report);

typedef struct srm_clean_options {
    int weld_coincident_vertices;   /* 0: merge vertices with exactly equal positions */
    int drop_degenerate_faces;      /* 0: remove faces with a repeated index or zero area */
    int drop_duplicate_faces;       /* 1: remove later copies of a face's vertex set */
    int drop_unreferenced_vertices; /* 1: remove vertices no face uses (texcoords/colors follow) */
    int orient_outward;             /* 1: flip every face of a closed, manifold, consistently
                                     * oriented mesh whose signed volume is negative */
} srm_clean_options;
void srm_clean_options_default(srm_clean_options *opt);

typedef struct srm_clean_report {
    size_t welded_vertices;            /* vertices merged into another one */
    size_t removed_degenerate_faces;
    size_t removed_duplicate_faces;
    size_t removed_unreferenced_vertices;
    int flipped;                       /* 1 when the faces were flipped to face outward */
    double signed_volume_before;
    double signed_volume_after;
} srm_clean_report;

/* Cleans the mesh in place, in the order weld, degenerate, duplicate, unreferenced, orient.
 * Fails with SRM_ERR_INVALID when a face index is out of range (nothing is changed then).
 * The remaining faces and vertices keep their relative order. */
srm_status srm_mesh_clean(srm_mesh *mesh, const srm_clean_options *opt /*nullable: defaults*/,
                          srm_clean_report *report /*nullable*/, srm_error *err);

/* Removes the handles (tunnels) of a manifold, consistently oriented mesh that fit in a
 * geodesic ball of the given radius, smallest first (radius/8, /4, /2, then radius)
 * (topological noise of scans; beyond the paper): the
 * ball's faces are replaced by a fan per boundary loop around its centroid, so the Euler
 * characteristic rises by 2 per handle. Balls that would cut the surface in two (thin tubes)
 * or touch the surface boundary are left alone. The replaced faces' inner vertices stay in
 * the mesh unreferenced (srm_mesh_clean drops them); *removed counts the handles. Fails with
 * SRM_ERR_TOPOLOGY on a non-manifold mesh and SRM_ERR_INVALID on a radius that is not > 0. */
srm_status srm_remove_handles(srm_mesh *mesh, double radius, size_t *removed, srm_error *err);

/* SRM_SECTION_TOPOLOGY */

/* ------------------------------------------------------------------------------------------ */
/* Surface distance and mesh quality (DESIGN.md §7)                                           */
/* ------------------------------------------------------------------------------------------ */

/* Metro-style sampled surface distance (Cignoni et al. 1998). Each mesh is sampled at its used
 * vertices, along its edges (stratified by length) and over its faces (stratified by area,
 * uniform inside each face); every sample's distance to the other surface is exact (closest
 * point through a BVH). The sample of index k depends only on the seed and k, and the sums are
 * reduced in a fixed order, so the result is bit-identical for any thread count. */
typedef struct srm_distance_options {
    size_t samples; /* samples per direction; 0 = 10 x the larger face count (default 0) */
    uint64_t seed;  /* sampling seed (default 1) */
    int threads;    /* OpenMP threads; 0 = the OpenMP default (default 0) */
} srm_distance_options;
void srm_distance_options_default(srm_distance_options *opt);

typedef struct srm_distance_stats {
    double max;     /* the one-sided Hausdorff distance: the largest sample distance, refined
                     * by a dense search on the faces of the largest face samples */
    double mean;    /* mean sample distance */
    double rms;     /* root mean square sample distance */
    double max_rel, mean_rel, rms_rel; /* the same divided by the diagonal `diag` */
    double psnr;    /* 20 log10(diag / rms) in dB; INFINITY when rms == 0 */
    size_t samples; /* number of samples */
} srm_distance_stats;

typedef struct srm_distance_result {
    double diag;                 /* bounding-box diagonal of A's used vertices */
    srm_distance_stats forward;  /* samples on A, distances to B */
    srm_distance_stats backward; /* samples on B, distances to A */
    srm_distance_stats both;     /* two-sided: max of the maxima, the larger mean and the
                                  * larger rms (psnr from that rms), samples of both */
    double seconds;              /* wall time of the computation */
} srm_distance_result;

/* Two-sided distance between A and B (relative values use A's diagonal). opt may be NULL
 * (defaults). Fails with SRM_ERR_INVALID when a mesh has no faces of positive area, an index
 * out of range or a non-finite used coordinate. */
srm_status srm_mesh_distance(const srm_mesh *a, const srm_mesh *b, const srm_distance_options *opt,
                             srm_distance_result *result, srm_error *err);
/* One direction only: samples on `from`, distances to `to`; relative values use `diag`. */
srm_status srm_mesh_distance_one_sided(const srm_mesh *from, const srm_mesh *to,
                                       const srm_distance_options *opt, double diag,
                                       srm_distance_stats *stats, srm_error *err);
/* Exact distance from every vertex of `from` to the surface `to` (dist: from->vertex_count
 * entries, unused vertices included), e.g. to colour a render by error. threads as above. */
srm_status srm_vertex_distances(const srm_mesh *from, const srm_mesh *to, int threads,
                                double *dist, srm_error *err);

/* Output triangles whose normal disagrees with the input surface (DESIGN.md §7): for every
 * face of `output` with positive area, the input faces closest to its three vertices are found
 * and the face counts as flipped when the cosines between its unit normal and theirs sum below
 * 0 (for a remesh, whose vertices lie on the input, these are the faces the vertices lie on, so
 * a thin feature narrower than the face does not confuse the test). Degenerate faces on either
 * side are never counted. flags (nullable, output->face_count entries) gets 1 for flipped
 * faces, else 0. An output face spanning a sharp crease can legitimately disagree with all
 * three: read small numbers on CAD models with care. */
srm_status srm_count_flipped_faces(const srm_mesh *output, const srm_mesh *input, int threads,
                                   size_t *flipped, uint8_t *flags, srm_error *err);

#define SRM_HISTOGRAM_BINS 20
/* Bin i counts the values in [lo + i w, lo + (i+1) w), w = (hi - lo) / SRM_HISTOGRAM_BINS;
 * values below lo go to bin 0, values at or above hi to the last bin. */
typedef struct srm_histogram {
    double lo, hi;
    size_t count[SRM_HISTOGRAM_BINS];
} srm_histogram;

typedef struct srm_value_stats {
    size_t count;                   /* number of values (0: the rest is 0) */
    double min, median, mean, max;  /* median: the lower middle value for even counts */
    srm_histogram hist;
} srm_value_stats;

/* Triangle and vertex quality of a triangle soup (no manifoldness needed). Valence is the
 * number of distinct neighbours through edges; a boundary vertex is one on an edge with
 * exactly one face (its regular valence is 4, an interior vertex's is 6). */
typedef struct srm_quality_result {
    size_t faces, vertices;      /* faces, used vertices */
    size_t interior_vertices, boundary_vertices;
    size_t degenerate_faces;     /* repeated index or zero area (SRM_DEGENERATE_TOLERANCE) */
    srm_value_stats roundness;   /* per non-degenerate face: 2 inradius / circumradius (1 for
                                  * an equilateral triangle); histogram over [0, 1] */
    srm_value_stats area;        /* per face: area / mean face area; histogram over [0, 4] */
    srm_value_stats valence;          /* all used vertices; histogram bin i = valence i, the
                                       * last bin holds valence >= 19 */
    srm_value_stats valence_interior; /* interior vertices only (same bins) */
    srm_value_stats valence_boundary; /* boundary vertices only (same bins) */
    double regular_fraction;          /* interior vertices of valence 6 / interior vertices */
    double regular_boundary_fraction; /* boundary vertices of valence 4 / boundary vertices */
} srm_quality_result;

/* Fails with SRM_ERR_INVALID on an index out of range or a mesh without faces. */
srm_status srm_mesh_quality(const srm_mesh *mesh, srm_quality_result *result, srm_error *err);
/* Draws the roundness, area and valence histograms with labelled axes into a PNG. */
srm_status srm_quality_write_png(const srm_quality_result *result, const char *path,
                                 srm_error *err);

/* SRM_SECTION_METRIC */

/* ------------------------------------------------------------------------------------------ */
/* Pictures: a small software rasterizer (z-buffer, Lambert headlight, wireframe, 2x2 SSAA)  */
/* ------------------------------------------------------------------------------------------ */

typedef enum srm_render_color {
    SRM_RENDER_SHADE = 0, /* light grey, shaded */
    SRM_RENDER_VERTEX,    /* the mesh's per-vertex colours (mesh->colors), interpolated */
    SRM_RENDER_VALENCE,   /* valence: 6 (4 on the boundary) neutral grey; <=4 blue, 5 cyan,
                           * 7 orange, >=8 red (boundary vertices count 2 more); with a legend */
    SRM_RENDER_SCALAR,    /* options.scalars per vertex through a colour map, with a colour bar */
    SRM_RENDER_TILES      /* mesh->colors as labels (e.g. tiles): each point of a face takes
                           * its nearest corner's colour, so label regions stay crisp */
} srm_render_color;

typedef enum srm_render_texture {
    SRM_TEXTURE_NONE = 0,
    SRM_TEXTURE_CHECKER /* checkerboard of mesh->texcoords (shows a parameterization) */
} srm_render_texture;

/* A picture's camera looks at the mesh from the direction (azimuth, elevation): azimuth 0,
 * elevation 0 looks at the front (from +z, +y up); azimuth 90 from +x (the right side);
 * elevation 90 from +y (the top). The projection is orthographic, fitted so that the screen-
 * space bounding box of the mesh fills SRM_RENDER_FILL of the image (the limiting side), centred. */
#define SRM_RENDER_FILL 0.9

typedef struct srm_render_options {
    int width, height;         /* image size in pixels: 1024 x 1024 */
    double azimuth, elevation; /* degrees: 0, 0 (front) */
    int grid;                  /* 0; 1: four views (front, right, top, iso) in a 2x2 grid */
    int flat;                  /* 0: smooth shading (vertex normals); 1: flat (face normals) */
    double crease_angle;       /* smooth shading: faces meeting at a larger angle (degrees) are
                                * not blended, so sharp features stay sharp: 60 (180: none) */
    int wireframe;             /* 0; 1: draw the mesh's edges */
    double line_width;         /* width of drawn edges in pixels: 1.0 */
    srm_render_color color;    /* SRM_RENDER_SHADE */
    const double *scalars;     /* SRM_RENDER_SCALAR: one value per vertex (NULL otherwise) */
    double scalar_min, scalar_max; /* colour-map range; equal (default 0, 0): from
                                    * min(0, smallest) to the largest finite value */
    const char *scalar_label;  /* colour-bar title, e.g. "distance": NULL (none) */
    srm_render_texture texture; /* SRM_TEXTURE_NONE */
    double checker_scale;      /* checker squares per unit of texture coordinate; 0 (default):
                                * 6 squares across the larger extent of the texcoords */
    const srm_mesh *overlay;   /* NULL; else this mesh's edges are drawn over the picture,
                                * twice line_width wide */
    uint8_t overlay_color[3];  /* their colour: 230, 30, 25 (red) */
    int overlay_snap;          /* 1: overlay edges are split into short pieces whose points move
                                * to the closest point of the mesh, so that a coarse base mesh's
                                * chords show as curves on the surface; 0: straight edges */
    double overlay_bias;       /* depth tolerance of overlay edges, relative to the mesh's
                                * bounding-box diagonal: 0.003 */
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
 * options (also more than 2^28 samples: width x height x supersample^2), out-of-range indices,
 * non-finite positions, or a colour mode / texture whose data the mesh lacks (colors,
 * texcoords, scalars). Deterministic whatever the thread count. */
srm_status srm_render(const srm_mesh *mesh, const srm_render_options *opt, srm_image *image,
                      srm_error *err);
/* Writes the image as PNG (atomically: a temporary file renamed into place). */
srm_status srm_image_write_png(const srm_image *image, const char *path, srm_error *err);

/* SRM_SECTION_RENDER */

/* ---- Anisotropy: mean-curvature flow and exaggerated positions (paper §5, DESIGN §6) ---- */

/* Implicit mean-curvature flow (Desbrun et al. 1999): each step solves (M - dt L) X' = M X
 * with the cotangent Laplacian L and the lumped mixed-Voronoi mass M of the current positions,
 * by a sparse Cholesky factorization (CHOLMOD: one symbolic analysis, one simplicial LDL'
 * refactorization per step; no BLAS, so the result does not depend on thread counts). Time
 * is measured on the mesh scaled to unit bounding-box diagonal, so results do
 * not depend on the mesh's size: a round sphere of normalized radius r has r(t)^2 = r^2 - 4t. */
typedef struct srm_flow_options {
    uint32_t steps;          /* implicit Euler steps of equal length time/steps; default 0 =
                              * SRM_FLOW_DEFAULT_STEPS whatever the time (see flow.c: K steps
                              * damp every curvature mode within ~0.27/K of the exact flow) */
    double max_cot_weight;   /* a sliver (a corner with |cot| >= this, i.e. an angle below
                              * ~0.006 or above ~179.994 degrees at the default, or a zero-length
                              * side) has its cotangents clamped to [0, this]; default 1e4 */
    int preserve_volume;     /* 1: after each step rescale a closed mesh about its centroid to
                              * its initial enclosed volume (Desbrun et al. §5); ignored (and
                              * reported) on meshes with boundary. Default 0 */
    double time_scale;       /* srm_exaggerate only: X_a is the flow to time a * time_scale.
                              * Default 1e-3: on the unit-diagonal scale details of a few
                              * percent of the diagonal smooth out by t ~ 1e-3, while a round
                              * sphere collapses at t = 1/48 and a horse's legs by t ~ 1e-4, so
                              * t = a itself (the paper's words, for its own unstated scale)
                              * would flow every useful a far past collapse */
} srm_flow_options;
#define SRM_FLOW_DEFAULT_STEPS 20
void srm_flow_options_default(srm_flow_options *opt);

typedef struct srm_flow_report {
    uint32_t steps;                /* steps completed (0 when nothing had to move) */
    uint32_t steps_planned;        /* steps of the schedule */
    double step_time;              /* dt of each step, normalized units */
    double bbox_diagonal;          /* the scale the time was measured in */
    size_t free_vertex_count;      /* vertices that moved: used and not on the boundary */
    size_t fixed_vertex_count;     /* surface-boundary vertices: kept exactly in place */
    size_t clamped_edge_count;     /* edges of slivers whose cotangents were clamped, in at
                                    * least one step */
    size_t clamped_edge_max;       /* largest number of clamped edges in one step */
    int volume_preserved;          /* 1 when the volume rescaling was applied */
    double seconds;                /* wall time of the whole flow */
} srm_flow_report;

/* Flows the mesh to `time` (normalized units, >= 0) and writes 3 * vertex_count doubles to
 * out_positions (which must not alias mesh->positions). Surface-boundary vertices are kept
 * fixed, so they stay exactly on the boundary curve; vertices used by no face keep their
 * positions. time 0 copies the positions exactly. Needs a manifold, consistently oriented
 * mesh (SRM_ERR_TOPOLOGY otherwise); SRM_ERR_NUMERIC when a factorization fails. */
srm_status srm_mean_curvature_flow(const srm_mesh *mesh, double time,
                                   const srm_flow_options *opt /*nullable*/,
                                   double *out_positions, srm_flow_report *report /*nullable*/,
                                   srm_error *err);

/* Exaggerated positions X~ = (1 + a) X - a X_a (computed as X + a (X - X_a)), where X_a is the
 * mean-curvature flow of the mesh to time t = a * opt->time_scale (normalized units; opt as
 * above, NULL for the defaults). a = 0 copies the positions bit for bit without running the
 * flow. Use X~ for chartification and the MVP weights; resample from the original positions.
 * Note: on the unit-diagonal scale a round sphere collapses at t = 1/48 and thin parts (legs,
 * ears) much earlier; hence the default time_scale of 1e-3. */
srm_status srm_exaggerate(const srm_mesh *mesh, double a, const srm_flow_options *opt /*nullable*/,
                          double *out_positions, srm_flow_report *report /*nullable*/,
                          srm_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Chartification (paper §2): Voronoi tiles of the input and the base mesh dual to them        */
/* ------------------------------------------------------------------------------------------ */

/* The conditions a tiling must satisfy (paper §2), in the order they are checked:
 * EB  a tile touching the surface boundary has its seed on it (repair: new seed on the boundary
 *     inside the tile);
 * NZ  a tile has genus zero (repair: new seed next to the tile's seed);
 * MB  a tile's boundary is one loop that meets the surface boundary at most once (repair: new
 *     seed next to the tile's seed);
 * SC  a tile-boundary curve does not have a single neighbour all around (a closed loop needs at
 *     least 3 corners, a loop with a surface-boundary run at least 1) (repair: new seed next to
 *     the middle of the curve);
 * MN  two tiles touch along one curve only (repair: new seed next to the middle of the shorter
 *     curve);
 * NORMAL  the L2,1 normal error ∫|n − n̄|² dσ of a tile, on the mesh scaled to unit area, is below
 *     normal_eps² (repair: new seed next to the tile's seed). */
typedef enum srm_chart_condition {
    SRM_CHART_EB = 0,
    SRM_CHART_NZ,
    SRM_CHART_MB,
    SRM_CHART_SC,
    SRM_CHART_MN,
    SRM_CHART_NORMAL,
    SRM_CHART_CONDITIONS /* count */
} srm_chart_condition;
/* "EB", "NZ", "MB", "SC", "MN", "normal". */
const char *srm_chart_condition_name(srm_chart_condition condition);

typedef enum srm_chart_seeding {
    SRM_SEEDING_RANDOM = 0, /* random vertices, probability proportional to vertex area */
    SRM_SEEDING_FARTHEST    /* farthest-point sampling (geodesic) from one random vertex */
} srm_chart_seeding;

/* The default bound of the sampling density's ratio (srm_chart_options.density,
 * srm_options.density): measured at level 5 on the nine models of bench/table1 (1 → 8: RMS
 * lower on all nine, max on eight, unchanged on the ninth; 16 changes little, as few faces are
 * that curved after the smoothing). */
#define SRM_DEFAULT_DENSITY 8.0

typedef struct srm_chart_options {
    uint32_t base_vertices;     /* initial number of seeds N (the final count is >= N): 100 */
    uint64_t seed;              /* random seed: 1 */
    srm_chart_seeding seeding;  /* SRM_SEEDING_RANDOM */
    double normal_eps;          /* ε of the normal condition on the unit-area mesh; 0 disables:
                                 * 0.05. On a sphere a tile of area fraction a has error exactly
                                 * 2a², so a round surface of 28 tiles or more passes; tiles on
                                 * protrusions and sharp features are split (tiles of fewer than
                                 * 32 vertices are exempt), which keeps protrusion tips the
                                 * near-conformal parameterization would squeeze (README). */
    uint32_t max_iterations;    /* flood/check/re-seed rounds before giving up: 200 */
    uint32_t min_tile_vertices; /* smaller tiles are an error (topological noise): 4 */
    double density;             /* beyond the paper: the tiles grow and are centred in the surface
                                 * metric scaled by the curvature-adaptive sampling density (see
                                 * srm_options.density), so they are smaller where the surface
                                 * bends; 1 = uniform, as in the paper: SRM_DEFAULT_DENSITY.
                                 * srm_remesh sets it to srm_options.density */
} srm_chart_options;
void srm_chart_options_default(srm_chart_options *opt);

typedef struct srm_chart_stats {
    uint32_t initial_seeds;                    /* seeds placed before the first flood */
    uint32_t tiles;                            /* tiles of the result */
    uint32_t iterations;                       /* flood/check/re-seed rounds run */
    uint32_t seeds_added[SRM_CHART_CONDITIONS];/* new seeds per condition */
    uint32_t lloyd_moves;                      /* seed moves by re-seeding, summed */
    uint32_t small_tiles_removed;              /* tiles far below the median size whose seed was
                                                * dropped after convergence (tiling.c) */
    int converged;              /* 1: labels stable and no seed added; 0: cap hit, the last
                                 * valid tiling was used (see reason) */
    char reason[256];           /* why the iteration stopped, one sentence */
    uint32_t min_tile_size;     /* vertices in the smallest tile */
    uint32_t max_tile_size;
    double max_normal_error;    /* largest tile normal error (unit-area mesh) */
    uint32_t base_vertices, base_edges, base_faces;
    uint32_t base_boundary_loops;
    long euler;                 /* of the input and (verified) of the base */
    double seconds;             /* wall time of srm_chartify */
    uint32_t refine_rounds;     /* srm_remesh only: times the input was refined locally because
                                 * the topology squeezed tiles below min_tile_vertices (0 here) */
    uint32_t refined_vertices;  /* edge midpoints those refinements added to the input */
} srm_chart_stats;

/* Chartifies a manifold, consistently oriented mesh (clean it first: srm_mesh_clean) and builds
 * its base mesh: a vertex per tile at its seed vertex's position, a CCW face per tile corner
 * oriented like the input, boundary edges where consecutive tiles meet on the surface boundary.
 * The base is verified: manifold, same Euler characteristic and number of boundary loops as the
 * input, no degenerate face. Several connected components are chartified together, the seeds
 * distributed by area (each component gets at least one). tile_of_vertex (nullable,
 * mesh->vertex_count entries) gets each vertex's tile = base vertex (UINT32_MAX for vertices no
 * face uses). stats is nullable. Errors: SRM_ERR_TOPOLOGY naming the failing condition, tile,
 * seed vertex and position; SRM_ERR_INVALID for bad options. The same mesh, options and seed
 * give the same base mesh. */
srm_status srm_chartify(const srm_mesh *mesh, const srm_chart_options *opt, srm_mesh *base,
                        uint32_t *tile_of_vertex, srm_chart_stats *stats, srm_error *err);

/* The initial seed count for which srm_chartify(mesh, opt) ends with the number of tiles
 * closest to `target` (opt->base_vertices is ignored): the repairs, and the normal condition
 * unless opt->normal_eps is 0, add tiles to the seeds, about as many near the target, so each
 * try subtracts the last excess from the seed count, for at most SRM_CHART_COUNT_TRIES
 * chartifications, stopping at an exact hit or a count tried before; of equally close counts the
 * first found. *seeds and *tiles (nullable) get the count and the tiles it ends with. Fails as
 * srm_chartify does (on the first try; a later failing try is skipped). */
#define SRM_CHART_COUNT_TRIES 8
srm_status srm_chartify_seeds_for(const srm_mesh *mesh, const srm_chart_options *opt,
                                  uint32_t target, uint32_t *seeds, uint32_t *tiles,
                                  srm_error *err);

/* SRM_SECTION_REMESH */

/* ------------------------------------------------------------------------------------------ */
/* Remeshing: the whole pipeline (paper §2–§5)                                                */
/* ------------------------------------------------------------------------------------------ */

#define SRM_MAX_LEVELS 10

/* Progress: stage name ("chartify", "param_init", "optimize", "resample") and the fraction of
 * that stage done, 0..1. Called from the calling thread only. */
typedef void (*srm_progress_fn)(const char *stage, double fraction, void *user);

/* The largest distance, in grid steps, from a point of the domain to its nearest grid point
 * (1/sqrt(3), in the equilateral layout of a base face): as a snapping radius, every one. */
#define SRM_SNAP_ALL 0.57735026918962584
typedef struct srm_options {
    srm_chart_options chart; /* base count (chart.base_vertices: 100), seed, normal eps, ... */
    uint32_t level;          /* finest refinement level L (0 = the base mesh): 4 */
    double h;                /* shape of the charts R_b near base vertices, 0..1: 1 */
    double delta0, delta1;   /* blending weight radii (base metric): 0.4, 0.75 */
    uint32_t passes;         /* global optimization passes (0 = initialization only): 1 */
    double aniso;            /* anisotropy a >= 0 (0 = isotropic): 0 */
    int threads;             /* worker threads, 0 = all cores: 0 */
    srm_progress_fn progress; /* NULL: none */
    void *progress_user;
    double stretch;          /* weight γ of the optimizer's stretch term (the map's area and
                                shear), beyond the paper (0 = the paper's smoothness energy
                                alone): 3. Last, so that code built against the previous
                                layout keeps its offsets. */
    double snap;             /* snapping radius in grid steps (beyond the paper; sample/snap.h):
                                an input vertex whose nearest grid point is at most this far
                                moves that output vertex onto itself, so the output passes
                                through it (where the move pays, sample/snap.h); SRM_SNAP_ALL (the
                                default) reaches any nearest grid point, 0 turns snapping off */
    double snap_edges;       /* edge snapping radius in grid steps (beyond the paper): after the
                                vertices, an output vertex within this distance of an edge of the
                                input face under it moves onto that edge (of several, the one
                                where the move pays most), so output edges follow the input's
                                creases: closer to the input, less round triangles. SRM_SNAP_ALL
                                (the default) reaches every grid point's cell, 0 turns it off */
    double density;          /* beyond the paper: parts of the surface more curved than 75 % of
                                its area get a sampling density up to this many times that of
                                the rest, in proportion to their curvature, so that the error
                                evens out. Carried by the chartification (smaller tiles there;
                                it overrides chart.density) and by the stretch term (none when
                                stretch is 0); 1 = uniform: SRM_DEFAULT_DENSITY */
    int fit;                 /* beyond the paper: nonzero moves the output vertices off the input
                                surface along their normals, by the least-squares fit of the
                                output to the input (sample/fit.h): resampled triangles are
                                chords of the surface, the fit centres them on it. Lowers the
                                RMS distance by about a fifth; the vertices then no longer lie
                                exactly on the input (0 keeps them there): 1 */
    double memory_limit;     /* bytes: a level whose output is estimated to need more (about 200
                                bytes per output vertex, 420 with the fit, whole process) is
                                refused right after the chartification with SRM_ERR_NOMEM and a
                                message naming the highest level that fits; 0 = this machine's
                                physical memory (the allocations would succeed and the pages
                                would not): 0 */
    uint32_t final_base;     /* nonzero: end with about this many base vertices instead. The
                                initial seed count (chart.base_vertices is ignored) is searched
                                by srm_chartify_seeds_for on the input as the pipeline prepares
                                it (long edges split for tiles of this count, exaggerated by
                                aniso), at most SRM_CHART_COUNT_TRIES chartifications; where the
                                search cannot chartify (tiles the refining chartification
                                handles), the run starts from this count. The repairs and the
                                normal condition add tiles: set chart.normal_eps to 0 for a
                                count that follows the target closely: 0 */
} srm_options;
void srm_options_default(srm_options *opt);

typedef struct srm_remesh_stats {
    struct {
        size_t vertices, faces, components, boundary_loops;
        long genus, euler;
        double bbox_diagonal;
    } input;
    struct {
        uint32_t vertices, edges, faces;
    } base;
    struct {
        uint32_t level, vertices, faces, irregular_vertices;
        uint32_t folded_faces_resampled; /* faces facing against the input triangles their
                                          * vertices were sampled from, or of zero area, after
                                          * resampling and snapping */
        uint32_t folded_faces;           /* ... after unfolding (sample/unfold.c) */
        uint32_t unfolded_vertices;      /* vertex moves of the unfolding */
        uint32_t snapped_vertices;       /* output vertices moved onto an input vertex */
        uint32_t snapped_to_edges;       /* output vertices moved onto an input edge */
    } output;
    struct {
        double energy_initial, energy_final;
        uint32_t flipped_triangles, degenerate_triangles, uncovered_samples, rejected_regions;
        uint32_t untangled_regions; /* local re-solves that removed chart flips or faces
                                       degenerate in the domain (before and after optimizing) */
    } param;
    srm_chart_stats chart;
    struct {
        double chartify, param_init, optimize, resample, total;
        /* parts of optimize: its edge regions, vertex regions and untangling (before and
         * after); of resample: the snapping onto input vertices and edges */
        double edge_regions, vertex_regions, untangle, snap;
        double fit; /* part of resample: the fit (srm_options.fit) */
        double final_base_search; /* part of chartify: the search of srm_options.final_base */
    } seconds;
    struct {                   /* the fit (srm_options.fit; all 0 when it is off) */
        uint32_t moved;        /* output vertices given an offset */
        uint32_t limited;      /* of those, vertices whose offset was cut back so that no face
                                  turns by more than 60 degrees or loses half its area */
        double rms_before_rel; /* RMS distance of the fit's samples to the input, before the
                                  fit, over the input's bounding-box diagonal */
        double offset_rms_rel, offset_max_rel; /* the offsets, over that diagonal */
    } fit;
    uint32_t coarse_rounds; /* a one-component input with fewer vertices than a base mesh needs
                             * (a tetrahedron, a cube) is split 1-to-4 at its edge midpoints this
                             * many times first (the surface is unchanged); last, to keep the
                             * offsets of the fields above */
    uint32_t ears_split;    /* boundary vertices of a single input face ("ears"), whose face
                             * would have no area in the charts, halved first by splitting the
                             * face across from each (the surface is unchanged) */
    /* A chart holds an input triangle only if all its corners map into it: the input edges
     * longer than long_edge_limit (0.35 of the tile size √(area / chart.base_vertices), in the
     * input's units) are split at their midpoints first, the halves too while longer, the
     * surface unchanged: long_edges_split in all. Not those at a spike's tip (face angles
     * summing to under 45°, the ring around it under 3 tiles), and none when that would take
     * more than 10 times the input's vertices and 400 per base vertex (at most 2·10⁵): then
     * long_edges_kept counts them.
     * Where the chartification ends with over twice the tiles asked for, the edges are split
     * again for those and the input chartified again (chart_reruns). */
    uint32_t long_edges_split, long_edges_kept;
    double long_edge_limit;
    uint32_t final_base_seeds; /* the initial seed count the srm_options.final_base search found
                                * (0: no search, or it could not chartify) */
    uint32_t chart_reruns; /* 1 when the chartification ended with over twice the tiles asked
                            * for and the long edges were split again for them, then the input
                            * chartified again (chart holds the second run) */
} srm_remesh_stats;

typedef struct srm_result {
    uint32_t level;
    srm_mesh mesh;    /* level L, hierarchical order (DESIGN.md §5.7; see srm_result_level) */
    uint32_t level_vertex_count[SRM_MAX_LEVELS + 1]; /* V_l: level l uses the first V_l vertices */
    srm_mesh base;    /* the base mesh as chartified (vertices at the tile seeds); level 0 of
                       * `mesh` has its connectivity, with the resampled base points as
                       * vertices (near the seeds; the unfolding may move one at a sharp tip) */
    uint32_t *tile_of_vertex; /* input vertex -> tile = base vertex (UINT32_MAX: unused vertex) */
    srm_remesh_stats stats;
} srm_result;

/* Remeshes a manifold, consistently oriented mesh (clean it first with srm_mesh_clean).
 * On success *out owns the result (free with srm_result_free). The stages run on the mesh
 * centred and scaled to a bounding-box diagonal in [0.5, 1) (by a power of two), so results do
 * not depend on units; the energies in stats are those of that scaled mesh. Refused with a
 * message: non-finite positions, no faces, a diagonal outside [1e-100, 1e100], a component of
 * fewer than 3 * chart.min_tile_vertices vertices. chart.base_vertices is lowered to one per 16
 * used vertices when it is larger (stats.chart.initial_seeds tells). */
srm_status srm_remesh(const srm_mesh *in, const srm_options *opt, srm_result **out,
                      srm_error *err);
/* Level l <= L of a result as a mesh of its own (the first V_l vertices, faces merged 4:1). */
srm_status srm_result_level(const srm_result *result, uint32_t level, srm_mesh *out);
void srm_result_free(srm_result *result);

#ifdef __cplusplus
}
#endif
#endif /* SRMESH_H */
