/* The stretch term of the edge regions, an extension beyond the paper (DESIGN §5.5): the
 * paper's J measures smoothness only, and a smooth map is close to conformal, which squeezes
 * protrusions (a cone of angle θ < 2π inside a base face gets a parametric area that vanishes
 * like |w|^{4π/θ − 2} at its tip). The resampling places equally many samples on equal domain
 * areas, so such tips are undersampled and the remesh cuts them off.
 *
 * The term is the L2 stretch of Sander et al. (2001) of the map from the domain onto the
 * surface, integrated over the surface: S = γ d̄ Σ_f A_f (Γ_f² + γ_f²) / 2, where Γ_f, γ_f are
 * the singular values (not to be confused with the weight γ) of the face's affine map from its domain triangle (the y plane of a
 * diamond, base faces unit equilateral triangles) onto its surface triangle, with the surface
 * scaled by √(D / A) (A the total surface area, D the total domain area) so that 1 means a
 * fair share of domain area, and d̄ = D / #faces, which gives S the units of J (surface area
 * times squared domain length): one γ means the same balance at any size and resolution.
 * (Γ² + γ²) / 2 ≥ Γγ = a_f / d_f (a_f = A_f D / A, d_f the domain area), with equality for a
 * conformal face, so S penalizes both the squeeze of a protrusion (area) and the shear an
 * area term alone would trade it for; it is infinite when a face degenerates.
 *
 * Per face, with corners p_k = (s_k, t_k) in the domain and q_k on the surface, d2 = 2 d_f,
 * α_k = t_{k+1} − t_{k+2} and β_k = s_{k+2} − s_{k+1} (the gradient of d2 at p_k):
 *     (Γ² + γ²) d2² = αᵀ G α + βᵀ G β,   G_ij = q_i · q_j,
 * so the term is N / d2² with N = αᵀ G' α + βᵀ G' β and G' = γ d̄ A_f (D / A) / 2 · G. */
#include "param.h"

#include "core/validate.h"

#include <math.h>

static const double UNIT_TRIANGLE_AREA = 0.43301270189221932338; /* √3 / 4 */

