/* Resampling by blending chart inverses (paper §3.4, DESIGN.md §5.6).
 *
 * For every base vertex b the chart image ρ_b(v) = R_b(u(v)) of the input vertices in
 * u⁻¹(Ω_b) is triangulated by D_b (input triangles with all three vertices in the chart) and
 * indexed by a 2D BVH. A sample s of base face (b1, b2, b3) is mapped into the chart of every
 * corner with w_{b_k}(s) > 0, located in D_{b_k}, and the original 3D positions interpolated
 * there are blended with the weights w_{b_k}(s) over the charts that contain R_{b_k}(s).
 * Beyond the paper, each chart also has a rim: the input triangles with one corner inside Ω_b
 * and the others on its edge or across it (R_b extended by reflection across the edge opposite
 * b, resample.c). A large input triangle that reaches out of the star leaves a hole in D_b
 * where w_b is still positive; the rim, searched only where D_b misses, fills it, so the blend
 * does not jump there.
 * A sample no chart of positive weight covers is taken from a corner chart of weight 0 that
 * covers it; one that no corner chart covers at all is counted (uncovered) and falls back to the
 * nearest triangle of its heaviest chart. Samples on base edges and vertices are single output vertices (srm_refinement), so
 * the output is watertight. */
#ifndef SRM_RESAMPLE_H
#define SRM_RESAMPLE_H

#include "core/bvh.h"
#include "param/param.h"
#include "sample/refine.h"

/* One chart b: its input vertices, their images ρ_b and the located triangles D_b. */
typedef struct srm_chart_image {
    uint32_t vertex_count; /* |u⁻¹(Ω_b)| */
    uint32_t *vertex;      /* input vertex of each local vertex */
    double *rho;           /* 2 per local vertex */
    uint32_t face_count;   /* local triangles: D_b, then the rim */
    uint32_t core_count;   /* |D_b|: triangles with three corners inside Ω_b */
    uint32_t *face;        /* input face of each local triangle */
    uint32_t *tri;         /* 3 per local triangle: local vertex indices */
    srm_bvh2 bvh;          /* over D_b */
    srm_bvh2 rim;          /* over the rim: a corner on Ω_b's edge or in the extension */
    uint32_t capacity, rim_slot; /* build scratch */
} srm_chart_image;

typedef struct srm_chart_images {
    uint32_t chart_count; /* base vertices */
    srm_chart_image *chart;
} srm_chart_images;

/* Builds every chart image from the parameterization uv (one srm_uv per input vertex; face
 * SRM_NONE for vertices no face uses). */
srm_status srm_chart_images_build(srm_chart_images *ci, const srm_topo *mesh_topo,
                                  const srm_atlas *atlas, const srm_uv *uv, srm_error *err);
void srm_chart_images_free(srm_chart_images *ci);

typedef struct srm_resample_stats {
    uint32_t samples;           /* output vertices computed */
    uint32_t uncovered_samples; /* no chart with positive weight contained the sample */
    uint32_t partial_samples;   /* some, not all, charts with positive weight contained it (or
                                   only a corner chart of weight 0 did) */
} srm_resample_stats;

/* Computes the output positions (3 per vertex of ref) from the original input positions;
 * source (nullable, one per vertex of ref) receives the input face each sample was taken from
 * in its heaviest chart (SRM_NONE for a sample of an empty chart). */
srm_status srm_resample(const srm_chart_images *ci, const srm_atlas *atlas,
                        const double *positions, const uint32_t *input_triangles,
                        const srm_refinement *ref, double *out, uint32_t *source,
                        srm_resample_stats *stats, srm_error *err);

#endif
