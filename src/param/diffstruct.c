/* The differential structure of the base mesh (paper §3.2, DESIGN §5.1): the fan of every base
 * vertex, the chart maps R_b and their inverses; the base metric and the blending weights β
 * (paper §3.3–3.4, DESIGN §5.2); and the srm_uv helpers they rest on.
 *
 * R_b(s) = |z|^{α−(α−1)h} · e^{iΦ}, Φ = (2π/n)(m + t), t = arg z / (π/3) ∈ [0, 1], which is
 * κ(z) e^{2πim/n} with κ(z) = z^α |z|^{−(α−1)h}. Writing the angle through t instead of taking a
 * complex power of a rotated value keeps the branch cut out of the way and makes the two sides
 * of a fan edge agree: t = 1 in τ_m and t = 0 in τ_{m+1} give the same Φ. */
#include "param.h"

#include <assert.h>
#include <math.h>
#include <string.h>

static const double SQRT3_2 = 0.86602540378443864676; /* √3/2 = sin(π/3) */
static const double PI = 3.14159265358979323846;

/* ---- parameters ---- */

void srm_chart_params_default(srm_chart_params *p)
{
    p->h = 1.0;
    p->delta0 = 0.4;
    p->delta1 = 0.75;
}

srm_status srm_chart_params_check(const srm_chart_params *p, srm_error *err)
{
    if (!(p->h >= 0.0 && p->h <= 1.0))
        return srm_fail(err, SRM_ERR_INVALID, "h = %g is out of range: it must lie in [0, 1]",
                        p->h);
    if (!(p->delta0 > 0.0 && p->delta0 < p->delta1 && p->delta1 < 1.0))
        return srm_fail(err, SRM_ERR_INVALID,
                        "blending radii delta0 = %g, delta1 = %g are invalid: they must satisfy "
                        "0 < delta0 < delta1 < 1",
                        p->delta0, p->delta1);
    return SRM_OK;
}

/* ---- srm_uv ---- */

double srm_uv_normalize(srm_uv *s)
{
    double clamped = 0.0, sum = 0.0;
    for (int k = 0; k < 3; k++) {
        if (!(s->bary[k] >= 0.0)) { /* also catches NaN */
            double c = s->bary[k] < 0.0 ? -s->bary[k] : INFINITY;
            if (c > clamped) clamped = c;
            s->bary[k] = 0.0;
        }
        sum += s->bary[k];
    }
    if (!(sum > 0.0) || !isfinite(sum)) {
        s->bary[0] = s->bary[1] = s->bary[2] = 1.0 / 3.0;
        return clamped > 0.0 ? clamped : INFINITY;
    }
    for (int k = 0; k < 3; k++)
        s->bary[k] /= sum;
    return clamped;
}

unsigned srm_face_corner(const uint32_t *tri, uint32_t f, uint32_t b)
{
    const uint32_t *t = tri + 3 * (size_t)f;
    return t[0] == b ? 0u : t[1] == b ? 1u : t[2] == b ? 2u : 3u;
}

bool srm_uv_in_chart(const uint32_t *tri, const srm_uv *s, uint32_t b)
{
    unsigned k = srm_face_corner(tri, s->face, b);
    return k < 3 && s->bary[k] > 0.0;
}

srm_uv srm_uv_face_center(uint32_t f)
{
    srm_uv s = {f, {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0}};
    return s;
}

srm_uv srm_uv_on_half_edge(uint32_t he, double t)
{
    srm_uv s = {he / 3, {0.0, 0.0, 0.0}};
    s.bary[he % 3] = 1.0 - t;
    s.bary[srm_he_next(he) % 3] = t;
    return s;
}

srm_uv srm_uv_lerp(const srm_uv *a, const srm_uv *b, double t)
{
    assert(a->face == b->face);
    srm_uv s = {a->face, {0.0, 0.0, 0.0}};
    for (int k = 0; k < 3; k++)
        s.bary[k] = (1.0 - t) * a->bary[k] + t * b->bary[k];
    return s;
}

bool srm_uv_in_face(const uint32_t *tri, const srm_uv *s, uint32_t f, double tol, srm_uv *out)
{
    if (s->face == f) {
        *out = *s;
        return true;
    }
    srm_uv r = {f, {0.0, 0.0, 0.0}};
    for (unsigned j = 0; j < 3; j++) {
        unsigned c = srm_face_corner(tri, f, tri[3 * (size_t)s->face + j]);
        if (c < 3)
            r.bary[c] += s->bary[j];
        else if (s->bary[j] > tol)
            return false;
    }
    if (srm_uv_normalize(&r) > tol) return false;
    *out = r;
    return true;
}

/* ---- fans ---- */

