/* Exaggerated positions for the anisotropic extension (paper §5, DESIGN §6):
 * X~ = (1 + a) X - a X_a, where X_a is the mean-curvature flow (flow.c) to time t = a (times
 * opt->time_scale, default 1e-3: see srmesh.h) on the mesh scaled to unit bounding-box diagonal. Extrapolating
 * from the smoothed surface through the original one enlarges the high-curvature features, so
 * that chartification (edge lengths, normals) and the MVP weights of the parameterization see
 * them stretched; resampling still uses the original X.
 *
 * It is computed as X + a (X - X_a): where X_a == X (fixed boundary and unused vertices) the
 * result is X bit for bit, and a = 0 copies X without running the flow, so that the anisotropic
 * path with a = 0 is exactly the isotropic one. */
#include "aniso.h"

#include <math.h>
#include <string.h>

srm_status srm_exaggerate(const srm_mesh *mesh, double a, const srm_flow_options *opt,
                          double *out, srm_flow_report *report, srm_error *err)
{
    if (report) memset(report, 0, sizeof *report);
    if (!mesh || !out || (mesh->vertex_count && !mesh->positions))
        return srm_fail(err, SRM_ERR_INVALID, "exaggeration: NULL mesh, positions or output");
    if (out == mesh->positions)
        return srm_fail(err, SRM_ERR_INVALID, "exaggeration: the output must not alias the mesh's positions");
    if (!isfinite(a) || a < 0)
        return srm_fail(err, SRM_ERR_INVALID, "exaggeration: anisotropy %g is not a finite number >= 0", a);
    const size_t n = 3 * mesh->vertex_count;
    if (a == 0.0) {
        if (n) memcpy(out, mesh->positions, n * sizeof *out);
        return SRM_OK;
    }
    srm_flow_options defaults;
    srm_flow_options_default(&defaults);
    if (!opt) opt = &defaults;
    if (!(opt->time_scale > 0) || !isfinite(opt->time_scale))
        return srm_fail(err, SRM_ERR_INVALID, "exaggeration: time_scale %g is not a finite number > 0", opt->time_scale);
    double time = a * opt->time_scale;
    if (!isfinite(time))
        return srm_fail(err, SRM_ERR_INVALID, "exaggeration: flow time %g * %g is not finite", a, opt->time_scale);
    double *smooth = srm_alloc_array(n, sizeof *smooth);
    if (!smooth) return srm_fail(err, SRM_ERR_NOMEM, "exaggeration: out of memory");
    srm_status st = srm_mean_curvature_flow(mesh, time, opt, smooth, report, err);
    if (st == SRM_OK)
        for (size_t k = 0; k < n; k++) {
            double x = mesh->positions[k];
            out[k] = x + a * (x - smooth[k]);
        }
    srm_free(smooth);
    return st;
}
