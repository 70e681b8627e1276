/* Flipped output triangles (DESIGN.md §7): an output face whose normal points against the
 * input surface it approximates. The input face closest to the output face's centroid (3D
 * BVH) stands for the surface there. */
#include "srmesh.h"

#include <math.h>
#include <string.h>

#include "core/bvh.h"
#include "core/validate.h"
#include "metric.h"

static void face_normal(const double *p, const uint32_t *t, double n[3])
{
    const double *a = p + 3 * (size_t)t[0], *b = p + 3 * (size_t)t[1], *c = p + 3 * (size_t)t[2];
    double u[3], v[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        v[k] = c[k] - a[k];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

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
    srm_bvh3 bvh;
    rc = srm_bvh3_build(&bvh, input->positions, input->vertex_count, input->triangles,
                        input->face_count, NULL, 0, err);
    if (rc != SRM_OK) return rc;
    long nf = (long)output->face_count;
    size_t count = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : count) num_threads(srm_metric_threads(threads))
    for (long f = 0; f < nf; f++) {
        const uint32_t *t = output->triangles + 3 * (size_t)f;
        uint8_t bad = 0;
        if (!degenerate(output->positions, t)) {
            double c[3] = {0, 0, 0}, n[3], m[3];
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 3; k++)
                    c[k] += output->positions[3 * (size_t)t[j] + k] / 3;
            srm_bvh3_hit h;
            if (srm_bvh3_closest(&bvh, c, INFINITY, &h)) {
                const uint32_t *s = input->triangles + 3 * (size_t)h.face;
                if (!degenerate(input->positions, s)) {
                    face_normal(output->positions, t, n);
                    face_normal(input->positions, s, m);
                    bad = n[0] * m[0] + n[1] * m[1] + n[2] * m[2] < 0;
                }
            }
        }
        if (flags) flags[f] = bad;
        count += bad;
    }
    srm_bvh3_free(&bvh);
    *flipped = count;
    return SRM_OK;
}
