/* Edge-diamond regions Λ_e (paper §4.3 and Appendix A, DESIGN §5.5): the hinge map ξ that
 * flattens the two faces of a base edge, and the closed-form charts ζ_k = R_{b_k} ∘ ξ⁻¹ with
 * their real Jacobians and blending weights.
 *
 * Derivation (Y = y₁ + i y₂; ξ is a similarity on each face, so the canonical coordinate of b_k
 * is W = A_k Y + B_k with |A_k| = 1, fixed by where two corners go):
 *   b1 in t1 = (b1, b2, b3): W = 0 at ξ(b1) = −½, W = 1 at ξ(b2) = ½         → A = 1,  B = ½;
 *      in t2 = (b2, b1, b4) b1's frame is e^{iπ/3} W with fan index m − 1, and
 *      α (arg W + π/3) + 2π(m − 1)/n = α arg W + 2πm/n: the same formula, arg W ∈ [−π/3, 0].
 *   b2: in t2 W = 0 at ½, W = 1 at ξ(b1) = −½                                → A = −1, B = ½,
 *      with b2's fan index of t2 (= its index of t1 plus one); on t1 arg W ∈ [−π/3, 0] by the
 *      same argument (this also covers boundary edges, where that index is the fan size).
 *   b3 in t1, frame (b3, b1, b2): W = 0 at i√3/2, W = 1 at −½                → A = e^{2πi/3},
 *      B = ¾ + i√3/4; its fan index of t1.
 *   b4 in t2, frame (b4, b2, b1): W = 0 at −i√3/2, W = 1 at ½                → A = e^{−iπ/3},
 *      B = ¾ + i√3/4; its fan index of t2.
 * (The appendix prints A_3 = i, B_3 = √3/2 and A_4 = −i, B_4 = −√3/2: those frames are turned by
 * ±π/6 against the canonical one and would need an extra rotation by απ/6.) So for b1 and b2 the
 * argument of W stays in [−π/3, π/3] on the whole diamond and the principal power is continuous
 * across e. ζ_k = e^{iθ_k} H(W^α), H(p) = p |p|^{−q}; its Jacobian is Rot(θ_k) · DH(p) · C with
 * C the real matrix of the complex derivative α A W^{α−1} (κ itself is not holomorphic). */
#include "param.h"

#include <math.h>

static const double SQRT3_2 = 0.86602540378443864676;
static const double PI = 3.14159265358979323846;
/* Where the singular Jacobian at a corner is evaluated instead (see param.h). */
static const double CORNER_EPS = 1e-12;

const double srm_diamond_corner_y[4][2] = {
    {-0.5, 0.0}, {0.5, 0.0}, {0.0, 0.86602540378443864676}, {0.0, -0.86602540378443864676}};

static void set_corner(srm_diamond *d, const srm_atlas *a, unsigned k, uint32_t b, double are,
                       double aim, double bre, double bim, uint32_t m)
{
    d->b[k] = b;
    d->A[k][0] = are;
    d->A[k][1] = aim;
    d->B[k][0] = bre;
    d->B[k][1] = bim;
    d->nk[k] = a->n[b];
    d->m[k] = m;
    double theta = 2.0 * PI * (double)m / (double)a->n[b];
    d->rot[k][0] = cos(theta);
    d->rot[k][1] = sin(theta);
    d->alpha[k] = srm_atlas_alpha(a, b);
    d->expo[k] = srm_atlas_radial_exponent(a, b);
    d->q[k] = (d->alpha[k] - 1.0) * a->params.h / d->alpha[k];
}

srm_status srm_diamond_init(srm_diamond *d, const srm_atlas *a, uint32_t he, srm_error *err)
{
    const srm_topo *t = a->topo;
    if (he >= 3 * a->face_count)
        return srm_fail(err, SRM_ERR_INVALID,
                        "half-edge %u does not exist (the base mesh has %u faces)", he,
                        a->face_count);
    const uint32_t *tri = a->tri;
    uint32_t nx = srm_he_next(he), pv = srm_he_prev(he), tw = t->twin[he];
    d->edge = t->edge_of[he];
    d->he = he;
    d->face[0] = he / 3;
    d->corner_k[0][he % 3] = 0;
    d->corner_k[0][nx % 3] = 1;
    d->corner_k[0][pv % 3] = 2;
    d->delta0 = a->params.delta0;
    d->delta1 = a->params.delta1;
    uint32_t b1 = tri[he], b2 = tri[nx];
    set_corner(d, a, 0, b1, 1.0, 0.0, 0.5, 0.0, a->fan_index[he]);
    uint32_t m2 = a->fan_index[nx] + 1;
    if (!a->boundary[b2]) m2 %= a->n[b2];
    set_corner(d, a, 1, b2, -1.0, 0.0, 0.5, 0.0, m2);
    set_corner(d, a, 2, tri[pv], -0.5, SQRT3_2, 0.75, 0.5 * SQRT3_2, a->fan_index[pv]);
    if (tw == SRM_NONE) {
        d->face[1] = SRM_NONE;
        d->b[3] = SRM_NONE;
        d->corner_k[1][0] = d->corner_k[1][1] = d->corner_k[1][2] = 3;
        d->nk[3] = d->m[3] = 0;
        d->alpha[3] = d->expo[3] = 1.0;
        d->q[3] = 0.0;
        d->A[3][0] = d->A[3][1] = d->B[3][0] = d->B[3][1] = 0.0;
        d->rot[3][0] = 1.0;
        d->rot[3][1] = 0.0;
        return SRM_OK;
    }
    uint32_t tpv = srm_he_prev(tw);
    if (tri[tpv] == tri[pv])
        return srm_fail(err, SRM_ERR_TOPOLOGY,
                        "base faces %u and %u on edge (%u, %u) share all three vertices", he / 3,
                        tw / 3, b1, b2);
    d->face[1] = tw / 3;
    d->corner_k[1][tw % 3] = 1;
    d->corner_k[1][srm_he_next(tw) % 3] = 0;
    d->corner_k[1][tpv % 3] = 3;
    set_corner(d, a, 3, tri[tpv], 0.5, -SQRT3_2, 0.75, 0.5 * SQRT3_2, a->fan_index[tpv]);
    return SRM_OK;
}

