/* Curvature-adaptive sampling density, beyond the paper (DESIGN §2, §5.5): the resampling places
 * equally many samples on equal domain areas, and the stretch term (stretch.c) hands every
 * face a fair share of domain area, so the samples spread uniformly over the surface. But the
 * error of a flat triangle of size h over a surface of curvature κ is about κ h² / 8: uniform
 * sampling leaves the largest errors where the surface bends most (a fold, a crease, a
 * crumpled patch), while flat parts are sampled finer than they need. Equal error asks for a
 * density proportional to κ.
 *
 * The weight w_f of a face scales the surface metric by √w_f (its area by w_f), and two stages
 * see that metric:
 *  - chartification (chart/tiling.c, srm_density_vertex_weights): the Voronoi tiles grow in it
 *    and Lloyd centres them by weighted area, so tiles of equal weighted area are w times
 *    smaller where the surface bends, and each base triangle gets the same 4^L samples;
 *  - the stretch term (param/stretch.c): at its balance a face's domain area goes like w_f A_f
 *    (with c_f ∝ (w A)²: Σ c_f / d_f at fixed Σ d_f is least at d_f ∝ √c_f), which spreads
 *    the samples the same way within the regions the optimizer moves.
 * The second alone cannot do it: the smoothness energy keeps the samples of one base triangle
 * nearly evenly spaced, so a strongly curved part inside a large tile stays undersampled.
 *
 * The curvature of a face is the mean-curvature measure of its edges, κ_f = Σ_e θ_e |e| /
 * (4 A_f) (θ_e the angle between the normals across e, each edge shared by two faces), averaged
 * once with the faces across its edges (area-weighted) so that the density does not follow
 * the triangulation's noise face by face. Faces at most as curved as the quantile
 * SRM_DENSITY_QUANTILE of the surface area (or as the sphere of the same area, where that
 * quantile is flat) keep w = 1; above it w = κ_f / κ_q, at most
 * max_ratio: a bound on how much denser a strongly curved part may get, and thus on how much
 * it may thin out the rest. */
#include "topo.h"
#include "validate.h"

#include <math.h>
#include <stdlib.h>

/* the share of the surface area (the least curved) that keeps the plain density. Measured at
 * level 5 with the tiles following the density, mean RMS over three random seeds on the nine
 * models of bench/table1: 0.9 → 0.75 lowered it on seven (fandisk −26 %, face −16 %, horse
 * −8 %) and raised it on camelhead (+8 %) and eight (+4 %); 0.5 added folds on camelhead */
static const double SRM_DENSITY_QUANTILE = 0.75;
static const double PI = 3.14159265358979323846;

