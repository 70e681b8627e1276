/* Flipped output triangles (DESIGN.md §7): an output face whose normal points against the
 * input surface it approximates. The surface there is seen at the points of the input closest
 * to the face's three vertices (3D BVH; for a remesh, whose vertices lie on the input, the
 * input faces they lie on): the face is flipped when the cosines between its normal and those
 * three faces' normals sum below 0. (The face closest to the centroid instead would often lie
 * on the far side of a thin feature, an ear or a fin, narrower than the output face.) */
#include "srmesh.h"

#include <math.h>
#include <string.h>

#include "core/bvh.h"
#include "core/validate.h"
#include "metric.h"

static bool degenerate(const double *p, const uint32_t *t)
{
    return srm_face_repeats_index(t) || srm_face_has_zero_area(p, t);
}

srm_status srm_count_flipped_faces(const srm_mesh *output, const srm_mesh *input, int threads,
                                   size_t *flipped, uint8_t *flags, srm_error *err)
{
    *flipped = 0;
    srm_status rc = srm_metric_check_mesh(output, "output mesh", err);
    if (rc == SRM_OK) rc = srm_metric_check_mesh(input, "input mesh", err);
    if (rc != SRM_OK) return rc;
    uint32_t *closest = srm_alloc_array(output->vertex_count + 1, sizeof *closest);
    if (!closest) return srm_fail(err, SRM_ERR_NOMEM, "out of memory counting flipped faces");
    srm_bvh3 bvh;
    rc = srm_bvh3_build(&bvh, input->positions, input->vertex_count, input->triangles,
                        input->face_count, NULL, 0, err);
    if (rc != SRM_OK) {
        srm_free(closest);
        return rc;
    }
    const int nt = srm_metric_threads(threads);
    const long nv = (long)output->vertex_count, nf = (long)output->face_count;
#pragma omp parallel for schedule(dynamic, 256) num_threads(nt)
    for (long v = 0; v < nv; v++) {
        srm_bvh3_hit h;
        closest[v] = srm_bvh3_closest(&bvh, output->positions + 3 * (size_t)v, INFINITY, &h) &&
                             !degenerate(input->positions, input->triangles + 3 * (size_t)h.face)
                         ? h.face
                         : SRM_NONE;
    }
    size_t count = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : count) num_threads(nt)
    for (long f = 0; f < nf; f++) {
        const uint32_t *t = output->triangles + 3 * (size_t)f;
        uint8_t bad = 0;
        if (!degenerate(output->positions, t)) bad = srm_face_agreement(output->positions, t, input, closest) < 0.0;
        if (flags) flags[f] = bad;
        count += bad;
    }
    srm_bvh3_free(&bvh);
    srm_free(closest);
    *flipped = count;
    return SRM_OK;
}
