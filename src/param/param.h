/* The parameterization stage (paper §3.2–3.4, §4; DESIGN.md §5.1–5.5): internal header.
 *
 * This header holds the mathematical core every later part of the stage builds on:
 *   - srm_uv, the parameter of a point of the base mesh (base face + barycentric coordinates);
 *   - srm_atlas, the base-mesh fans with the differential structure {R_b} (§5.1), the base
 *     metric and the blending weights β (§5.2)                                  (diffstruct.c);
 *   - srm_mvp, Floater's mean-value weights a_{vv'} and vertex areas σ(v) (§5.3)       (mvp.c);
 *   - srm_diamond, the edge-diamond regions: hinge map ξ and the closed-form charts ζ_k with
 *     their Jacobians (§5.5, Appendix A)                                          (diamond.c).
 * The initial parameterization, the optimizer and the resampler add their declarations below
 * the marked sections.
 *
 * Conventions. A base vertex b's fan is τ_0 … τ_{F−1} in CCW order (seen from outside); on a
 * boundary vertex τ_0 holds the boundary edge b → b_0 (as srm_topo's out[b]) and τ_{F−1} the
 * other one. τ_m = (b, b_m, b_{m+1}). In τ_m the canonical coordinate of a point with
 * barycentrics (γ_b, γ_m, γ_{m+1}) is z = γ_m + γ_{m+1} e^{iπ/3}. n(b) = F for interior vertices,
 * 2F = 2(val − 1) for boundary ones; α = 6/n. Complex numbers are double[2] = (re, im).
 *
 * None of the point functions allocate; they are safe to call from many threads at once on
 * the same (const) atlas, mvp or diamond. */
#ifndef SRM_PARAM_H
#define SRM_PARAM_H

#include "core/core.h"
#include "core/topo.h"

#include <lbfgs.h>
#include <math.h>

/* ------------------------------------------------------------------------------------------ */
/* Parameters of the differential structure and of the blending                               */
/* ------------------------------------------------------------------------------------------ */

typedef struct srm_chart_params {
    double h;      /* shape of R_b near b: 0 = polar map (conformal), 1 = magnitude preserved. 1 */
    double delta0; /* blending weight β is 1 up to this base distance. 0.4 */
    double delta1; /* β is 0 beyond this base distance. 0.75 (with delta1 ≤ √3/2 ≈ 0.866 the
                      weights are continuous: a corner's weight vanishes before the far edge) */
} srm_chart_params;