static double vec_length(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* the angle between faces f and g from their (unnormalized) normals: 0 for coplanar faces, π
 * for a fold onto itself, 0 when one is degenerate */
static double normal_angle(const double *normal, uint32_t f, uint32_t g)
{
    const double *n = normal + 3 * (size_t)f, *m = normal + 3 * (size_t)g;
    double ln = vec_length(n), lm = vec_length(m);
    if (!(ln > 0.0) || !(lm > 0.0)) return 0.0;
    double c = (n[0] * m[0] + n[1] * m[1] + n[2] * m[2]) / (ln * lm);
    return acos(c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c);
}

static double face_curvature(const srm_topo *t, const double *x, const double *normal,
                             const double *area, uint32_t f)
{
    if (!(area[f] > 0.0)) return 0.0;
    double sum = 0.0;
    for (int e = 0; e < 3; e++) {
        uint32_t h = 3 * f + (uint32_t)e, o = t->twin[h];
        if (o == SRM_NONE) continue; /* a boundary edge does not bend */
        const double *a = x + 3 * (size_t)t->tri[h], *b = x + 3 * (size_t)t->tri[srm_he_next(h)];
        sum += normal_angle(normal, f, srm_he_face(o)) * srm_distance3(a, b);
    }
    return sum / (4.0 * area[f]);
}

/* κ averaged with the faces across the edges, weighted by area */
static void smooth_once(const srm_topo *t, const double *area, const double *k, double *out)
{
    for (uint32_t f = 0; f < t->face_count; f++) {
        double sum = k[f] * area[f], total = area[f];
        for (int e = 0; e < 3; e++) {
            uint32_t o = t->twin[3 * f + (uint32_t)e];
            if (o == SRM_NONE) continue;
            sum += k[srm_he_face(o)] * area[srm_he_face(o)];
            total += area[srm_he_face(o)];
        }
        out[f] = total > 0.0 ? sum / total : k[f];
    }
}

typedef struct curvature_area {
    double k, area;
} curvature_area;

static int by_curvature(const void *a, const void *b)
{
    double x = ((const curvature_area *)a)->k, y = ((const curvature_area *)b)->k;
    return x < y ? -1 : x > y;
}

/* the curvature below which the SRM_DENSITY_QUANTILE share of the area lies */
static double quantile_curvature(curvature_area *pairs, uint32_t n)
{
    qsort(pairs, n, sizeof *pairs, by_curvature);
    double total = 0.0, acc = 0.0;
    for (uint32_t i = 0; i < n; i++)
        total += pairs[i].area;
    for (uint32_t i = 0; i < n; i++) {
        acc += pairs[i].area;
        if (acc >= SRM_DENSITY_QUANTILE * total) return pairs[i].k;
    }
    return n > 0 ? pairs[n - 1].k : 0.0;
}

srm_status srm_density_weights(const srm_topo *mesh_topo, const double *positions,
                               const double *face_area, double max_ratio, double *w, srm_error *err)
{
    uint32_t nf = mesh_topo->face_count;
    for (uint32_t f = 0; f < nf; f++)
        w[f] = 1.0;
    if (!(max_ratio > 1.0) || nf == 0) return SRM_OK;
    double *k = srm_alloc_array(nf, sizeof *k), *normal = srm_alloc_array(nf, 3 * sizeof *normal);
    curvature_area *pairs = srm_alloc_array(nf, sizeof *pairs);
    if (!k || !normal || !pairs) {
        srm_free(k);
        srm_free(normal);
        srm_free(pairs);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the sampling density");
    }
    for (uint32_t f = 0; f < nf; f++) /* once each: every face is seen from its three edges */
        srm_face_normal(positions, mesh_topo->tri + 3 * (size_t)f, normal + 3 * (size_t)f);
    for (uint32_t f = 0; f < nf; f++)
        k[f] = face_curvature(mesh_topo, positions, normal, face_area, f);
    srm_free(normal);
    smooth_once(mesh_topo, face_area, k, w);
    for (uint32_t f = 0; f < nf; f++)
        pairs[f] = (curvature_area){w[f], face_area[f]};
    double kq = quantile_curvature(pairs, nf), total = 0.0;
    for (uint32_t f = 0; f < nf; f++)
        total += face_area[f];
    /* a mostly flat surface (a CAD part) has κ_q = 0, or the rounding noise of its flat faces'
     * normals: then the reference is the curvature of the sphere of the same area, the least
     * any closed surface bends on average */
    double sphere = total > 0.0 ? 1.0 / sqrt(total / (4.0 * PI)) : 0.0;
    if (kq < sphere) kq = sphere;
    for (uint32_t f = 0; f < nf; f++) {
        double r = kq > 0.0 ? w[f] / kq : 1.0;
        w[f] = r < 1.0 ? 1.0 : r > max_ratio ? max_ratio : r;
    }
    srm_free(k);
    srm_free(pairs);
    return SRM_OK;
}

srm_status srm_density_vertex_weights(const srm_topo *mesh_topo, const double *positions,
                                      double max_ratio, double *vw, srm_error *err)
{
    const uint32_t nf = mesh_topo->face_count, nv = mesh_topo->vertex_count;
    double *area = srm_alloc_array((size_t)nf + 1, sizeof *area), *w = srm_alloc_array((size_t)nf + 1, sizeof *w);
    double *sum = srm_calloc((size_t)nv + 1, sizeof *sum);
    if (!area || !w || !sum) {
        srm_free(area);
        srm_free(w);
        srm_free(sum);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for the sampling density");
    }
    for (uint32_t f = 0; f < nf; f++) {
        double n[3];
        srm_face_normal(positions, mesh_topo->tri + 3 * (size_t)f, n);
        area[f] = 0.5 * vec_length(n);
    }
    srm_status st = srm_density_weights(mesh_topo, positions, area, max_ratio, w, err);
    for (uint32_t v = 0; v < nv; v++) vw[v] = 0.0;
    for (uint32_t f = 0; st == SRM_OK && f < nf; f++)
        for (int k = 0; k < 3; k++) {
            uint32_t v = mesh_topo->tri[3 * (size_t)f + (uint32_t)k];
            vw[v] += w[f] * area[f];
            sum[v] += area[f];
        }
    for (uint32_t v = 0; st == SRM_OK && v < nv; v++) vw[v] = sum[v] > 0.0 ? vw[v] / sum[v] : 1.0;
    srm_free(area);
    srm_free(w);
    srm_free(sum);
    return st;
}
