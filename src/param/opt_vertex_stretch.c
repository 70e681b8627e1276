/* The stretch term in a vertex region (beyond the paper, DESIGN §5.5). The edge regions add
 * stretch.c's term to their objective; without it the vertex regions' mean-value solve, which
 * is close to conformal, undid part of their work: on 3holes it thinned an input face's image
 * in R_b from 0.011 of its longest edge squared to 0.005, where the resampling then put output
 * triangles 4.5 times the mean size.
 *
 * The unknowns live in the plane of R_b, but the term measures each face in the domain, whose
 * base faces are unit equilateral triangles, as the edge regions' diamond plane does. A face
 * not holding b is laid out there isometrically (srm_chart_to_domain) by measuring its corners'
 * angles from a reference angle φ0 of its own, which also unwraps the fan's seam. A linear
 * stand-in (R_b's derivative at the face's centroid) was tried: it fails on coarse inputs,
 * whose faces span a good part of a fan (a 4-sided tube torus: max distance 0.36 % → 1.35 %). */
#include "param.h"

#include <math.h>
#include <string.h>

/* The domain position of ρ for a face of reference angle phi0 (srm_chart_to_domain) and its
 * Jacobian J (row-major); false at b, where the map is singular. With e_r, e_φ the polar frame
 * of ρ and e_θ, e_θ⊥ that of the domain point at distance R = |ρ|^q (q = 1/p), the derivative
 * is q R/|ρ| e_θ e_rᵀ + (R/|ρ|)/α e_θ⊥ e_φᵀ. */
static bool to_domain(const srm_vertex_stretch *vs, const double rho[2], double phi0, double d[2],
                      double J[4])
{
    double r2 = rho[0] * rho[0] + rho[1] * rho[1];
    if (!(r2 > 0.0)) return false;
    srm_chart_to_domain(vs->atlas, vs->b, rho, phi0, d);
    double r = sqrt(r2), R = sqrt(d[0] * d[0] + d[1] * d[1]);
    double ct = d[0] / R, st = d[1] / R, cp = rho[0] / r, sp = rho[1] / r;
    double radial = vs->q * R / r, angular = R / r * vs->inv_alpha;
    J[0] = radial * ct * cp + angular * st * sp;
    J[1] = radial * ct * sp - angular * st * cp;
    J[2] = radial * st * cp - angular * ct * sp;
    J[3] = radial * st * sp + angular * ct * cp;
    return true;
}

void srm_vertex_stretch_free(srm_vertex_stretch *vs)
{
    srm_free(vs->face);
    srm_free(vs->phi0);
    memset(vs, 0, sizeof *vs);
}

/* Whether the plane triangle (ρ_0, ρ_1, ρ_2) holds the origin, b, in its closure. */
static bool holds_origin(double rho[3][2])
{
    int pos = 0, neg = 0;
    for (int k = 0; k < 3; k++) {
        const double *a = rho[k], *b = rho[(k + 1) % 3];
        double c = a[0] * b[1] - a[1] * b[0];
        pos += c >= 0.0;
        neg += c <= 0.0;
    }
    return pos == 3 || neg == 3;
}

/* Adds input face f, whose corners are members with unknowns var[k] (SRM_NONE when fixed),
 * unless it holds b or is already turned over in the domain (the step check owns those). */