static double face_area(const double *x, const uint32_t *c)
{
    double n[3];
    srm_face_normal(x, c, n);
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

srm_status srm_stretch_weights(const srm_topo *mesh_topo, const double *positions,
                               uint32_t base_face_count, double gamma, double max_density,
                               double **weights, srm_error *err)
{
    *weights = NULL;
    uint32_t nf = mesh_topo->face_count;
    if (!(gamma > 0.0) || nf == 0) return SRM_OK; /* srm_param_optimize refuses NaN */
    double *c = srm_alloc_array(nf, sizeof *c);
    if (!c) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the stretch weights");
    for (uint32_t f = 0; f < nf; f++)
        c[f] = face_area(positions, mesh_topo->tri + 3 * (size_t)f);
    double *w = srm_alloc_array(nf, sizeof *w);
    if (!w) {
        srm_free(c);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the stretch weights");
    }
    srm_status st = srm_density_weights(mesh_topo, positions, c, max_density, w, err);
    if (st != SRM_OK) {
        srm_free(c);
        srm_free(w);
        return st;
    }
    /* the surface the term sees has the areas w_f A_f (density.c): its total makes the fair
     * share */
    double total = 0.0;
    for (uint32_t f = 0; f < nf; f++)
        total += w[f] * c[f];
    double domain = base_face_count * UNIT_TRIANGLE_AREA, dbar = domain / nf;
    double to_domain = total > 0.0 ? domain / total : 0.0;
    for (uint32_t f = 0; f < nf; f++) {
        double a = w[f] * c[f];
        c[f] = gamma * dbar * a * a * to_domain;
    }
    srm_free(w);
    *weights = c;
    return SRM_OK;
}

void srm_stretch_face_set(srm_stretch_face *sf, double c, const double *positions,
                          const uint32_t corners[3])
{
    sf->c = c;
    double q[3][3];
    for (int k = 1; k < 3; k++) /* relative to corner 0: N only sees differences (Σα = Σβ = 0) */
        for (int i = 0; i < 3; i++)
            q[k][i] = positions[3 * (size_t)corners[k] + i] - positions[3 * (size_t)corners[0] + i];
    double area = face_area(positions, corners);
    double s = area > 0.0 ? c / (2.0 * area) : 0.0; /* c / (2 A_f) = γ d̄ A_f (D / A) / 2 */
    sf->gram[0] = s * (q[1][0] * q[1][0] + q[1][1] * q[1][1] + q[1][2] * q[1][2]);
    sf->gram[1] = s * (q[1][0] * q[2][0] + q[1][1] * q[2][1] + q[1][2] * q[2][2]);
    sf->gram[2] = s * (q[2][0] * q[2][0] + q[2][1] * q[2][1] + q[2][2] * q[2][2]);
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

/* AM–GM and Cauchy–Schwarz: Σ N/d2² ≥ Σ c/d ≥ (Σ √c)² / Σ d. Σ d is constant while the faces
 * tile the stars of the free vertices (whose outline is fixed); it drifts only where a face
 * already turned over at y0 was left out, and then S − floor may dip slightly below 0.
 * Subtracting this floor keeps the region's objective near F, so L-BFGS's relative stopping
 * test measures progress, not the term's constant part. */
double srm_stretch_floor(const srm_stretch_face *faces, uint32_t count, const double *y)
{
    double root = 0.0, area = 0.0, c[3][2];
    for (uint32_t i = 0; i < count; i++) {
        root += sqrt(faces[i].c);
        area += 0.5 * srm_stretch_area2(&faces[i], y, c);
    }
    return area > 0.0 ? root * root / area : 0.0;
}

double srm_stretch_face_energy(const srm_stretch_face *sf, double c[3][2], double g[3][2])
{
    double d2 =
        (c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[2][0] - c[0][0]) * (c[1][1] - c[0][1]);
    if (!(d2 > 0.0)) return INFINITY;
    double al[3], be[3], ga[3], gb[3], n = 0.0;
    for (int i = 0; i < 3; i++) {
        al[i] = c[(i + 1) % 3][1] - c[(i + 2) % 3][1];
        be[i] = c[(i + 2) % 3][0] - c[(i + 1) % 3][0];
    }
    /* ga = ∂N/∂α = 2 G' α, gb = ∂N/∂β; row and column 0 of G' are zero */
    const double g11 = sf->gram[0], g12 = sf->gram[1], g22 = sf->gram[2];
    ga[0] = gb[0] = 0.0;
    ga[1] = 2.0 * g11 * al[1] + 2.0 * g12 * al[2];
    gb[1] = 2.0 * g11 * be[1] + 2.0 * g12 * be[2];
    ga[2] = 2.0 * g12 * al[1] + 2.0 * g22 * al[2];
    gb[2] = 2.0 * g12 * be[1] + 2.0 * g22 * be[2];
    for (int i = 1; i < 3; i++) n += 0.5 * (al[i] * ga[i] + be[i] * gb[i]);
    double inv = 1.0 / (d2 * d2), e = n * inv;
    if (g)
        for (int k = 0; k < 3; k++) {
            /* s_k enters β_{k+1} (+) and β_{k+2} (−), t_k enters α_{k+1} (−) and α_{k+2} (+);
             * ∂d2/∂p_k = (α_k, β_k) */
            double dn_s = gb[(k + 1) % 3] - gb[(k + 2) % 3], dn_t = ga[(k + 2) % 3] - ga[(k + 1) % 3];
            g[k][0] = inv * dn_s - 2.0 * e / d2 * al[k];
            g[k][1] = inv * dn_t - 2.0 * e / d2 * be[k];
        }
    return e;
}

double srm_stretch_energy(const srm_stretch_face *faces, uint32_t count, double floor,
                          const double *y, double *grad)
{
    double f = -floor;
    for (uint32_t i = 0; i < count; i++) {
        const srm_stretch_face *sf = &faces[i];
        double c[3][2], g[3][2];
        srm_stretch_area2(sf, y, c);
        double e = srm_stretch_face_energy(sf, c, grad ? g : NULL);
        if (!isfinite(e)) return INFINITY;
        f += e;
        if (grad)
            for (int k = 0; k < 3; k++)
                if (sf->var[k] != SRM_NONE) {
                    grad[2 * (size_t)sf->var[k]] += g[k][0];
                    grad[2 * (size_t)sf->var[k] + 1] += g[k][1];
                }
    }
    return f;
}