void srm_chart_params_default(srm_chart_params *p);
/* Accepts 0 ≤ h ≤ 1 and 0 < delta0 < delta1 < 1; SRM_ERR_INVALID with a message otherwise. */
srm_status srm_chart_params_check(const srm_chart_params *p, srm_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Parameter of a point of the base mesh                                                      */
/* ------------------------------------------------------------------------------------------ */

/* A point of the base mesh: a base face and barycentric coordinates with respect to that
 * face's corners in the order of triangles[3 face + 0..2]. */
typedef struct srm_uv {
    uint32_t face;
    double bary[3];
} srm_uv;

/* Default tolerance (in barycentric units) for "this point lies on an edge / a vertex". */
#define SRM_UV_TOL 1e-10

/* Clamps negative coordinates to 0 and rescales to sum 1 (a point with no positive
 * coordinate becomes the face's barycenter). Returns the largest amount clamped (0 when the
 * point was inside), so a caller can tell rounding noise from a real excursion. */
double srm_uv_normalize(srm_uv *s);

/* Corner (0, 1, 2) of base vertex b in face f of the triangle array tri, or 3 if b is not a
 * corner of f. */
unsigned srm_face_corner(const uint32_t *tri, uint32_t f, uint32_t b);

/* Whether s lies in the chart domain Ω_b = the open star of b: exactly when b is a corner of
 * s.face with a positive coordinate (the open star of b holds the points whose carrier simplex
 * has b as a vertex, whichever face s is stored in). */
bool srm_uv_in_chart(const uint32_t *tri, const srm_uv *s, uint32_t b);

/* The barycenter c(f) of face f. */
srm_uv srm_uv_face_center(uint32_t f);
/* The point (1 − t) src(he) + t dst(he) on half-edge he, expressed in face he / 3 (t = ½ is the
 * edge midpoint c(e)). */
srm_uv srm_uv_on_half_edge(uint32_t he, double t);
/* (1 − t) a + t b for two points given in the same face (asserted): a straight segment of the
 * base metric, parameterized by arclength. */
srm_uv srm_uv_lerp(const srm_uv *a, const srm_uv *b, double t);

/* Expresses s in face f when s lies in the closure of f: every coordinate of s larger than
 * tol must belong to a corner that f shares with s.face. Coordinates ≤ tol of corners f lacks
 * are dropped and the rest renormalized. Returns false (out untouched) otherwise. s.face == f
 * is a copy. Works for faces sharing an edge or a single vertex. */
bool srm_uv_in_face(const uint32_t *tri, const srm_uv *s, uint32_t f, double tol, srm_uv *out);

/* ------------------------------------------------------------------------------------------ */
/* The atlas: base fans, R_b, R_b⁻¹, base metric, blending weights (diffstruct.c)             */
/* ------------------------------------------------------------------------------------------ */

typedef struct srm_atlas {
    uint32_t vertex_count;
    uint32_t face_count;
    const uint32_t *tri;  /* base triangles (borrowed from the topo, which borrows the mesh) */
    const srm_topo *topo; /* borrowed */
    srm_chart_params params;
    /* fan of b: half-edges fan_he[fan_start[b] .. fan_start[b+1]) outgoing from b, in CCW
     * order; fan_he[fan_start[b] + m] = 3 τ_m + (corner of b in τ_m) */
    uint32_t *fan_start; /* V + 1 */
    uint32_t *fan_he;    /* 3F */
    uint32_t *fan_index; /* 3F: m of face h/3 in the fan of tri[h], for every half-edge h */
    uint32_t *n;         /* V: n(b) (0 for unused vertices) */
    uint8_t *boundary;   /* V: 1 for boundary base vertices */
} srm_atlas;

/* Builds the fans of every base vertex. topo must have been built from the base mesh's
 * triangles and must outlive the atlas. Fails (SRM_ERR_INVALID) on bad params and
 * (SRM_ERR_NOMEM) on allocation failure. Unused vertices get n = 0 and an empty fan. */
srm_status srm_atlas_build(srm_atlas *a, const srm_topo *topo, const srm_chart_params *params,
                           srm_error *err);
void srm_atlas_free(srm_atlas *a);

static inline uint32_t srm_atlas_fan_size(const srm_atlas *a, uint32_t b)
{
    return a->fan_start[b + 1] - a->fan_start[b];
}
/* Face τ_m of b's fan. */
static inline uint32_t srm_atlas_fan_face(const srm_atlas *a, uint32_t b, uint32_t m)
{
    return a->fan_he[a->fan_start[b] + m] / 3;
}
static inline double srm_atlas_alpha(const srm_atlas *a, uint32_t b)
{
    return 6.0 / (double)a->n[b];
}
/* x2^(e/2) for x2 > 0 (|z|^e from |z|²), 0 for x2 <= 0; a square root for e = 1, which is
 * the radial exponent of every valence at the default h = 1. */
static inline double srm_pow_half(double x2, double e)
{
    return x2 > 0.0 ? (e == 1.0 ? sqrt(x2) : pow(x2, 0.5 * e)) : 0.0;
}

/* The exponent of |z| in |R_b| = |z|^{α − (α−1)h}. */
static inline double srm_atlas_radial_exponent(const srm_atlas *a, uint32_t b)
{
    double alpha = srm_atlas_alpha(a, b);
    return alpha - (alpha - 1.0) * a->params.h;
}

/* Expresses s in a face of b's fan (b's star Ω_b, closed), trying s.face first; false if s is
 * not in the closed star within tol. */
bool srm_atlas_uv_in_star(const srm_atlas *a, uint32_t b, const srm_uv *s, double tol, srm_uv *out);

/* R_b for a point of face f given by barycentrics, where b = tri[3f + k] (the fast path for
 * callers that know the corner). */
void srm_chart_map_corner(const srm_atlas *a, uint32_t f, unsigned k, const double bary[3],
                          double r[2]);
/* R_b(s). If s.face is not a face of b, s is first re-expressed in b's star (a point on an
 * edge or vertex of b's star stored in a neighbouring face). Returns false, r untouched,
 * when s is not in the closed star of b. */
bool srm_chart_map(const srm_atlas *a, uint32_t b, const srm_uv *s, double r[2]);

/* What srm_chart_unmap found. */
enum {
    SRM_CHART_INSIDE = 0,
    SRM_CHART_OUTSIDE_ANGLE = 1, /* boundary b: r below the real axis; its angle was clamped to
                                    0 or π (whichever is nearer) */
    SRM_CHART_OUTSIDE_RADIUS = 2 /* r beyond the fan's outer edge: the coordinate of b is
                                    negative (< −SRM_UV_TOL) and left so; srm_uv_normalize clamps */
};
/* R_b⁻¹: the base point whose chart image is r, in a face of b's fan. Returns a combination of
 * the SRM_CHART_* flags (0 when r is in the image of the closed star). Points on a fan edge
 * land in one of the two faces; both describe the same base point. */
unsigned srm_chart_unmap(const srm_atlas *a, uint32_t b, const double r[2], srm_uv *s);
/* The point r of the plane of R_b laid out in the domain (base faces unit equilateral), with b
 * at the origin and the direction phi0 of the plane along the first axis: R_b scales the angle
 * about b by α and raises the distance to the power p = α − (α − 1)h, so the point lies at
 * |r|^{1/p} at angle (arg r − phi0) / α, the difference wrapped into (−π, π]. Points whose
 * images lie within a half turn of phi0 are laid out isometrically: the corners of an input face
 * whose image does not hold b, with phi0 the direction of one of them. */
void srm_chart_to_domain(const srm_atlas *a, uint32_t b, const double r[2], double phi0,
                         double d[2]);

/* Base-metric distance |z| from the corner k of face f to the point with barycentrics bary
 * (each base face a unit equilateral triangle). */
double srm_corner_dist(unsigned k, const double bary[3]);
/* dist(s, b): the distance within the face of b's closed star holding s; +INFINITY (so that
 * β gives 0) when s is not in b's closed star. */
double srm_atlas_dist(const srm_atlas *a, const srm_uv *s, uint32_t b);

/* β(r) and β'(r) of DESIGN §5.2 (paper §3.4, Appendix A). */
double srm_beta(double r, double delta0, double delta1);
double srm_beta_deriv(double r, double delta0, double delta1);
/* Blending weight w_b(s) = β(dist(s, b)) (0 for base vertices that are not corners of the
 * face holding s). */
double srm_atlas_weight(const srm_atlas *a, const srm_uv *s, uint32_t b);

/* ------------------------------------------------------------------------------------------ */
/* Mean-value weights and vertex areas (mvp.c)                                                */
/* ------------------------------------------------------------------------------------------ */

/* Floater's mean-value coordinates of every interior vertex v of the input mesh, in CSR form:
 * v's ring neighbours nbr[start[v] .. start[v+1]) in CCW order (srm_topo_ring's order) with
 * weights a_{v v'} > 0 summing to 1. Boundary and unused vertices have empty rows.
 * area[v] = σ(v), a third of the area of the faces around v (every used vertex). */
typedef struct srm_mvp {
    uint32_t vertex_count;
    uint32_t *start;           /* V + 1 */
    uint32_t *nbr;             /* start[V] */
    double *weight;            /* start[V] */
    double *area;              /* V */
    uint32_t guarded_angles;   /* ring angles near π whose tan(α/2) was capped */
    uint32_t guarded_vertices; /* rings with a (near) zero-length edge or an unusable sum:
                                  given uniform weights 1/d */
} srm_mvp;

/* The cap for tan(α/2) of ring angles α near π. */
#define SRM_MVP_TAN_MAX 1e8

/* Builds the weights and areas from positions (3 per vertex; pass the exaggerated positions
 * for the anisotropic variant, DESIGN §6). topo must be the input mesh's. Never produces NaN
 * or Inf; degenerate rings are counted in guarded_*. */
srm_status srm_mvp_build(srm_mvp *mvp, const srm_topo *topo, const double *positions,
                         srm_error *err);
void srm_mvp_free(srm_mvp *mvp);
/* Solves the sparse n × n system given by its rows (CSR: rp, ci, val) for the two right-hand
 * sides rhs[0..n) and rhs[n..2n), in place (KLU; mvp.c). SRM_ERR_NOMEM, or SRM_ERR_NUMERIC
 * when the matrix is singular. */
srm_status srm_mvp_solve(int n, const int *rp, const int *ci, const double *val, double *rhs);

/* Mean-value weights of one closed ring: centre x, ring positions ring[3j..3j+2] for
 * j = 0..d−1 in cyclic order; writes d weights summing to 1 into w. Returns the number of
 * guarded angles; *uniform (optional) is set when the ring fell back to uniform weights. */
uint32_t srm_mvp_ring_weights(const double x[3], const double *ring, uint32_t d, double *w,
                              bool *uniform);

/* ------------------------------------------------------------------------------------------ */
/* Edge-diamond regions (diamond.c)                                                           */
/* ------------------------------------------------------------------------------------------ */

/* The region Λ_e of base edge e = (b1, b2): faces t1 = (b1, b2, b3) and t2 = (b2, b1, b4)
 * (only t1 on a boundary edge), flattened by the hinge map ξ: b1 → (−½, 0), b2 → (½, 0),
 * b3 → (0, √3/2), b4 → (0, −√3/2). t1 lies in y₂ ≥ 0, t2 in y₂ ≤ 0.
 * Diamond corner k = 0..3 stands for b1..b4. For each k,
 *     ζ_k(y) = R_{b_k}(ξ⁻¹(y)) = e^{iθ_k} · κ_k(A_k Y + B_k),  Y = y₁ + i y₂,
 *     κ(w) = H(w^α),  H(p) = p |p|^{−q},  q = (α − 1) h / α,
 * with principal powers; A_k Y + B_k is a canonical coordinate of y in b_k's frame, chosen so
 * that its argument stays in [−π/3, π/3] over the whole diamond for b1 and b2 (one formula for
 * both faces, far from the branch cut) and in [0, π/3] on b3's face t1 / b4's face t2. ζ_3 is
 * defined on t1 only, ζ_4 on t2 only. */
typedef struct srm_diamond {
    uint32_t edge;           /* base edge id (topo->edge_of) */
    uint32_t he;             /* half-edge b1 → b2 of t1 */
    uint32_t b[4];           /* b1, b2, b3, b4 (b4 = SRM_NONE on a boundary edge) */
    uint32_t face[2];        /* t1, t2 (SRM_NONE on a boundary edge) */
    uint8_t corner_k[2][3];  /* diamond corner (0..3) of each corner slot of t1 and t2 */
    double A[4][2], B[4][2]; /* complex constants of the closed form */
    double rot[4][2];        /* e^{iθ_k}, θ_k = 2π m_k / n_k */
    uint32_t m[4];           /* fan index m_k of the rotation (k = 1: may equal the fan size) */
    uint32_t nk[4];          /* n(b_k) */
    double alpha[4];         /* 6 / n(b_k) */
    double expo[4];          /* α − (α − 1) h: ζ_k's radial exponent */
    double q[4];             /* (α − 1) h / α */
    double delta0, delta1;
} srm_diamond;

/* ξ(b_k) for k = 0..3. */
extern const double srm_diamond_corner_y[4][2];

/* Sets up the diamond of the half-edge he (b1 = tri[he], b2 = its dst, t1 = he / 3). Fails
 * (SRM_ERR_TOPOLOGY) when t1 and t2 share all three vertices (b3 == b4). */
srm_status srm_diamond_init(srm_diamond *d, const srm_atlas *a, uint32_t he, srm_error *err);
/* The diamond of base edge e, oriented by topo->edge_he[e] (a boundary edge's only face). */
srm_status srm_diamond_init_edge(srm_diamond *d, const srm_atlas *a, uint32_t e, srm_error *err);

static inline bool srm_diamond_is_boundary(const srm_diamond *d)
{
    return d->face[1] == SRM_NONE;
}

/* y = ξ(s). s may be stored in another face as long as it lies on the diamond's closure
 * (within SRM_UV_TOL); returns false, y untouched, when it does not. */
bool srm_diamond_to_y(const srm_diamond *d, const srm_atlas *a, const srm_uv *s, double y[2]);
/* s = ξ⁻¹(y): in t1 when y₂ ≥ 0 or the edge is a boundary edge, else in t2. Returns true when
 * y is in the closed diamond (coordinates ≥ −SRM_UV_TOL); otherwise the raw (partly negative)
 * coordinates are written and false is returned. */
bool srm_diamond_from_y(const srm_diamond *d, const double y[2], srm_uv *s);
/* y in the closed diamond, within tol (in y units). */
bool srm_diamond_contains(const srm_diamond *d, const double y[2], double tol);
/* Whether y lies in a face of the diamond that holds b_k (where ζ_k is R_{b_k}∘ξ⁻¹): always
 * for k = 0, 1; y₂ ≥ −tol for k = 2; y₂ ≤ tol for k = 3 (false on a boundary edge). */
bool srm_diamond_corner_covers(const srm_diamond *d, unsigned k, const double y[2], double tol);
/* Whether y, in the closed diamond, lies in the chart domain Ω_{b_k} (the open star of b_k):
 * the coordinate of b_k in the face holding y is positive. The diamond version of
 * srm_uv_in_chart, for "v and its ring lie in u⁻¹(Ω_{b_k})" in the energy. */
bool srm_diamond_in_chart(const srm_diamond *d, unsigned k, const double y[2]);

/* ζ_k(y) and, when jac is non-NULL, its real Jacobian jac[i][j] = ∂ζ_k^i / ∂y_j. At y = ξ(b_k)
 * itself (where the Jacobian is singular unless α = 1 and h = 0) it is evaluated a distance
 * 1e-12 from the corner along the argument-0 direction, so it stays finite. */
void srm_diamond_zeta(const srm_diamond *d, unsigned k, const double y[2], double zeta[2],
                      double jac[2][2]);

/* w_{b_k}(y) = β(|y − ξ(b_k)|) where ζ_k is defined (srm_diamond_corner_covers with tol 0),
 * else 0; grad (optional) receives its gradient. */
double srm_diamond_weight(const srm_diamond *d, unsigned k, const double y[2], double grad[2]);

/* ------------------------------------------------------------------------------------------ */
/* Initial parameterization (init.c; paper §4.1, DESIGN §5.4)                                  */
/* ------------------------------------------------------------------------------------------ */

struct srm_tiling;
struct srm_base;

typedef struct srm_param_init_stats {
    uint32_t tiles;
    uint32_t solved_tiles;       /* tiles with at least one free vertex (one sparse solve each) */
    uint32_t free_vertices;      /* unknowns of the MVP solves */
    uint32_t curve_vertices;     /* tile-boundary vertices: fixed near the Γ paths (inset) */
    uint32_t run_vertices;       /* surface-boundary vertices: fixed on base boundary edges */
    uint32_t unmatched_vertices; /* next to another tile but on no curve of the base (0 for a
                                    valid base); solved as free with their in-tile neighbours */
    uint32_t reordered_tiles;    /* tiles whose loop vertices' Γ points were not in increasing
                                    angular order around b and were reordered (strange curves) */
    uint32_t fallback_tiles;     /* interior tiles with fewer than three loop vertices: spread
                                    evenly around b */
    uint32_t relaxed_tiles;      /* tiles whose map from the circle layout onto the Voronoi cell was
                                    relaxed toward the circle to keep every triangle positive */
    uint32_t circle_tiles;       /* of those, tiles left on the circle itself */
    uint32_t tangled_tiles;      /* tiles with a non-positive triangle even on the circle (a loop
                                    that is not a simple polygon); should be 0 */
    uint32_t boundary_ears;      /* tile triangles with three surface-boundary vertices: they lie on
                                    the base boundary, degenerate in every chart (not counted in
                                    tangled_tiles) */
    uint32_t outside_values;     /* chart values that R_b⁻¹ had to clamp */
    uint32_t largest_system;     /* unknowns of the largest tile system */
    double seconds;
} srm_param_init_stats;

/* The inset: a tile's chart values are shrunk toward its base vertex by a homothety that moves
 * the edge midpoints c(e) (base distance ½) by (this factor) × (mean 3D length of the loop
 * vertices' crossed edges) × |Γ| / (3D length of their tile-boundary curve), i.e. half an input
 * edge in base units, at most SRM_INIT_INSET_MAX_FRACTION of ½. Without it every input triangle
 * straddling a tile boundary would be degenerate in every chart. */
#define SRM_INIT_INSET_FACTOR 0.5
#define SRM_INIT_INSET_MAX_FRACTION 0.5

/* The initial parameterization of DESIGN §5.4 (see init.c for the method): tile-boundary
 * vertices of tile b at the arclength points of their crossed edges on the Γ paths of b's
 * Voronoi cell (tile-corner vertices at the face barycenters), surface-boundary vertices at the
 * arclength points of their run on c(e_prev) → b → c(e_next); every other vertex of the tile
 * solves the mean-value system in the plane of R_b (one sparse LU per tile, KLU, tiles in
 * parallel), in a convex layout mapped onto the cell, so that no triangle of a tile is flipped in
 * its chart; then u(v) = R_b⁻¹(ρ(v)). positions are the ones the tiling was made with (3D
 * lengths); mvp is the mean-value data of the input (srm_mvp_build). uv receives one value per
 * input vertex (face SRM_NONE for vertices no face uses). stats is nullable. Errors:
 * SRM_ERR_TOPOLOGY when the tiling violates its conditions (a boundary run in a tile whose base
 * vertex is not on the base boundary, a whole boundary loop in one tile), SRM_ERR_NUMERIC when a
 * tile system is singular, SRM_ERR_NOMEM. Deterministic for any thread count. */
srm_status srm_param_init(const srm_topo *mesh_topo, const double *positions, const srm_mvp *mvp,
                          const struct srm_tiling *tiling, const struct srm_base *base,
                          const srm_atlas *atlas, srm_uv *uv,
                          srm_param_init_stats *stats, srm_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Bijectivity checks (bijective.c)                                                            */
/* ------------------------------------------------------------------------------------------ */

/* A chart triangle is degenerate when |2·signed area| ≤ SRM_FLIP_REL_EPS · (longest edge)² (or
 * all three images coincide), flipped when its signed area is negative beyond that. */
#define SRM_FLIP_REL_EPS 1e-10

typedef struct srm_flip_count {
    uint64_t triangles;  /* (triangle, chart) pairs examined */
    uint64_t flipped;
    uint64_t degenerate;
} srm_flip_count;

/* Counts the input triangles whose image ρ_b = R_b∘u is flipped or degenerate in a chart b.
 * With tile == NULL every chart counts every triangle whose three vertices lie in u⁻¹(Ω_b)
 * (srm_uv_in_chart): the triangles D_b the resampler uses. With tile (the label of every input
 * vertex, SRM_NONE for unused) only triangles whose three vertices are labelled b count, and
 * only in chart b when they all lie in u⁻¹(Ω_b) (the invariant "no flipped triangle in a tile's
 * chart"); a tile triangle with a vertex outside Ω_b counts as flipped. per_chart_flipped and
 * per_chart_degenerate (nullable, atlas->vertex_count entries each) receive the counts per
 * chart. Every vertex of mesh_topo's triangles must have a valid uv. */
/* Whether the plane triangle (p_0, p_1, p_2) holds the origin in its closure: about a base vertex
 * b at the origin such a face has no isometric layout (srm_chart_to_domain, srm_domain_triangle). */
static inline bool srm_holds_origin(const double p[3][2])
{
    int pos = 0, neg = 0;
    for (int k = 0; k < 3; k++) {
        const double c = p[k][0] * p[(k + 1) % 3][1] - p[k][1] * p[(k + 1) % 3][0];
        pos += c >= 0.0;
        neg += c <= 0.0;
    }
    return pos == 3 || neg == 3;
}

/* Twice the signed area of input face v's image in the domain and its longest squared edge,
 * laid out about a corner b of v[0]'s base face whose chart holds all three corners
 * (srm_chart_to_domain); false when there is none, or each holds b. A face can be positive in
 * every chart R_b and still degenerate here: three points on one straight piece of a tile's
 * boundary curve (a straight line of the domain, curved by R_b). */
bool srm_domain_triangle(const srm_atlas *atlas, const srm_uv *uv, const uint32_t v[3],
                         double *area2, double *longest2);
void srm_param_count_flips(const srm_topo *mesh_topo, const srm_atlas *atlas, const srm_uv *uv,
                           const uint32_t *tile, srm_flip_count *total,
                           uint32_t *per_chart_flipped, uint32_t *per_chart_degenerate);

/* Number of used input vertices (mesh_topo->out[v] != SRM_NONE) whose uv is not valid: face
 * ≥ face_count, a non-finite coordinate, a coordinate below −tol, or a sum farther than tol
 * from 1. *first_invalid (nullable) receives the first such vertex (SRM_NONE if none). */
uint32_t srm_param_count_invalid(const srm_topo *mesh_topo, uint32_t face_count, const srm_uv *uv,
                                 double tol, uint32_t *first_invalid);

/* SRM_PARAM_SECTION_INIT */

/* ------------------------------------------------------------------------------------------ */
/* Global smoothness energy and its optimization (energy.c, opt_edge.c, opt_vertex.c,         */
/* optimize.c; paper §4.2–4.3, Appendix A; DESIGN §5.5)                                       */
/* ------------------------------------------------------------------------------------------ */

/* J's terms centred at input vertex v:
 *     σ(v) Σ_{b: v and its ring ⊂ u⁻¹(Ω_b)} w_b(u(v)) |R_b(u(v)) − Σ_{v'} a_{vv'} R_b(u(v'))|²,
 * the charts b being the corners of v's face with a positive coordinate; 0 for vertices without
 * an MVP row (surface boundary, unused). uv holds one srm_uv per input vertex. */
double srm_energy_vertex(const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv,
                         uint32_t v);
/* J(u) over the whole mesh: a fixed partition into blocks summed in order, so the value is
 * bit-identical for any thread count (threads ≤ 0: the OpenMP default). */
double srm_energy(const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv, int threads);

/* The exact change of J caused by moving a set of vertices, and the triangles it flips, for
 * accepting or rejecting a region step. Begin with the old values in uv, write the new ones
 * of the moved vertices (no other vertex may change in between), then call _end. The affected terms of J are those centred at a moved vertex or at one of
 * its ring neighbours; the checked triangles are those touching a moved vertex, in every chart
 * R_b that holds their three vertices (a "new flip" is a non-positive signed area of the ρ_b
 * image in a chart where the triangle had a positive one, or was not held before). */
typedef struct srm_step_check {
    const srm_topo *mesh_topo;
    uint32_t centre_count;
    uint32_t *centre; /* sorted, unique */
    uint32_t face_count;
    uint32_t *face;           /* sorted, unique input faces */
    uint32_t (*chart)[3];     /* charts holding each face before (SRM_NONE: unused slot) */
    uint8_t (*positive)[3];   /* its signed area there was positive */
    uint8_t *flipped;         /* set by _end: the face has a new flip */
    double energy_before;     /* Σ srm_energy_vertex over the centres, before */
    /* the R_b images of the parameters every term and face above reads: vertex (sorted,
     * unique) i's image at corner k of its face, where its coordinate is positive; _end
     * recomputes the moved ones (table indices in moved); slot: a hash table of the vertices
     * (2^slot_bits of them, then as many rows of image) */
    uint32_t vertex_count, moved_count;
    uint32_t *vertex, *moved, *slot;
    unsigned slot_bits;
    double (*image)[3][2];
} srm_step_check;

srm_status srm_step_check_begin(srm_step_check *c, const srm_topo *mesh_topo,
                                const srm_mvp *mvp, const srm_atlas *atlas, const srm_uv *uv,
                                const uint32_t *moved, uint32_t moved_count, srm_error *err);
/* The affected part of J now (*energy_after) and the number of new flips (the faces are
 * marked in c->flipped). */
uint32_t srm_step_check_end(srm_step_check *c, const srm_mvp *mvp,
                            const srm_atlas *atlas, const srm_uv *uv, double *energy_after);
void srm_step_check_free(srm_step_check *c);

/* Signed area of the triangle (v0, v1, v2) in chart b (R_b images; positive = CCW). Returns
 * false when some vertex is not in Ω_b. */
bool srm_chart_triangle_area(const srm_atlas *a, uint32_t b, const srm_uv *uv,
                             const uint32_t v[3], double *area);
/* The charts holding all three vertices of input face f (candidates: the corners of its first
 * vertex's face with a positive coordinate; SRM_NONE in unused slots), and whether the face's
 * area is positive in each. */
void srm_face_charts(const srm_topo *mesh_topo, const srm_atlas *atlas, const srm_uv *uv,
                     uint32_t f, uint32_t chart[3], uint8_t positive[3]);
/* The same from the chart images of every vertex, srm_vertex_chart_images' (the same values:
 * each vertex's images computed once instead of once per face around it). */
void srm_face_charts_from(const srm_topo *mesh_topo, const srm_atlas *atlas, const srm_uv *uv,
                          const double (*image)[3][2], uint32_t f, uint32_t chart[3],
                          uint8_t positive[3]);
/* image[v][k]: R_b of the parameter of vertex v < n for each corner b (k) of its face where its
 * coordinate is positive (other entries unset), in parallel. */
void srm_vertex_chart_images(const srm_atlas *atlas, const srm_uv *uv, uint32_t n,
                             double (*image)[3][2]);
/* Input triangles with a non-positive area in some chart that holds all three vertices (a
 * flipped triangle of the parameterization), over the whole mesh. */
uint32_t srm_count_chart_flips(const srm_topo *mesh_topo, const srm_atlas *atlas,
                               const srm_uv *uv);

/* What the region steps share: the problem, and the input vertices bucketed by the base face
 * that stores their parameter (rebuilt by srm_opt_problem_index after vertices moved). */
typedef struct srm_opt_problem {
    const srm_topo *mesh_topo;
    const srm_mvp *mvp;
    const srm_atlas *atlas;
    srm_uv *uv;
    uint32_t *face_start;  /* base F + 1 */
    uint32_t *face_vertex; /* vertices in face order, ascending within a face */
    const double *stretch_c; /* per input face: weight c_f of its stretch term, or NULL for
                                the paper's F alone */
    const double *stretch_x; /* the positions the stretch term measures */
    bool plain_lbfgs;        /* edge regions without the preconditioner (opt_edge.c), for
                                tests and comparisons */
} srm_opt_problem;

srm_status srm_opt_problem_init(srm_opt_problem *p, const srm_topo *mesh_topo,
                                const srm_mvp *mvp, const srm_atlas *atlas, srm_uv *uv,
                                srm_error *err);
void srm_opt_problem_index(srm_opt_problem *p);
void srm_opt_problem_free(srm_opt_problem *p);

/* Per-thread scratch: a vertex → region-local index map (all SRM_NONE between regions). */
typedef struct srm_opt_workspace {
    uint32_t *local; /* input V */
} srm_opt_workspace;
srm_status srm_opt_workspace_init(srm_opt_workspace *w, uint32_t vertex_count, srm_error *err);
void srm_opt_workspace_free(srm_opt_workspace *w);

/* What one region step did. */
typedef struct srm_region_result {
    uint32_t free_count;    /* vertices allowed to move */
    bool improved;          /* the region's own energy went down (else nothing was written) */
    bool accepted;          /* new values kept: J did not rise and nothing flipped */
    uint32_t new_flips;     /* flips the rejected step would have made */
    int iterations;         /* L-BFGS iterations (edge regions) */
    int lbfgs_status;       /* liblbfgs' return code (edge regions) */
    double energy_before;   /* affected part of J before and after (after = before when */
    double energy_after;    /*   not improved or rejected) */
} srm_region_result;

/* Writes the new parameters s[i] of vertex[i] and keeps them when the exact change of J is ≤ 0
 * and no triangle flipped (srm_step_check); otherwise restores the old ones. Fills the
 * accepted / new_flips / energy_* fields of res. culprit (nullable, count entries, zeroed by
 * the caller) receives 1 for the moved vertices of the newly flipped triangles. */
srm_status srm_opt_apply_step(const srm_opt_problem *p, const uint32_t *vertex, const srm_uv *s,
                              uint32_t count, srm_region_result *res, uint8_t *culprit,
                              srm_error *err);

/* The energy F of an edge-diamond region Λ_e as a function of the free vertices' y = ξ(u).
 *
 * Free vertices Λ̌_e: the vertices with an MVP row whose parameter and whole ring lie in the
 * closed diamond. F is exactly the part of J that depends on them: every term of J centred at
 * a free vertex or at a ring neighbour of one, in the charts of b1..b4 (no other chart holds a
 * free vertex). So F = J − const and "F decreases ⇔ J decreases" up to rounding. Each term
 * (centre c, corner k) is active when c and its whole ring lie in Ω_{b_k}; for free vertices
 * this is srm_diamond_in_chart at the current y, for the fixed ones it is decided once.
 * Fixed ring members may lie outside the diamond; their R_{b_k}(u) are constants. */
typedef struct srm_edge_term {
    uint32_t centre_var;    /* free variable of the centre, or SRM_NONE for a fixed centre */
    uint8_t fixed_ok;       /* bit k: the fixed members (centre included) lie in Ω_{b_k} */
    double sigma;           /* σ(c) */
    double w[4];            /* fixed centre: w_{b_k}(u(c)) */
    double zc[4][2];        /* fixed centre: R_{b_k}(u(c)) */
    double fixed_sum[4][2]; /* Σ a_{cv'} R_{b_k}(u(v')) over the fixed ring members */
    uint32_t ring_start, ring_end; /* free ring members in ring_var / ring_a */
} srm_edge_term;

/* An input face of a region's stretch term (stretch.c, beyond the paper): each corner is a
 * free variable or, when var is SRM_NONE, fixed at y. */
typedef struct srm_stretch_face {
    uint32_t var[3];
    double y[3][2];
    double c;          /* the face's weight c_f (its share of the floor) */
    double gram[3];    /* G' = c_f / (2 A_f) · (q_i · q_j) with the corners taken relative to
                        * corner 0, so that only its 1–2 block is non-zero: G'_11, G'_12, G'_22 */
} srm_stretch_face;

/* The weights c_f = γ d̄ A_f a_f of every input face (stretch.c): the term of a conformal
 * face is c_f / d_f. Areas are those of the surface with its metric scaled by the sampling
 * density of srm_density_weights(max_density). *weights = NULL when gamma ≤ 0 (the paper's F
 * alone). */
srm_status srm_stretch_weights(const srm_topo *mesh_topo, const double *positions,
                               uint32_t base_face_count, double gamma, double max_density,
                               double **weights, srm_error *err);
/* Sets the face's weight c and its surface metric from the corners' positions. */
void srm_stretch_face_set(srm_stretch_face *sf, double c, const double *positions,
                          const uint32_t corners[3]);
/* Twice the signed y-plane area of the face (corners written to c). */
double srm_stretch_area2(const srm_stretch_face *f, const double *y, double c[3][2]);
/* The lower bound of Σ c_f / area_y at the faces' total area at y. */
double srm_stretch_floor(const srm_stretch_face *faces, uint32_t count, const double *y);
/* One face's term N / d2² at the domain corners c, +∞ when their area is ≤ 0; its gradient with
 * respect to each corner in g when non-NULL. */
double srm_stretch_face_energy(const srm_stretch_face *sf, double c[3][2], double g[3][2]);
/* Σ_f γ d̄ A_f (Γ_f² + γ_f²) / 2 − floor at the free variables y, its gradient added to grad (2 per
 * variable) when non-NULL; +∞ once a face has area ≤ 0. */
double srm_stretch_energy(const srm_stretch_face *faces, uint32_t count, double floor,
                          const double *y, double *grad);

/* The stretch term of a vertex region (opt_vertex_stretch.c): its unknowns are points ρ of the
 * plane of R_b, laid out in the domain face by face (srm_chart_to_domain with the face's phi0);
 * the fixed corners' y are laid out already. */
typedef struct srm_vertex_stretch {
    const srm_atlas *atlas;
    uint32_t b;
    double inv_alpha, q; /* 1/α and 1/p of R_b */
    uint32_t count;
    srm_stretch_face *face;
    double *phi0;
    double *turn;       /* 2 per face: e^{−iφ0/α} */
    double seam[2];     /* e^{2πi/α}: the turn across the fan's seam */
    uint32_t var_count; /* unknowns */
    double *cache;      /* 7 per unknown: its point at reference angle 0, Jacobian, arg ρ */
    double floor;       /* as srm_stretch_floor, at the start */
} srm_vertex_stretch;
/* The faces around the n free vertices (unknown i at free_vertex[i]; a member's unknown is
 * var_of_member[local[v]]); false when out of memory. */
bool srm_vertex_stretch_build(srm_vertex_stretch *vs, const srm_opt_problem *p, uint32_t b,
                              const uint32_t *local, const uint32_t *var_of_member,
                              const uint32_t *free_vertex, uint32_t n);
/* S − floor at the unknowns x (2 per unknown, in the plane of R_b), its gradient added to grad
 * when non-NULL; +∞ once a face turns over. */
double srm_vertex_stretch_energy(srm_vertex_stretch *vs, const double *x, double *grad);
void srm_vertex_stretch_free(srm_vertex_stretch *vs);

typedef struct srm_edge_region {
    srm_diamond d;
    uint32_t free_count;
    uint32_t *free_vertex; /* input vertex of each free variable (ascending) */
    double *y0;            /* 2 per free variable: the starting y */
    uint32_t term_count;
    srm_edge_term *term;
    uint32_t ring_count; /* entries used in ring_var / ring_a */
    uint32_t *ring_var;
    double *ring_a;
    double f0;    /* the objective at y0: F(y0), plus S(y0) − floor with the stretch term */
    double scale; /* 1 / f0 (1 when f0 = 0): what L-BFGS sees is scale · objective */
    /* evaluation scratch (one region is evaluated by one thread) */
    uint8_t *in_chart;   /* 4 per free variable: 0 not in Ω_{b_k}, 1 in it, 2 ζ_k computed */
    double *zeta;        /* 8 per free variable */
    double *jac;         /* 16 per free variable */
    uint32_t stretch_count;
    srm_stretch_face *stretch;
    double stretch_floor; /* lower bound of the stretch term at a fixed total area */
} srm_edge_region;

/* Collects the region of base edge e from the current uv (p's index must be current). */
srm_status srm_edge_region_build(srm_edge_region *r, const srm_opt_problem *p, uint32_t edge,
                                 srm_opt_workspace *ws, srm_error *err);
void srm_edge_region_free(srm_edge_region *r);
/* The region's objective (unscaled): F(y), plus the stretch term S(y) − floor when the problem
 * has stretch weights; when grad is non-NULL its gradient (2 per free variable). +INFINITY
 * (gradient 0) when a free vertex lies outside the closed diamond or a stretch face turns
 * over. */
double srm_edge_region_energy(srm_edge_region *r, const double *y, double *grad);

/* L-BFGS settings of the edge and vertex regions. */
#define SRM_OPT_LBFGS_MAX_ITERATIONS 100
#define SRM_OPT_LBFGS_EPSILON 1e-5 /* |g| ≤ ε max(1, |y|), g of the scaled F */
#define SRM_OPT_LBFGS_PAST 3       /* stop when the scaled F fell by less than */
#define SRM_OPT_LBFGS_DELTA 1e-4   /*   δ (relative) over the last 3 iterations */
#define SRM_OPT_PRECOND_DAMPING 1e-6 /* share of the mean diagonal added to H */

/* A fixed preconditioner (precond.c) of an objective of n points of the plane: the
 * factorization P H Pᵀ = L D Lᵀ of a symmetric positive definite n × n matrix H that
 * approximates its Hessian on each coordinate alike (H ⊗ I₂), used as the change of variables
 * y = y0 + Pᵀ L⁻ᵀ D^{−½} z. H = Σ_g Σ_{u, v ∈ g} a_u · a_v + β I over groups g of points, each
 * with a vector a of `width` values (a residual's derivatives, say). */
typedef struct srm_precond_rows {
    uint32_t n;      /* points */
    unsigned width;  /* values per entry */
    size_t count;    /* groups */
    size_t *start;   /* count + 1 */
    uint32_t *var;   /* point of each entry */
    double *value;   /* width per entry */
} srm_precond_rows;

typedef struct srm_precond {
    uint32_t n;
    uint32_t *perm; /* row k of L is variable perm[k] */
    uint32_t *col;  /* n + 1: the entries of L below the diagonal, by column (unit diagonal) */
    uint32_t *row;
    float *val;    /* single precision: a preconditioner needs no more, and the solves run
                    * at memory speed (the map it defines, and its transpose, stay exact) */
    double *scale; /* D^{−½} */
    double *work;  /* 2n, scratch of the solves */
} srm_precond;

/* Factors H with β = damping × the mean diagonal of the rest. SRM_ERR_NUMERIC when it is not
 * numerically positive definite, SRM_ERR_NOMEM, SRM_ERR_INVALID for no points (pc is then
 * empty). */
srm_status srm_precond_factor(srm_precond *pc, const srm_precond_rows *a, double damping);
void srm_precond_free(srm_precond *pc);
/* y = y0 + Pᵀ L⁻ᵀ D^{−½} z (y must not alias z or y0), on each coordinate. */
void srm_precond_to_y(const srm_precond *pc, const double *y0, const double *z, double *y);
/* gz = D^{−½} L⁻¹ P gy, the gradient in z of the gradient gy in y, on each coordinate. */
void srm_precond_gradient(const srm_precond *pc, const double *gy, double *gz);

/* Runs liblbfgs with those settings on the n variables x (in place), objective and gradient from
 * evaluate(instance, …), progress (nullable) after each iteration; returns liblbfgs' status. */
int srm_opt_lbfgs(int n, double *x, lbfgs_evaluate_t evaluate, lbfgs_progress_t progress,
                  void *instance);

/* One edge-region step: build, minimize the objective (F, or F + S) with L-BFGS keeping the free vertices in the closed
 * diamond, map back to u (a vertex may change face), then keep the result only when the exact
 * change of J is ≤ 0 and no triangle flipped. */
srm_status srm_opt_edge_region(const srm_opt_problem *p, uint32_t edge, srm_opt_workspace *ws,
                               srm_region_result *res, srm_error *err);

/* One vertex-region step Λ'_b = {s : dist(s, b) < Δ0}: the vertices there whose ring lies
 * there too solve the MVP system in the plane of R_b (KLU), the others are fixed; mapped back
 * with R_b⁻¹ and accepted as the edge step. */
srm_status srm_opt_vertex_region(const srm_opt_problem *p, uint32_t b, srm_opt_workspace *ws,
                                 srm_region_result *res, srm_error *err);

typedef struct srm_optimize_stats {
    double energy_initial;     /* J before */
    double energy_final;       /* J after */
    uint32_t edge_regions;     /* edge-region steps run (regions with free vertices) */
    uint32_t vertex_regions;   /* vertex-region steps run */
    uint32_t rejected_regions; /* steps undone because J rose or a triangle flipped */
    uint64_t lbfgs_iterations; /* over all edge regions */
    double seconds_edge;       /* wall time of the edge regions */
    double seconds_vertex;     /* and of the vertex regions */
    uint32_t untangled_regions; /* srm_param_untangle's repairs before the first pass */
    double seconds_untangle;    /* wall time of that untangling */
} srm_optimize_stats;

/* The default γ: measured on horse, bunny and 3holes (DESIGN §5.5, bench/results/optimize.md). */
#define SRM_DEFAULT_STRETCH 3.0

typedef struct srm_optimize_options {
    uint32_t passes; /* 0 = nothing, only J is reported */
    int threads;     /* ≤ 0: the OpenMP default */
    double stretch;  /* γ of the edge regions' stretch term (stretch.c); 0 = the paper's F */
    double density;  /* the largest relative sampling density on curved parts (density.c),
                        carried by the stretch term; ≤ 1 (and 0, the default of an
                        initializer that leaves it out): uniform */
} srm_optimize_options;

/* Optimizes the parameterization uv (one srm_uv per input vertex of mesh_topo) for J:
 * `passes` times all edge regions, then all vertex regions (paper §4.3), after untangling uv
 * (srm_param_untangle: faces degenerate in the domain would be out of the stretch term's
 * reach). The edge regions minimize F + S (S the stretch term, measured on `positions`, which
 * may be NULL when opt->stretch is 0), the vertex regions the mean-value residuals plus S from
 * the paper's solve; a step is kept only when J itself does not rise. Regions are processed
 * in a fixed colour order; regions of one colour touch disjoint data and run in parallel with
 * results bit-identical for any thread count. stats is optional. On failure (SRM_ERR_NOMEM)
 * uv is a valid, partly optimized parameterization. */
srm_status srm_param_optimize(const srm_topo *mesh_topo, const double *positions,
                              const srm_mvp *mvp, const srm_atlas *atlas, srm_uv *uv,
                              const srm_optimize_options *opt, srm_optimize_stats *stats,
                              srm_error *err);

/* SRM_PARAM_SECTION_OPTIMIZE */

/* ------------------------------------------------------------------------------------------ */
/* Untangling (untangle.c)                                                                    */
/* ------------------------------------------------------------------------------------------ */

#define SRM_UNTANGLE_MAX_RINGS 12/* largest neighbourhood re-solved around a flipped triangle */
#define SRM_UNTANGLE_SWEEPS 4    /* passes over the mesh while some repair succeeds */
#define SRM_UNTANGLE_DOMAIN_RINGS 4 /* for a triangle only bad in the domain (flipped in no chart) */

typedef struct srm_untangle_stats {
    uint32_t flips_before;     /* triangles with area <= 0 in a chart (srm_count_chart_flips) */
    uint32_t flips_after;
    uint32_t repaired_regions; /* local re-solves kept */
    uint32_t sweeps;
} srm_untangle_stats;

/* Repairs flipped chart triangles by local mean-value re-solves (see untangle.c); a repair is
 * kept only when it lowers the flips around it. Fails only with SRM_ERR_NOMEM (uv stays a
 * valid parameterization). */
srm_status srm_param_untangle(const srm_topo *mesh_topo, const srm_mvp *mvp,
                              const srm_atlas *atlas, srm_uv *uv, srm_untangle_stats *stats,
                              srm_error *err);

#endif