srm_status srm_diamond_init_edge(srm_diamond *d, const srm_atlas *a, uint32_t e, srm_error *err)
{
    if (e >= a->topo->edge_count)
        return srm_fail(err, SRM_ERR_INVALID,
                        "base edge %u does not exist (the base mesh has %u edges)", e,
                        a->topo->edge_count);
    return srm_diamond_init(d, a, a->topo->edge_he[e], err);
}

/* ---- hinge map ---- */

static void face_to_y(const srm_diamond *d, unsigned j, const double bary[3], double y[2])
{
    y[0] = y[1] = 0.0;
    for (unsigned c = 0; c < 3; c++) {
        const double *p = srm_diamond_corner_y[d->corner_k[j][c]];
        y[0] += bary[c] * p[0];
        y[1] += bary[c] * p[1];
    }
}

bool srm_diamond_to_y(const srm_diamond *d, const srm_atlas *a, const srm_uv *s, double y[2])
{
    unsigned faces = srm_diamond_is_boundary(d) ? 1 : 2;
    for (unsigned j = 0; j < faces; j++)
        if (s->face == d->face[j]) {
            face_to_y(d, j, s->bary, y);
            return true;
        }
    for (unsigned j = 0; j < faces; j++) {
        srm_uv in;
        if (srm_uv_in_face(a->tri, s, d->face[j], SRM_UV_TOL, &in)) {
            face_to_y(d, j, in.bary, y);
            return true;
        }
    }
    return false;
}

bool srm_diamond_from_y(const srm_diamond *d, const double y[2], srm_uv *s)
{
    unsigned j = (y[1] >= 0.0 || srm_diamond_is_boundary(d)) ? 0 : 1;
    double lam[4];
    double apex = (j == 0 ? y[1] : -y[1]) / SQRT3_2; /* coordinate of b3 (t1) or b4 (t2) */
    lam[0] = 0.5 * (1.0 - apex) - y[0];
    lam[1] = 0.5 * (1.0 - apex) + y[0];
    lam[2] = lam[3] = apex;
    s->face = d->face[j];
    bool inside = true;
    for (unsigned c = 0; c < 3; c++) {
        s->bary[c] = lam[d->corner_k[j][c]];
        inside = inside && s->bary[c] >= -SRM_UV_TOL;
    }
    return inside;
}

bool srm_diamond_contains(const srm_diamond *d, const double y[2], double tol)
{
    if (srm_diamond_is_boundary(d) && y[1] < -tol) return false;
    return fabs(y[0]) + fabs(y[1]) / (2.0 * SQRT3_2) <= 0.5 + tol;
}

bool srm_diamond_corner_covers(const srm_diamond *d, unsigned k, const double y[2], double tol)
{
    switch (k) {
    case 0:
    case 1:
        return true;
    case 2:
        return y[1] >= -tol;
    default:
        return !srm_diamond_is_boundary(d) && y[1] <= tol;
    }
}

bool srm_diamond_in_chart(const srm_diamond *d, unsigned k, const double y[2])
{
    if (!srm_diamond_contains(d, y, 0.0)) return false;
    double lower = 0.5 - fabs(y[1]) / (2.0 * SQRT3_2); /* ½ (1 − apex coordinate) */
    switch (k) {
    case 0:
        return lower - y[0] > 0.0;
    case 1:
        return lower + y[0] > 0.0;
    case 2:
        return y[1] > 0.0;
    default:
        return !srm_diamond_is_boundary(d) && y[1] < 0.0;
    }
}

/* ---- closed-form charts ---- */

