/* Chartification (paper §2): a vertex-labelled Voronoi tiling of the input mesh whose dual is a
 * valid base mesh. Internal API of src/chart; the public entry point is srm_chartify
 * (include/srmesh.h), and src/base builds the base mesh from an srm_tiling.
 *
 * What a vertex-labelled tile is, precisely (everything below follows from it):
 * every input vertex v carries a tile label L(v). The tile region R_T on the surface is the union
 * of the barycentric dual cells of the vertices labelled T: inside each triangle, the part of the
 * vertex v is the quadrilateral (v, mid(v,w), centroid, mid(u,v)). So
 * - a "crossing edge" is an input edge whose two endpoints have different labels; tile-boundary
 *   curves run through the midpoints of crossing edges and the centroids of the triangles between
 *   them ("dividers": the segments mid(edge) - centroid(face));
 * - a "tile corner" is a triangle with three different labels: its centroid is the only point
 *   where three tiles meet (never four: Klein et al.); a vertex where 4+ tiles meet around it
 *   simply has several corner triangles in its fan;
 * - a "boundary node" is a surface-boundary edge with two labels: its midpoint is where two
 *   tiles meet on the surface boundary;
 * - a "tile-boundary curve" is a maximal piece of a tile's boundary loop between two corners or
 *   boundary nodes (or a closed loop without either); along it the tile has a single neighbour.
 * R_T is a compact surface with boundary (always a 2-manifold) and deformation-retracts onto the
 * full subcomplex spanned by T's vertices, so χ(R_T) = V_T − E_T + F_T (vertices, edges and
 * triangles whose vertices are all labelled T). Flooding makes every tile edge-connected.
 *
 * The dual of the tiling (vertex per tile, edge per curve, face per corner) is a manifold
 * triangle mesh with the input's Euler characteristic and boundary loops when every tile
 * satisfies (see topology.c for the proof sketch):
 *   NZ  genus(R_T) = 0;
 *   MB  R_T has one boundary loop, and that loop meets the surface boundary in at most one run
 *       (a tile touching the boundary along two runs, or holding a whole boundary loop, fails);
 *   SC  the loop is not one curve with a single neighbour: a closed loop needs ≥ 3 corners, a
 *       loop with a surface-boundary run ≥ 1 corner (a tile with no neighbour at all fails too);
 *   MN  two tiles share at most one curve;
 *   EB  (geometric, for the base vertex to lie on the base boundary) a tile with a boundary
 *       vertex has its seed on the boundary. */
#ifndef SRM_CHART_H
#define SRM_CHART_H

#include "core/core.h"
#include "core/topo.h"

