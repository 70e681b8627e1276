/* Fitting the output to the input surface (beyond the paper).
 *
 * Resampling puts every output vertex on the input surface, so each output triangle is a chord
 * of it: on a surface bent by curvature k a triangle of size h stands a sagitta of about
 * k h^2 / 8 inside it, everywhere on the same side. Moving the vertices off the surface along
 * their normals by a part of that sagitta halves the distance at the triangle's middle and
 * costs little at its corners: on a sphere the least-squares offset lowers the RMS distance of
 * a chord mesh about 2.4 times. On the real models of bench/table1 it lowers RMS by about a
 * fifth, on top of the snapping.
 *
 * The offsets d_v (one per output vertex, along its area-weighted unit normal n_v) minimize
 *   sum_s w_s (r_s - sum_k b_sk (n_k . m_s) d_k)^2 + lambda sum_v d_v^2
 * where s runs over 3 points of each output face f (barycentric (2/3, 1/6, 1/6) and its
 * rotations: the 3-point rule that integrates quadratics exactly, w_s = area(f) / 3), r_s is
 * the signed distance from s to its closest input point along that input face's unit normal
 * m_s, and b_sk are s's barycentric coordinates. The closest points are found once, for the
 * output as resampled (the change they see from offsets this small is second order). lambda
 * is SRM_FIT_DAMPING times the mean diagonal of the system: it keeps vertices that few samples
 * see where they are. Each face writes its corners' shares of the normal equations (a weighted
 * mass matrix) next to each other in the star of their vertex; each row is summed from them, in
 * order, and the system is solved by damped Jacobi sweeps, so the result does not depend on
 * the thread count.
 *
 * Guard: an output face whose normal would turn by more than 60 degrees, or whose area would
 * fall below half, has the offsets of its corners halved until it does not (at most
 * SRM_FIT_GUARD_ROUNDS times, then they are dropped). Connectivity and the vertex order (the
 * hierarchy) are unchanged; vertices leave the input surface by a part of the sagitta. */
#ifndef SRM_FIT_H
#define SRM_FIT_H

#include "core/core.h"
#include "core/topo.h"

#define SRM_FIT_DAMPING 0.1 /* lambda over the mean diagonal: measured on bench/table1 */
#define SRM_FIT_SWEEPS 10   /* Jacobi sweeps: the 10th changes the objective by < 0.2 % */
#define SRM_FIT_GUARD_ROUNDS 8

typedef struct srm_fit_stats {
    uint32_t moved;    /* output vertices given a non-zero offset */
    uint32_t limited;  /* output vertices whose offset the guard cut back */
    double rms_before; /* RMS distance of the samples (3 a face) to the input, before */
    double offset_rms; /* RMS and largest |d_v| over all vertices, in mesh units */
    double offset_max;
} srm_fit_stats;

/* Moves the vertices of out (a remesh of input, its vertices on input's surface) along their
 * normals to fit input in the least-squares sense, as above; the result is the same for any
 * thread count. input_topo: input's half-edges; source[v]: the input face output vertex v lies
 * on (SRM_NONE: unknown), where the search for the closest input points starts. Fails only
 * for lack of memory (SRM_ERR_NOMEM, out unchanged). */
srm_status srm_fit_to_surface(const srm_mesh *input, const srm_topo *input_topo,
                              const uint32_t *source, srm_mesh *out, srm_fit_stats *stats,
                              srm_error *err);

#endif