/* dst = Rot(c) · m for a complex c and a 2×2 matrix m */
static void rotate_matrix(const double c[2], double m[2][2])
{
    for (int j = 0; j < 2; j++) {
        double m0 = m[0][j], m1 = m[1][j];
        m[0][j] = c[0] * m0 - c[1] * m1;
        m[1][j] = c[1] * m0 + c[0] * m1;
    }
}

/* The Jacobian of Y ↦ e^{iθ} H(W^α), W = A (Y − ξ(b_k)) ≠ 0, from the quantities the value
 * needed: ρ = |W|, wn = W / ρ, u = (cos αφ, sin αφ) and rad = ρ^{expo}. The complex derivative
 * of Y ↦ W^α is c = α A W^{α−1} = α A ρ^{α−1} u conj(wn); DH at p = W^α is |p|^{−q} (I − q u uᵀ),
 * and |p|^{−q} ρ^{α−1} = ρ^{expo − 1} = rad / ρ, so no further power or trigonometric call. */
static void zeta_jacobian(const srm_diamond *d, unsigned k, double rho, const double wn[2],
                          const double u[2], double rad, double jac[2][2])
{
    const double *A = d->A[k];
    double q = d->q[k], scale = d->alpha[k] * rad / rho;
    double uc0 = u[0] * wn[0] + u[1] * wn[1], uc1 = u[1] * wn[0] - u[0] * wn[1]; /* u·conj(wn) */
    double c0 = scale * (A[0] * uc0 - A[1] * uc1), c1 = scale * (A[0] * uc1 + A[1] * uc0);
    double h00 = 1.0 - q * u[0] * u[0], h01 = -q * u[0] * u[1], h11 = 1.0 - q * u[1] * u[1];
    /* DH · C with C = [[c0, −c1], [c1, c0]], the real matrix of multiplication by c */
    jac[0][0] = h00 * c0 + h01 * c1;
    jac[0][1] = -h00 * c1 + h01 * c0;
    jac[1][0] = h01 * c0 + h11 * c1;
    jac[1][1] = -h01 * c1 + h11 * c0;
    rotate_matrix(d->rot[k], jac);
}

void srm_diamond_zeta(const srm_diamond *d, unsigned k, const double y[2], double zeta[2],
                      double jac[2][2])
{
    /* W = A (Y − ξ(b_k)) = A Y + B, written so that W is exactly 0 at the corner and loses no
     * digits to cancellation near it */
    const double *A = d->A[k];
    double dy0 = y[0] - srm_diamond_corner_y[k][0], dy1 = y[1] - srm_diamond_corner_y[k][1];
    double w[2] = {A[0] * dy0 - A[1] * dy1, A[0] * dy1 + A[1] * dy0};
    if (d->alpha[k] == 1.0) { /* valence 6: ζ_k = e^{iθ} W is affine (no power, no angle) */
        const double *R = d->rot[k];
        zeta[0] = R[0] * w[0] - R[1] * w[1];
        zeta[1] = R[1] * w[0] + R[0] * w[1];
        if (jac) {
            double c0 = R[0] * A[0] - R[1] * A[1], c1 = R[0] * A[1] + R[1] * A[0];
            jac[0][0] = jac[1][1] = c0;
            jac[0][1] = -c1;
            jac[1][0] = c1;
        }
        return;
    }
    double rho2 = w[0] * w[0] + w[1] * w[1];
    double phi = rho2 > 0.0 ? atan2(w[1], w[0]) : 0.0;
    double rad = srm_pow_half(rho2, d->expo[k]); /* |W|^expo */
    double u[2] = {cos(d->alpha[k] * phi), sin(d->alpha[k] * phi)};
    zeta[0] = rad * (d->rot[k][0] * u[0] - d->rot[k][1] * u[1]);
    zeta[1] = rad * (d->rot[k][1] * u[0] + d->rot[k][0] * u[1]);
    if (!jac) return;
    double rho = sqrt(rho2), wn[2];
    if (rho < CORNER_EPS) { /* evaluate at W = CORNER_EPS instead (argument 0) */
        rho = CORNER_EPS;
        rad = pow(CORNER_EPS, d->expo[k]);
        u[0] = wn[0] = 1.0;
        u[1] = wn[1] = 0.0;
    } else {
        wn[0] = w[0] / rho;
        wn[1] = w[1] / rho;
    }
    zeta_jacobian(d, k, rho, wn, u, rad, jac);
}

double srm_diamond_weight(const srm_diamond *d, unsigned k, const double y[2], double grad[2])
{
    if (grad) grad[0] = grad[1] = 0.0;
    if (!srm_diamond_corner_covers(d, k, y, 0.0)) return 0.0;
    double dx = y[0] - srm_diamond_corner_y[k][0], dy = y[1] - srm_diamond_corner_y[k][1];
    double r = sqrt(dx * dx + dy * dy);
    if (grad && r > 0.0) {
        double g = srm_beta_deriv(r, d->delta0, d->delta1) / r;
        grad[0] = g * dx;
        grad[1] = g * dy;
    }
    return srm_beta(r, d->delta0, d->delta1);
}