/* ---- deterministic RNG (splitmix64): explicit state, never rand() ---- */
typedef struct srm_chart_rng {
    uint64_t state;
} srm_chart_rng;
static inline uint64_t srm_chart_rng_next(srm_chart_rng *r)
{
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
/* Uniform in [0, 1). */
static inline double srm_chart_rng_unit(srm_chart_rng *r)
{
    return (double)(srm_chart_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* ---- the result of chartification ---- */
typedef struct srm_tiling {
    uint32_t vertex_count; /* input vertices */
    uint32_t tile_count;
    uint32_t *label; /* vertex_count: tile of each vertex; SRM_NONE for vertices no face uses */
    uint32_t *seed;  /* tile_count: the seed vertex of each tile (label[seed[t]] == t) */
    double *dist;    /* vertex_count: flooding distance to the tile's seed (INFINITY unused) */
    uint32_t *tile_start;  /* tile_count + 1: tile t's vertices are */
    uint32_t *tile_vertex; /*   tile_vertex[tile_start[t] .. tile_start[t+1]), ascending */
} srm_tiling;
void srm_tiling_free(srm_tiling *t);

/* ---- flood.c: the edge graph and multi-source Dijkstra ---- */
typedef struct srm_edge_graph {
    uint32_t vertex_count;
    uint32_t *start; /* vertex_count + 1 (CSR) */
    uint32_t *nbr;   /* neighbours */
    double *length;  /* Euclidean edge lengths (from the caller's positions) */
} srm_edge_graph;
srm_status srm_edge_graph_build(const srm_topo *topo, const double *positions, srm_edge_graph *g);
void srm_edge_graph_free(srm_edge_graph *g);

/* Binary min-heap of (distance, vertex) with lazy deletion; reused across floods. */
typedef struct srm_flood_heap {
    double *key;
    uint32_t *vertex;
    size_t count, capacity;
} srm_flood_heap;
void srm_flood_heap_free(srm_flood_heap *h);

/* Labels every vertex reachable from the seeds: label[v] = index of the closest seed (ties go to
 * the first one to reach v, which is deterministic), dist[v] = that distance; unreachable
 * vertices get SRM_NONE / INFINITY. Seeds must be distinct. O(E log V). */
srm_status srm_flood(const srm_edge_graph *g, const uint32_t *seeds, uint32_t seed_count,
                     srm_flood_heap *heap, uint32_t *label, double *dist);
/* Re-floods after seeds moved or were added: `old_seeds` (old_count) produced label/dist; tiles
 * whose seed is unchanged keep their distances, the others are recomputed. Gives the distances of
 * a full flood (labels may differ on exact ties only), in time proportional to the changed part. */
srm_status srm_flood_update(const srm_edge_graph *g, const uint32_t *seeds, uint32_t seed_count,
                            const uint32_t *old_seeds, uint32_t old_count, srm_flood_heap *heap,
                            uint32_t *label, double *dist);
/* Adds one source to an existing distance field (farthest-point seeding): only vertices that
 * get closer are touched. */
srm_status srm_flood_add(const srm_edge_graph *g, uint32_t source, uint32_t source_label,
                         srm_flood_heap *heap, uint32_t *label, double *dist);

/* ---- curves.c: tile boundary loops, curves and corners ---- */
typedef struct srm_tile_curves {
    /* Curve c: tile[c] on its left (walking CCW around the tile), neighbour[c] on its right.
     * It crosses the input edges item_start[c] .. item_start[c+1]) in order; item i crosses the
     * edge (item_in[i] in tile[c], item_out[i] in neighbour[c]) and then runs through the face
     * item_face[i] (SRM_NONE after the last item of a curve that ends on the surface boundary:
     * that last crossing edge is then a surface-boundary edge, its midpoint the boundary node).
     * begin_corner / end_corner: the corner triangle at each end, SRM_NONE at a boundary node
     * (a curve that starts at a boundary node starts with a surface-boundary crossing edge) and
     * for closed curves. Every curve is listed twice, once from each side. */
    uint32_t curve_count;
    uint32_t *tile, *neighbour, *begin_corner, *end_corner, *item_start;
    uint32_t item_count;
    uint32_t *item_in, *item_out, *item_face;
    /* per tile */
    uint32_t tile_count;
    uint32_t *loops;         /* boundary loops of R_T (a whole surface-boundary loop counts) */
    uint32_t *runs;          /* surface-boundary runs on R_T's boundary */
    uint32_t *corners;       /* corner triangles on R_T's boundary */
    uint32_t *closed_curves; /* curves without corner nor boundary node */
    uint32_t *curve_first;   /* first curve of each tile (curves are grouped by tile), and */
    uint32_t *curve_end;     /*   one past its last */
    const srm_topo *topo;    /* what srm_tile_curve_length measures (borrowed) */
    const double *positions;
} srm_tile_curves;
/* Traces every tile's boundary in one pass over the crossing half-edges: O(V + F). */
srm_status srm_tile_curves_build(const srm_topo *topo, const double *positions,
                                 const uint32_t *label, uint32_t tile_count, srm_tile_curves *c);
void srm_tile_curves_free(srm_tile_curves *c);
/* The polyline length of curve k through its edge midpoints and face centroids (computed on
 * demand: only the repairs of a failing tile ask). */
double srm_tile_curve_length(const srm_tile_curves *c, uint32_t k);

/* ---- topology.c: the conditions and the normal error ---- */
typedef enum srm_chart_failure {
    SRM_CHART_FAIL_NONE = -1,
    SRM_CHART_FAIL_EB = SRM_CHART_EB,
    SRM_CHART_FAIL_NZ = SRM_CHART_NZ,
    SRM_CHART_FAIL_MB = SRM_CHART_MB,
    SRM_CHART_FAIL_SC = SRM_CHART_SC,
    SRM_CHART_FAIL_MN = SRM_CHART_MN,
    SRM_CHART_FAIL_NORMAL = SRM_CHART_NORMAL
} srm_chart_failure;

/* What the checks found, with one repair site per failure. */
#define SRM_CHART_FAILED_TILES 64
typedef struct srm_chart_check {
    uint32_t failures[SRM_CHART_CONDITIONS]; /* failing tiles (MN: failing tile pairs) */
    uint32_t *new_seeds;                     /* vertices to add as seeds (distinct, not seeds) */
    uint8_t *new_seed_reason;                /* srm_chart_condition of each */
    uint32_t new_seed_count, new_seed_capacity;
    uint32_t unrepairable;   /* failures for which no free vertex was found */
    uint32_t failed_tile[SRM_CHART_FAILED_TILES]; /* the first tiles failing a topology
                                                   * condition (MN: both of a pair) */
    uint32_t failed_tile_count;
    uint32_t original_vertices; /* set by the caller: vertices from this index on are midpoints
                                 * of a local refinement, which do not count towards the size
                                 * that exempts a tile from the normal condition (0: all count) */
    char first_failure[512]; /* a sentence describing the first failure */
    double max_normal_error; /* max over tiles, on the unit-area mesh (0 when normal_eps is 0:
                              * not computed) */
} srm_chart_check;
void srm_chart_check_free(srm_chart_check *k);

/* Checks EB, NZ, MB, SC, MN and the normal error of every tile and chooses the new seeds.
 * is_seed (V) marks current seeds and is updated with the new ones. A tile gets at most one new
 * seed from its own conditions (first failing of EB, NZ, MB, SC; the normal error only when the
 * topology is fine), plus one per MN pair. */
srm_status srm_chart_check_run(const srm_topo *topo, const srm_edge_graph *g,
                               const double *positions, const srm_tiling *t,
                               const srm_tile_curves *c, double normal_eps, double total_area,
                               uint8_t *is_seed, srm_chart_check *k);

/* Per-tile L2,1 normal error ∫|n − n̄|² dσ (face normals, n̄ the normalized area-weighted mean;
 * each face gives a third of its area to each corner's tile), divided by total_area so that it
 * is the value on the mesh scaled to unit area. out: tile_count entries. SRM_ERR_NOMEM when
 * out of memory (out is then not written). */
srm_status srm_chart_normal_error(const srm_topo *topo, const double *positions, const uint32_t *label,
                                  uint32_t tile_count, double total_area, double *out);

/* ---- seeding.c: initial seeds ---- */
/* Chooses `count` distinct seed vertices, distributed over the connected components in
 * proportion to their area (largest remainder, at least one per component), then inside each
 * component either at random with probability ∝ vertex area or by farthest-point sampling
 * from a random first vertex. Writes *seeds (caller frees) and *seed_count (≥ count when there
 * are more components than count). */
srm_status srm_chart_initial_seeds(const srm_topo *topo, const srm_edge_graph *g,
                                   const double *positions, uint32_t count, int farthest,
                                   uint64_t rng_seed, uint32_t **seeds, uint32_t *seed_count,
                                   srm_error *err);
/* Vertex areas σ(v) (a third of the incident faces' areas); out: V entries. */
void srm_chart_vertex_areas(const srm_topo *topo, const double *positions, double *out);

/* ---- lloyd.c: re-seeding ---- */
/* Moves each seed to the tile vertex closest to the tile's area-weighted 3D centroid (for a tile
 * touching the surface boundary, the closest boundary vertex of the tile, so that EB keeps
 * holding, or the tile's sharpest boundary corner where it holds one: corner is
 * srm_topo_boundary_corner per vertex, nullable). Returns the number of seeds that moved. */
uint32_t srm_chart_lloyd(const srm_topo *topo, const double *positions, const double *vertex_area,
                         const double *corner, const srm_tiling *t, uint32_t *seeds);

/* ---- tiling.c: the driver ---- */
/* Floods, checks, repairs and re-seeds until stable (paper §2). `positions` (3V) gives edge
 * lengths, areas, normals and centroids: the mesh's own positions, or the exaggerated ones of
 * the anisotropic extension. stats (nullable) gets the counts (base_* fields are left 0).
 * Fails with SRM_ERR_TOPOLOGY when no valid tiling was reached or a tile is smaller than
 * opt->min_tile_vertices, with a message naming the condition, the tile, its seed and where. */
srm_status srm_chart_tile(const srm_topo *topo, const double *positions,
                          const srm_chart_options *opt, srm_tiling *out, srm_chart_stats *stats,
                          srm_error *err);
/* Sets stats->min_tile_size and max_tile_size; fails with SRM_ERR_TOPOLOGY, naming the smallest
 * tile, its seed and where, when it holds fewer than opt->min_tile_vertices vertices: the
 * parameterization needs them (paper §2: topological noise such as tiny tunnels drives tiles
 * down to single vertices). */
srm_status srm_chart_check_tile_sizes(const srm_tiling *t, const double *positions, const srm_chart_options *opt,
                                      uint32_t original_vertices, srm_chart_stats *stats, srm_error *err);
/* How messages name the seed vertex of a tile: "seed vertex N", or "seed (a refinement
 * midpoint)" for a vertex from index original_vertices on (0: none is), which is not in the
 * caller's file. */
void srm_chart_seed_name(char *buf, size_t size, uint32_t seed, uint32_t original_vertices);
/* ---- squeezed.c: local refinement where the topology squeezes tiles ---- */
/* srm_chart_tile, except that where a tile ends below opt->min_tile_vertices (the topology
 * repairs shrink tiles around a thin neck, fin or tunnel to a vertex or two), the faces within
 * two rings of those tiles are split 1-to-4 at their edge midpoints and the tiling is run again
 * from its last seeds; where no valid tiling is reached at all (repairs with no free vertex,
 * or the iteration cap), the same is done around the tiles that still fail and the tiling
 * starts afresh. At most SRM_CHART_REFINE_ROUNDS refinements, then the error of the last
 * attempt (srm_chart_check_tile_sizes's, or the chartification's; a seed that is a midpoint
 * is called so, srm_chart_seed_name). The surface itself does not change, only how finely it
 * is sampled; a triangle halved in one round is split 1-to-4, not halved again, in later ones.
 * When it refines, *mesh (which owns its arrays), *topo (rebuilt) and *shape (an owned array,
 * or mesh->positions itself, which it then follows) are replaced; the original vertices keep
 * their indices, so a seed or a label of one of them still means the same vertex.
 * stats->refine_rounds and refined_vertices say what was done; iterations, seeds_added,
 * lloyd_moves and small_tiles_removed are summed over the rounds, converged and reason are the
 * last round's. */
#define SRM_CHART_REFINE_ROUNDS 4
srm_status srm_chart_tile_refining(srm_mesh *mesh, srm_topo *topo, double **shape,
                                   const srm_chart_options *opt, srm_tiling *out,
                                   srm_chart_stats *stats, srm_error *err);

/* The same from given initial seeds (distinct used vertices) instead of opt's seeding: for tests
 * and for callers that place seeds themselves. */
srm_status srm_chart_tile_seeded(const srm_topo *topo, const double *positions,
                                 const srm_chart_options *opt, const uint32_t *initial,
                                 uint32_t initial_count, srm_tiling *out, srm_chart_stats *stats,
                                 srm_error *err);

/* What srm_chart_tile_refining tells a re-run of the tiling. */
typedef struct srm_chart_resume {
    uint32_t original_vertices; /* vertices from this index on are refinement midpoints (see
                                 * srm_chart_check.original_vertices); 0: none */
    uint32_t keep_at_least;     /* small tiles are pruned only while there are more tiles than
                                 * this (the first request); 0: the initial seeds */
    uint8_t *crowded;           /* nullable, V entries, zeroed: when no valid tiling is reached
                                 * (repairs stuck, or the iteration cap), set to 1 at the vertices
                                 * of the tiles that still fail a topology condition (at most
                                 * SRM_CHART_FAILED_TILES tiles): where the mesh needs more */
} srm_chart_resume;
/* srm_chart_tile_seeded with that (nullable) information. */
srm_status srm_chart_tile_resumed(const srm_topo *topo, const double *positions,
                                  const srm_chart_options *opt, const uint32_t *initial,
                                  uint32_t initial_count, const srm_chart_resume *resume,
                                  srm_tiling *out, srm_chart_stats *stats, srm_error *err);

#endif
