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

static const double PI = 3.14159265358979323846;

/* Point ρ of the plane of R_b in the domain with reference angle 0, u = R e^{iθ}
 * (srm_chart_to_domain), its Jacobian J (row-major) and arg ρ; false at b, where the map is
 * singular. With e_r, e_φ the polar frame of ρ and e_θ, e_θ⊥ that of u, the derivative is
 * q R/|ρ| e_θ e_rᵀ + (R/|ρ|)/α e_θ⊥ e_φᵀ (q = 1/p). A face of reference angle φ0 turns this by
 * −φ0/α, and by a further ±2π/α for a point across the fan's seam from it (face_turn: the wrap
 * of srm_chart_to_domain). */
static bool polar(const srm_vertex_stretch *vs, const double rho[2], double u[2], double J[4],
                  double *phi)
{
    double r2 = rho[0] * rho[0] + rho[1] * rho[1];
    if (!(r2 > 0.0)) return false;
    *phi = atan2(rho[1], rho[0]);
    if (*phi <= -PI) *phi += 2.0 * PI; /* (−π, π], as srm_chart_to_domain wraps it (ρ_y = −0) */
    srm_chart_to_domain(vs->atlas, vs->b, rho, 0.0, u);
    double r = sqrt(r2), R = sqrt(u[0] * u[0] + u[1] * u[1]);
    double ct = u[0] / R, st = u[1] / R, cp = rho[0] / r, sp = rho[1] / r;
    double radial = vs->q * R / r, angular = R / r * vs->inv_alpha;
    J[0] = radial * ct * cp + angular * st * sp;
    J[1] = radial * ct * sp - angular * st * cp;
    J[2] = radial * st * cp - angular * ct * sp;
    J[3] = radial * st * sp + angular * ct * cp;
    return true;
}

/* The turn of face i for a point at angle phi: e^{−iφ0/α}, times e^{∓2πi/α} across the seam. */
static void face_turn(const srm_vertex_stretch *vs, uint32_t i, double phi, double turn[2])
{
    const double *t = vs->turn + 2 * (size_t)i, d = phi - vs->phi0[i];
    turn[0] = t[0], turn[1] = t[1];
    if (d > PI || d <= -PI) {
        const double s = d > PI ? -vs->seam[1] : vs->seam[1], c = vs->seam[0];
        turn[0] = t[0] * c - t[1] * s;
        turn[1] = t[0] * s + t[1] * c;
    }
}

static void rotate(const double t[2], const double x[2], double out[2])
{
    out[0] = t[0] * x[0] - t[1] * x[1];
    out[1] = t[1] * x[0] + t[0] * x[1];
}

void srm_vertex_stretch_free(srm_vertex_stretch *vs)
{
    srm_free(vs->face);
    srm_free(vs->phi0);
    srm_free(vs->turn);
    srm_free(vs->cache);
    memset(vs, 0, sizeof *vs);
}

/* Adds input face f, whose corners are members with unknowns var[k] (SRM_NONE when fixed),
 * unless it holds b or is already turned over in the domain (the step check owns those). */
static void add_face(srm_vertex_stretch *vs, const srm_opt_problem *p, uint32_t f,
                     const uint32_t var[3], double *root, double *area)
{
    const uint32_t *c = p->mesh_topo->tri + 3 * (size_t)f;
    double rho[3][2], d[3][2];
    for (int k = 0; k < 3; k++)
        if (!srm_chart_map(p->atlas, vs->b, &p->uv[c[k]], rho[k])) return;
    if (srm_holds_origin((const double(*)[2])rho)) return;
    double phi0 = atan2(rho[0][1], rho[0][0]);
    vs->phi0[vs->count] = phi0;
    vs->turn[2 * (size_t)vs->count] = cos(-phi0 * vs->inv_alpha);
    vs->turn[2 * (size_t)vs->count + 1] = sin(-phi0 * vs->inv_alpha);
    srm_stretch_face *sf = &vs->face[vs->count];
    for (int k = 0; k < 3; k++) {
        if (!(rho[k][0] * rho[k][0] + rho[k][1] * rho[k][1] > 0.0)) return; /* at b */
        srm_chart_to_domain(p->atlas, vs->b, rho[k], phi0, d[k]);
        sf->var[k] = var[k];
        sf->y[k][0] = d[k][0];
        sf->y[k][1] = d[k][1];
    }
    double d2 =
        (d[1][0] - d[0][0]) * (d[2][1] - d[0][1]) - (d[2][0] - d[0][0]) * (d[1][1] - d[0][1]);
    if (!(d2 > 0.0)) return;
    srm_stretch_face_set(sf, p->stretch_c[f], p->stretch_x, c);
    vs->count++;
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
    vs->turn = srm_alloc_array(cap ? cap : 1, 2 * sizeof *vs->turn);
    vs->cache = srm_alloc_array(n ? n : 1, 7 * sizeof *vs->cache);
    if (!vs->face || !vs->phi0 || !vs->turn || !vs->cache) return false;
    vs->var_count = n;
    vs->seam[0] = cos(2.0 * PI * vs->inv_alpha);
    vs->seam[1] = sin(2.0 * PI * vs->inv_alpha);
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

double srm_vertex_stretch_energy(srm_vertex_stretch *vs, const double *x, double *grad)
{
    for (uint32_t v = 0; v < vs->var_count; v++) { /* u, J, arg ρ of every unknown, once */
        double *c = vs->cache + 7 * (size_t)v;
        if (!polar(vs, x + 2 * (size_t)v, c, c + 2, c + 6)) c[6] = NAN; /* at b: in no face */
    }
    double f = -vs->floor;
    for (uint32_t i = 0; i < vs->count; i++) {
        const srm_stretch_face *sf = &vs->face[i];
        double c[3][2], g[3][2], turn[3][2] = {{1, 0}, {1, 0}, {1, 0}};
        for (int k = 0; k < 3; k++) {
            if (sf->var[k] == SRM_NONE) {
                c[k][0] = sf->y[k][0];
                c[k][1] = sf->y[k][1];
                continue;
            }
            const double *cv = vs->cache + 7 * (size_t)sf->var[k];
            if (isnan(cv[6])) return INFINITY; /* a face reaching b */
            face_turn(vs, i, cv[6], turn[k]);
            rotate(turn[k], cv, c[k]);
        }
        double e = srm_stretch_face_energy(sf, c, grad ? g : NULL);
        if (!isfinite(e)) return INFINITY;
        f += e;
        if (!grad) continue;
        for (int k = 0; k < 3; k++) {
            if (sf->var[k] == SRM_NONE) continue;
            const double *J = vs->cache + 7 * (size_t)sf->var[k] + 2;
            double gb[2]; /* the turn's transpose, then the base Jacobian's */
            gb[0] = turn[k][0] * g[k][0] + turn[k][1] * g[k][1];
            gb[1] = -turn[k][1] * g[k][0] + turn[k][0] * g[k][1];
            double *gv = grad + 2 * (size_t)sf->var[k];
            gv[0] += J[0] * gb[0] + J[2] * gb[1];
            gv[1] += J[1] * gb[0] + J[3] * gb[1];
        }
    }
    return f;
}