void srm_atlas_free(srm_atlas *a)
{
    if (!a) return;
    srm_free(a->fan_start);
    srm_free(a->fan_he);
    srm_free(a->fan_index);
    srm_free(a->n);
    srm_free(a->boundary);
    memset(a, 0, sizeof *a);
}

/* Walks b's fan CCW from out[b] (the boundary half-edge on a boundary vertex), recording
 * every outgoing half-edge and its fan index. */
static uint32_t walk_fan(srm_atlas *a, uint32_t b, uint32_t pos)
{
    const srm_topo *t = a->topo;
    uint32_t h0 = t->out[b], m = 0;
    if (h0 == SRM_NONE) return 0;
    for (uint32_t h = h0; h != SRM_NONE; h = srm_topo_ccw(t, h)) {
        a->fan_he[pos + m] = h;
        a->fan_index[h] = m;
        m++;
        if (srm_topo_ccw(t, h) == h0) break;
    }
    return m;
}

srm_status srm_atlas_build(srm_atlas *a, const srm_topo *topo, const srm_chart_params *params,
                           srm_error *err)
{
    memset(a, 0, sizeof *a);
    srm_status st = srm_chart_params_check(params, err);
    if (st != SRM_OK) return st;
    const uint32_t nv = topo->vertex_count, nh = 3 * topo->face_count;
    a->vertex_count = nv;
    a->face_count = topo->face_count;
    a->tri = topo->tri;
    a->topo = topo;
    a->params = *params;
    a->fan_start = srm_alloc_array((size_t)nv + 1, sizeof *a->fan_start);
    a->fan_he = srm_alloc_array(nh, sizeof *a->fan_he);
    a->fan_index = srm_alloc_array(nh, sizeof *a->fan_index);
    a->n = srm_alloc_array(nv, sizeof *a->n);
    a->boundary = srm_alloc_array(nv, sizeof *a->boundary);
    if (!a->fan_start || !a->fan_he || !a->fan_index || !a->n || !a->boundary) {
        srm_atlas_free(a);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory building the base-mesh fans");
    }
    uint32_t pos = 0;
    for (uint32_t b = 0; b < nv; b++) {
        a->fan_start[b] = pos;
        uint32_t count = walk_fan(a, b, pos);
        a->boundary[b] = srm_topo_is_boundary_vertex(topo, b) ? 1 : 0;
        a->n[b] = a->boundary[b] ? 2 * count : count;
        pos += count;
    }
    a->fan_start[nv] = pos;
    if (pos != nh) {
        srm_atlas_free(a);
        return srm_fail(err, SRM_ERR_INTERNAL, "base fans cover %u of %u corners", pos, nh);
    }
    return SRM_OK;
}

bool srm_atlas_uv_in_star(const srm_atlas *a, uint32_t b, const srm_uv *s, double tol, srm_uv *out)
{
    if (srm_face_corner(a->tri, s->face, b) < 3) {
        *out = *s;
        return true;
    }
    for (uint32_t i = a->fan_start[b]; i < a->fan_start[b + 1]; i++)
        if (srm_uv_in_face(a->tri, s, a->fan_he[i] / 3, tol, out)) return true;
    return false;
}

/* ---- R_b and its inverse ---- */

void srm_chart_map_corner(const srm_atlas *a, uint32_t f, unsigned k, const double bary[3],
                          double r[2])
{
    uint32_t h = 3 * f + k, b = a->tri[h];
    double gm = bary[(k + 1) % 3], gp = bary[(k + 2) % 3];
    if (a->n[b] == 6) { /* α = 1: R_b is the rotation of z by fan index · π/3 (no angle, no power) */
        static const double turn[6][2] = {{1.0, 0.0},      {0.5, SQRT3_2},   {-0.5, SQRT3_2},
                                          {-1.0, 0.0},     {-0.5, -SQRT3_2}, {0.5, -SQRT3_2}};
        const double *c = turn[a->fan_index[h] % 6], z[2] = {gm + 0.5 * gp, gp * SQRT3_2};
        r[0] = c[0] * z[0] - c[1] * z[1];
        r[1] = c[1] * z[0] + c[0] * z[1];
        return;
    }
    /* z = gm + gp e^{iπ/3}: |z|² = gm² + gm gp + gp², arg z = atan2(gp √3/2, gm + gp/2) */
    double z2 = gm * gm + gm * gp + gp * gp;
    double t = z2 > 0.0 ? atan2(gp * SQRT3_2, gm + 0.5 * gp) * (3.0 / PI) : 0.0;
    double n = (double)a->n[b];
    double phi = (2.0 * PI / n) * ((double)a->fan_index[h] + t);
    double rad = srm_pow_half(z2, srm_atlas_radial_exponent(a, b));
    r[0] = rad * cos(phi);
    r[1] = rad * sin(phi);
}

