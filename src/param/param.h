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

/* SRM_PARAM_SECTION_INIT */

/* SRM_PARAM_SECTION_OPTIMIZE */

#endif