static void add_face(srm_vertex_stretch *vs, const srm_opt_problem *p, uint32_t f,
                     const uint32_t var[3], double *root, double *area)
{
    const uint32_t *c = p->mesh_topo->tri + 3 * (size_t)f;
    double rho[3][2], d[3][2], J[4];
    for (int k = 0; k < 3; k++)
        if (!srm_chart_map(p->atlas, vs->b, &p->uv[c[k]], rho[k])) return;
    if (holds_origin(rho)) return;
    double phi0 = atan2(rho[0][1], rho[0][0]);
    srm_stretch_face *sf = &vs->face[vs->count];
    for (int k = 0; k < 3; k++) {
        if (!to_domain(vs, rho[k], phi0, d[k], J)) return;
        sf->var[k] = var[k];
        sf->y[k][0] = d[k][0];
        sf->y[k][1] = d[k][1];
    }
    double d2 =
        (d[1][0] - d[0][0]) * (d[2][1] - d[0][1]) - (d[2][0] - d[0][0]) * (d[1][1] - d[0][1]);
    if (!(d2 > 0.0)) return;
    srm_stretch_face_set(sf, p->stretch_c[f], p->stretch_x, c);
    vs->phi0[vs->count++] = phi0;
    *root += sqrt(sf->c);
    *area += 0.5 * d2;
}

bool srm_vertex_stretch_build(srm_vertex_stretch *vs, const srm_opt_problem *p, uint32_t b,
                              const uint32_t *local, const uint32_t *var_of_member,
                              const uint32_t *free_vertex, uint32_t n)
{
    const srm_topo *mt = p->mesh_topo;
    memset(vs, 0, sizeof *vs);
    vs->atlas = p->atlas;
    vs->b = b;
    double alpha = srm_atlas_alpha(p->atlas, b);
    vs->inv_alpha = 1.0 / alpha;
    vs->q = 1.0 / srm_atlas_radial_exponent(p->atlas, b);
    size_t cap = 0;
    for (uint32_t i = 0; i < n; i++)
        cap += srm_topo_face_degree(mt, free_vertex[i]);
    vs->face = srm_alloc_array(cap ? cap : 1, sizeof *vs->face);
    vs->phi0 = srm_alloc_array(cap ? cap : 1, sizeof *vs->phi0);
    if (!vs->face || !vs->phi0) return false;
    double root = 0.0, area = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t h0 = mt->out[free_vertex[i]];
        for (uint32_t h = h0; h != SRM_NONE;) {
            const uint32_t *c = mt->tri + 3 * (size_t)(h / 3);
            uint32_t var[3];
            bool mine = true; /* once per face: at its free corner of the smallest unknown */
            for (int k = 0; k < 3 && mine; k++) {
                uint32_t l = local[c[k]];
                var[k] = l == SRM_NONE ? SRM_NONE : var_of_member[l];
                mine = l != SRM_NONE && !(var[k] != SRM_NONE && var[k] < i);
            }
            if (mine) add_face(vs, p, h / 3, var, &root, &area);
            h = srm_topo_ccw(mt, h);
            if (h == h0) break;
        }
    }
    vs->floor = area > 0.0 ? root * root / area : 0.0; /* as srm_stretch_floor */
    return true;
}

double srm_vertex_stretch_energy(const srm_vertex_stretch *vs, const double *x, double *grad)
{
    double f = -vs->floor;
    for (uint32_t i = 0; i < vs->count; i++) {
        const srm_stretch_face *sf = &vs->face[i];
        double c[3][2], g[3][2], J[3][4];
        for (int k = 0; k < 3; k++) {
            if (sf->var[k] == SRM_NONE) {
                c[k][0] = sf->y[k][0];
                c[k][1] = sf->y[k][1];
            } else if (!to_domain(vs, x + 2 * (size_t)sf->var[k], vs->phi0[i], c[k], J[k])) {
                return INFINITY;
            }
        }
        double e = srm_stretch_face_energy(sf, c, grad ? g : NULL);
        if (!isfinite(e)) return INFINITY;
        f += e;
        if (!grad) continue;
        for (int k = 0; k < 3; k++) {
            if (sf->var[k] == SRM_NONE) continue;
            double *gv = grad + 2 * (size_t)sf->var[k]; /* Jᵀ g */
            gv[0] += J[k][0] * g[k][0] + J[k][2] * g[k][1];
            gv[1] += J[k][1] * g[k][0] + J[k][3] * g[k][1];
        }
    }
    return f;
}
