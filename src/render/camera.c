/* Orthographic camera of srm_render: a view direction from azimuth/elevation and a fit of the
 * mesh's bounding box in screen space (of its projected vertices) into the viewport. */
#include "render/render.h"

#include <math.h>

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (n > 0) {
        v[0] /= n;
        v[1] /= n;
        v[2] /= n;
    }
}

/* The camera frame: dir points from the target to the camera; right stays horizontal (in the
 * xz plane), so elevation +-90 looks straight down/up with the front side at the bottom/top;
 * (right, up, dir) is right-handed, so pictures are never mirrored. */
static void view_frame(srm_view *view, double azimuth, double elevation)
{
    const double deg = 3.14159265358979323846 / 180.0;
    double az = azimuth * deg, el = elevation * deg;
    view->dir[0] = sin(az) * cos(el);
    view->dir[1] = sin(el);
    view->dir[2] = cos(az) * cos(el);
    view->right[0] = cos(az);
    view->right[1] = 0;
    view->right[2] = -sin(az);
    cross3(view->dir, view->right, view->up);
    normalize3(view->up);
    for (int k = 0; k < 3; k++)
        view->light[k] = view->dir[k] + 0.35 * view->up[k] - 0.25 * view->right[k];
    normalize3(view->light);
}

void srm_view_setup(srm_view *view, double azimuth, double elevation, const srm_mesh *mesh,
                    int width, int height)
{
    view_frame(view, azimuth, elevation);
    /* the bounding box of the projected surface (corners of faces only: stray unreferenced
     * vertices do not shrink the picture) */
    double rmin = INFINITY, rmax = -INFINITY, umin = INFINITY, umax = -INFINITY;
    double dmin = INFINITY, dmax = -INFINITY;
    for (size_t i = 0; i < 3 * mesh->face_count; i++) {
        const double *p = mesh->positions + 3 * (size_t)mesh->triangles[i];
        double r = dot3(p, view->right), u = dot3(p, view->up), d = dot3(p, view->dir);
        rmin = fmin(rmin, r);
        rmax = fmax(rmax, r);
        umin = fmin(umin, u);
        umax = fmax(umax, u);
        dmin = fmin(dmin, d);
        dmax = fmax(dmax, d);
    }
    if (!(rmin <= rmax)) rmin = rmax = umin = umax = dmin = dmax = 0; /* no faces */
    double extent_r = rmax - rmin, extent_u = umax - umin;
    double sx = extent_r > 0 ? width / extent_r : INFINITY;
    double sy = extent_u > 0 ? height / extent_u : INFINITY;
    double s = fmin(sx, sy);
    if (!isfinite(s)) s = 1.0; /* a single point or segment: any scale shows it */
    view->scale = SRM_RENDER_FILL * s;
    view->center_r = 0.5 * (rmin + rmax);
    view->center_u = 0.5 * (umin + umax);
    view->center_d = 0.5 * (dmin + dmax);
    view->half_w = 0.5 * width;
    view->half_h = 0.5 * height;
}

void srm_view_project(const srm_view *view, const double p[3], double out[3])
{
    out[0] = view->half_w + view->scale * (dot3(p, view->right) - view->center_r);
    out[1] = view->half_h - view->scale * (dot3(p, view->up) - view->center_u);
    out[2] = dot3(p, view->dir) - view->center_d;
}