bool srm_chart_map(const srm_atlas *a, uint32_t b, const srm_uv *s, double r[2])
{
    srm_uv in;
    if (!srm_atlas_uv_in_star(a, b, s, SRM_UV_TOL, &in)) return false;
    srm_chart_map_corner(a, in.face, srm_face_corner(a->tri, in.face, b), in.bary, r);
    return true;
}

/* The angle of r in [0, 2π) for interior b; clamped into [0, π] for boundary b. */
static double chart_angle(const srm_atlas *a, uint32_t b, const double r[2], unsigned *flags)
{
    double phi = atan2(r[1], r[0]); /* (−π, π] */
    if (!a->boundary[b]) return phi < 0.0 ? phi + 2.0 * PI : phi;
    if (phi >= 0.0) return phi;
    *flags |= SRM_CHART_OUTSIDE_ANGLE;
    return phi < -0.5 * PI ? PI : 0.0;
}

unsigned srm_chart_unmap(const srm_atlas *a, uint32_t b, const double r[2], srm_uv *s)
{
    unsigned flags = 0;
    double theta = chart_angle(a, b, r, &flags);
    uint32_t faces = srm_atlas_fan_size(a, b);
    assert(faces > 0 && "R_b⁻¹ of an unused base vertex");
    double u = theta * (double)a->n[b] / (2.0 * PI); /* fan position m + t */
    uint32_t m = u > 0.0 ? (uint32_t)floor(u) : 0;
    if (m >= faces) m = faces - 1; /* θ rounded up to 2π (interior) or exactly π (boundary) */
    double t = u - (double)m;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
    double len2 = r[0] * r[0] + r[1] * r[1];
    double zabs = srm_pow_half(len2, 1.0 / srm_atlas_radial_exponent(a, b));
    /* z = gm + gp e^{iπ/3} with arg z = ψ = tπ/3; the sine rule in the triangle (0, gm, z)
     * gives both coordinates as non-negative products */
    double gp = zabs * sin(t * (PI / 3.0)) / SQRT3_2;
    double gm = zabs * sin((1.0 - t) * (PI / 3.0)) / SQRT3_2;
    uint32_t h = a->fan_he[a->fan_start[b] + m];
    unsigned k = h % 3;
    s->face = h / 3;
    s->bary[k] = 1.0 - gm - gp;
    s->bary[(k + 1) % 3] = gm;
    s->bary[(k + 2) % 3] = gp;
    if (s->bary[k] < -SRM_UV_TOL) flags |= SRM_CHART_OUTSIDE_RADIUS;
    return flags;
}

void srm_chart_to_domain(const srm_atlas *a, uint32_t b, const double r[2], double phi0,
                         double d[2])
{
    double phi = atan2(r[1], r[0]) - phi0;
    if (phi > PI) phi -= 2.0 * PI;
    if (phi <= -PI) phi += 2.0 * PI;
    double theta = phi / srm_atlas_alpha(a, b);
    double dist = srm_pow_half(r[0] * r[0] + r[1] * r[1], 1.0 / srm_atlas_radial_exponent(a, b));
    d[0] = dist * cos(theta);
    d[1] = dist * sin(theta);
}

/* ---- base metric and blending ---- */

double srm_corner_dist(unsigned k, const double bary[3])
{
    double gm = bary[(k + 1) % 3], gp = bary[(k + 2) % 3];
    double z2 = gm * gm + gm * gp + gp * gp;
    return z2 > 0.0 ? sqrt(z2) : 0.0;
}

double srm_atlas_dist(const srm_atlas *a, const srm_uv *s, uint32_t b)
{
    srm_uv in;
    if (!srm_atlas_uv_in_star(a, b, s, SRM_UV_TOL, &in)) return INFINITY;
    return srm_corner_dist(srm_face_corner(a->tri, in.face, b), in.bary);
}

double srm_beta(double r, double delta0, double delta1)
{
    if (r <= delta0) return 1.0;
    if (r > delta1) return 0.0;
    double t = (delta1 - r) / (delta1 - delta0);
    return t * t * (3.0 - 2.0 * t);
}

double srm_beta_deriv(double r, double delta0, double delta1)
{
    if (r < delta0 || r > delta1) return 0.0;
    double w = delta1 - delta0;
    return 6.0 * (r - delta0) * (r - delta1) / (w * w * w);
}

double srm_atlas_weight(const srm_atlas *a, const srm_uv *s, uint32_t b)
{
    double d = srm_atlas_dist(a, s, b);
    return isfinite(d) ? srm_beta(d, a->params.delta0, a->params.delta1) : 0.0;
}
