/* The stretch term of the edge regions, an extension beyond the paper (DESIGN §5.5): the
 * paper's J measures smoothness only, and a smooth map is close to conformal, which squeezes
 * protrusions (a cone of angle θ < 2π inside a base face gets a parametric area that vanishes
 * like |w|^{4π/θ − 2} at its tip). The resampling places equally many samples on equal domain
 * areas, so such tips are undersampled and the remesh cuts them off.
 *
 * The term S = Σ_f c_f / d_f over input faces f, with d_f the face's area in the domain (the
 * y plane of a diamond, where base faces are unit equilateral triangles) and
 *     c_f = γ · d̄ · A_f · a_f,   a_f = A_f · D / A   (A_f the face's surface area, A the total,
 *                                                       D the total domain area, d̄ = D / #faces),
 * is γ d̄ times the surface integral of the area stretch a_f / d_f: lowest when domain area is
 * shared out in proportion to surface area (a_f = d_f), infinite when a face degenerates. The
 * factor d̄ gives S the units of J (surface area times squared domain length), so one γ means
 * the same balance for any mesh size and resolution. */
#include "param.h"

#include <math.h>

static const double UNIT_TRIANGLE_AREA = 0.43301270189221932338; /* √3 / 4 */

static double face_area(const double *x, const uint32_t *c)
{
    const double *p0 = x + 3 * (size_t)c[0], *p1 = x + 3 * (size_t)c[1], *p2 = x + 3 * (size_t)c[2];
    double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double v[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

srm_status srm_stretch_weights(const srm_topo *mesh_topo, const double *positions,
                               uint32_t base_face_count, double gamma, double **weights,
                               srm_error *err)
{
    *weights = NULL;
    uint32_t nf = mesh_topo->face_count;
    if (gamma <= 0.0 || nf == 0) return SRM_OK;
    double *c = srm_alloc_array(nf, sizeof *c);
    if (!c) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the stretch weights");
    double total = 0.0;
    for (uint32_t f = 0; f < nf; f++) {
        c[f] = face_area(positions, mesh_topo->tri + 3 * (size_t)f);
        total += c[f];
    }
    double domain = base_face_count * UNIT_TRIANGLE_AREA, dbar = domain / nf;
    double to_domain = total > 0.0 ? domain / total : 0.0;
    for (uint32_t f = 0; f < nf; f++)
        c[f] = gamma * dbar * c[f] * c[f] * to_domain;
    *weights = c;
    return SRM_OK;
}

double srm_stretch_area2(const srm_stretch_face *f, const double *y, double c[3][2])
{
    for (int k = 0; k < 3; k++) {
        const double *src = f->var[k] == SRM_NONE ? f->y[k] : y + 2 * (size_t)f->var[k];
        c[k][0] = src[0];
        c[k][1] = src[1];
    }
    return (c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[2][0] - c[0][0]) * (c[1][1] - c[0][1]);
}

/* Cauchy–Schwarz: Σ c/d ≥ (Σ √c)² / Σ d, and Σ d barely moves (the faces tile the stars of
 * the free vertices, whose outline is fixed). Subtracting this floor keeps the region's
 * objective near F, so L-BFGS's relative stopping test measures progress, not the term's
 * constant part. */
double srm_stretch_floor(const srm_stretch_face *faces, uint32_t count, const double *y)
{
    double root = 0.0, area = 0.0, c[3][2];
    for (uint32_t i = 0; i < count; i++) {
        root += sqrt(faces[i].c);
        area += 0.5 * srm_stretch_area2(&faces[i], y, c);
    }
    return area > 0.0 ? root * root / area : 0.0;
}

double srm_stretch_energy(const srm_stretch_face *faces, uint32_t count, double floor,
                          const double *y, double *grad)
{
    double f = -floor;
    for (uint32_t i = 0; i < count; i++) {
        const srm_stretch_face *sf = &faces[i];
        double c[3][2];
        double a2 = srm_stretch_area2(sf, y, c);
        if (!(a2 > 0.0)) return INFINITY;
        f += 2.0 * sf->c / a2;
        if (!grad) continue;
        /* ∂a2/∂(corner k) = the opposite edge c[k+1] → c[k+2] turned by −90° */
        double s = -2.0 * sf->c / (a2 * a2);
        for (int k = 0; k < 3; k++) {
            if (sf->var[k] == SRM_NONE) continue;
            const double *p1 = c[(k + 1) % 3], *p2 = c[(k + 2) % 3];
            grad[2 * (size_t)sf->var[k]] += s * (p1[1] - p2[1]);
            grad[2 * (size_t)sf->var[k] + 1] += s * (p2[0] - p1[0]);
        }
    }
    return f;
}
