/* Built-in models ("@icosphere:4", "@torus", ...): parsing of the spec, and the simple shapes.
 * Every model is built manifold, without degenerate triangles, wound counter-clockwise seen
 * from outside, and with near-equilateral triangles where the shape allows it (subdivided
 * icosahedron, staggered rings on the cylinder, hexagonal rings on the disk), so that tests and
 * demos can stand in for real scans without ../shared/models. */
#include "procedural.h"

#include "topo.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define MAX_PARAMS 4

typedef struct param_spec {
    const char *name;
    double def, min, max;
    bool integer;
} param_spec;

typedef srm_status (*model_builder)(const double *p, srm_mesh *mesh, srm_error *err);

typedef struct model_spec {
    const char *name;
    int param_count;
    param_spec params[MAX_PARAMS];
    model_builder build;
} model_spec;

/* ---- subdivision ---- */

/* Loop's weight of the old vertex's neighbours for valence n. */
static double loop_beta(uint32_t n)
{
    double c = 0.375 + 0.25 * cos(2.0 * PI / n);
    return (0.625 - c * c) / n;
}

static void even_position(const srm_topo *t, const double *old, uint32_t v, bool loop, double *out,
                          uint32_t *ring, uint32_t cap)
{
    const double *p = old + 3 * (size_t)v;
    uint32_t n = loop && !srm_topo_is_boundary_vertex(t, v) ? srm_topo_ring(t, v, ring, cap) : 0;
    if (n == 0 || n > cap) {
        memcpy(out, p, 3 * sizeof *p);
        return;
    }
    double beta = loop_beta(n);
    for (int k = 0; k < 3; k++) {
        double s = 0;
        for (uint32_t i = 0; i < n; i++)
            s += old[3 * (size_t)ring[i] + k];
        out[k] = (1.0 - n * beta) * p[k] + beta * s;
    }
}

static void odd_position(const srm_topo *t, const double *old, uint32_t h, bool loop, double *out)
{
    const double *a = old + 3 * (size_t)srm_he_src(t, h), *b = old + 3 * (size_t)srm_he_dst(t, h);
    uint32_t o = t->twin[h];
    if (!loop || o == SRM_NONE) {
        for (int k = 0; k < 3; k++)
            out[k] = 0.5 * (a[k] + b[k]);
        return;
    }
    const double *c = old + 3 * (size_t)srm_he_src(t, srm_he_prev(h));
    const double *d = old + 3 * (size_t)srm_he_src(t, srm_he_prev(o));
    for (int k = 0; k < 3; k++)
        out[k] = 0.375 * (a[k] + b[k]) + 0.125 * (c[k] + d[k]);
}

static void split_faces(const srm_topo *t, uint32_t nv, uint32_t *out)
{
    for (uint32_t f = 0; f < t->face_count; f++) {
        const uint32_t *v = t->tri + 3 * (size_t)f;
        uint32_t m0 = nv + t->edge_of[3 * f], m1 = nv + t->edge_of[3 * f + 1],
                 m2 = nv + t->edge_of[3 * f + 2];
        const uint32_t quad[12] = {v[0], m0, m2, m0, v[1], m1, m2, m1, v[2], m0, m1, m2};
        memcpy(out + 12 * (size_t)f, quad, sizeof quad);
    }
}

srm_status srm_subdivide(srm_mesh *mesh, bool loop, srm_error *err)
{
    srm_topo t;
    srm_status st = srm_topo_build(&t, mesh->triangles, mesh->face_count, mesh->vertex_count, err);
    if (st != SRM_OK) return st;
    srm_mesh out;
    uint32_t ring[64];
    uint32_t nv = (uint32_t)mesh->vertex_count;
    if (srm_mesh_init(&out, (size_t)nv + t.edge_count, 4 * mesh->face_count) != SRM_OK) {
        srm_topo_free(&t);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory subdividing a mesh of %zu faces",
                        mesh->face_count);
    }
    for (uint32_t v = 0; v < nv; v++)
        even_position(&t, mesh->positions, v, loop, out.positions + 3 * (size_t)v, ring, 64);
    for (uint32_t e = 0; e < t.edge_count; e++)
        odd_position(&t, mesh->positions, t.edge_he[e], loop, out.positions + 3 * ((size_t)nv + e));
    split_faces(&t, nv, out.triangles);
    srm_topo_free(&t);
    srm_mesh_free(mesh);
    *mesh = out;
    return SRM_OK;
}

/* ---- icosphere and bumpy sphere ---- */

static srm_status icosahedron(srm_mesh *m, srm_error *err)
{
    const double g = (1.0 + sqrt(5.0)) / 2.0;
    const double v[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                             {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                             {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    static const uint32_t f[60] = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                   1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                   3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                   4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
    if (srm_mesh_init(m, 12, 20) != SRM_OK) return srm_fail(err, SRM_ERR_NOMEM, "out of memory");
    const double s = 1.0 / sqrt(1.0 + g * g);
    for (int i = 0; i < 12; i++)
        for (int k = 0; k < 3; k++)
            m->positions[3 * i + k] = v[i][k] * s;
    memcpy(m->triangles, f, sizeof f);
    return SRM_OK;
}

static void project_to_unit_sphere(srm_mesh *m)
{
    for (size_t v = 0; v < m->vertex_count; v++) {
        double *p = m->positions + 3 * v;
        double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (int k = 0; k < 3; k++)
            p[k] /= r;
    }
}

/* Subdivided icosahedron, projected to the sphere after each split (which keeps the
 * triangles closer to equilateral than one projection at the end). */
static srm_status build_icosphere_level(long level, srm_mesh *m, srm_error *err)
{
    srm_status st = icosahedron(m, err);
    for (long i = 0; i < level && st == SRM_OK; i++) {
        st = srm_subdivide(m, false, err);
        if (st == SRM_OK) project_to_unit_sphere(m);
    }
    if (st != SRM_OK) srm_mesh_free(m);
    return st;
}

static srm_status build_icosphere(const double *p, srm_mesh *m, srm_error *err)
{
    return build_icosphere_level((long)p[0], m, err);
}

/* Radial displacement r = 1 + amp * sin(F x + 0.3) sin(F y + 1.1) sin(F z + 2.3): smooth,
 * bounded by amp, and star-shaped around the origin for amp < 1, so no face can fold over. */
static srm_status build_bumpy(const double *p, srm_mesh *m, srm_error *err)
{
    srm_status st = build_icosphere_level((long)p[0], m, err);
    if (st != SRM_OK) return st;
    const double amp = p[1], freq = p[2];
    for (size_t v = 0; v < m->vertex_count; v++) {
        double *x = m->positions + 3 * v;
        double r =
            1.0 + amp * sin(freq * x[0] + 0.3) * sin(freq * x[1] + 1.1) * sin(freq * x[2] + 2.3);
        for (int k = 0; k < 3; k++)
            x[k] *= r;
    }
    return SRM_OK;
}

/* ---- torus, cylinder, disk ---- */

static srm_status alloc_model(srm_mesh *m, size_t nv, size_t nf, srm_error *err)
{
    if (nf > SRM_PROCEDURAL_MAX_FACES)
        return srm_fail(err, SRM_ERR_INVALID, "too many triangles (%zu, at most %zu)", nf,
                        SRM_PROCEDURAL_MAX_FACES);
    if (srm_mesh_init(m, nv, nf) != SRM_OK)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory for %zu vertices and %zu faces", nv, nf);
    return SRM_OK;
}

static void put_tri(uint32_t *t, uint32_t a, uint32_t b, uint32_t c)
{
    t[0] = a;
    t[1] = b;
    t[2] = c;
}

/* (R + r cos v) (cos u, sin u) + r sin v z; u along i, v along j: ∂u × ∂v points outward. */
static srm_status build_torus(const double *p, srm_mesh *m, srm_error *err)
{
    const double R = p[0], r = p[1];
    const uint32_t nu = (uint32_t)p[2], nv = (uint32_t)p[3];
    if (r >= R)
        return srm_fail(err, SRM_ERR_INVALID, "the tube radius r = %g must be smaller than R = %g",
                        r, R);
    srm_status st = alloc_model(m, (size_t)nu * nv, 2 * (size_t)nu * nv, err);
    if (st != SRM_OK) return st;
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            double u = 2 * PI * i / nu, v = 2 * PI * j / nv;
            double *x = m->positions + 3 * ((size_t)j * nu + i);
            x[0] = (R + r * cos(v)) * cos(u);
            x[1] = (R + r * cos(v)) * sin(u);
            x[2] = r * sin(v);
        }
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            uint32_t i1 = (i + 1) % nu, j1 = (j + 1) % nv;
            uint32_t a = j * nu + i, b = j * nu + i1, c = j1 * nu + i1, d = j1 * nu + i;
            uint32_t *t = m->triangles + 6 * ((size_t)j * nu + i);
            put_tri(t, a, b, c);
            put_tri(t + 3, a, c, d);
        }
    return SRM_OK;
}

/* Open tube of radius 1 along z; ring j is turned by half a step against ring j-1, so the
 * triangles are isosceles (equilateral when height/(NV-1) = sqrt(3)/2 * 2 pi/NU). */
static srm_status build_cylinder(const double *p, srm_mesh *m, srm_error *err)
{
    const double height = p[0];
    const uint32_t nu = (uint32_t)p[1], nv = (uint32_t)p[2];
    srm_status st = alloc_model(m, (size_t)nu * nv, 2 * (size_t)nu * (nv - 1), err);
    if (st != SRM_OK) return st;
    for (uint32_t j = 0; j < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            double u = 2 * PI * (i + 0.5 * j) / nu;
            double *x = m->positions + 3 * ((size_t)j * nu + i);
            x[0] = cos(u);
            x[1] = sin(u);
            x[2] = -0.5 * height + height * j / (nv - 1);
        }
    for (uint32_t j = 0; j + 1 < nv; j++)
        for (uint32_t i = 0; i < nu; i++) {
            uint32_t i1 = (i + 1) % nu;
            uint32_t a = j * nu + i, b = j * nu + i1, c = (j + 1) * nu + i1, d = (j + 1) * nu + i;
            uint32_t *t = m->triangles + 6 * ((size_t)j * nu + i);
            put_tri(t, a, b, d);
            put_tri(t + 3, b, c, d);
        }
    return SRM_OK;
}

static uint32_t disk_index(uint32_t ring, uint32_t i)
{
    return ring == 0 ? 0 : 1 + 3 * ring * (ring - 1) + i;
}

/* Unit disk in z = 0 facing +z: ring k has 6k vertices at radius k/RINGS, as in a hexagonal
 * lattice; consecutive rings are zipped by angle. */
static srm_status build_disk(const double *p, srm_mesh *m, srm_error *err)
{
    const uint32_t n = (uint32_t)p[0];
    srm_status st = alloc_model(m, 1 + 3 * (size_t)n * (n + 1), 6 * (size_t)n * n, err);
    if (st != SRM_OK) return st;
    memset(m->positions, 0, 3 * sizeof *m->positions);
    for (uint32_t k = 1; k <= n; k++)
        for (uint32_t i = 0; i < 6 * k; i++) {
            double *x = m->positions + 3 * (size_t)disk_index(k, i), a = 2 * PI * i / (6.0 * k);
            x[0] = cos(a) * k / n;
            x[1] = sin(a) * k / n;
            x[2] = 0;
        }
    uint32_t *t = m->triangles;
    for (uint32_t k = 1; k <= n; k++) {
        /* the centre (k = 1) is a ring of one vertex that never advances */
        uint64_t in = k == 1 ? 1 : 6 * (uint64_t)(k - 1), out = 6 * (uint64_t)k, i = k == 1 ? 1 : 0,
                 o = 0;
        while (i < in || o < out) {
            /* advance the ring whose next vertex comes first by angle (outer one on ties) */
            if (o < out && (i == in || (o + 1) * in <= (i + 1) * out)) {
                put_tri(t, disk_index(k - 1, (uint32_t)(i % in)), disk_index(k, (uint32_t)o),
                        disk_index(k, (uint32_t)((o + 1) % out)));
                o++;
            } else {
                put_tri(t, disk_index(k - 1, (uint32_t)i), disk_index(k, (uint32_t)(o % out)),
                        disk_index(k - 1, (uint32_t)((i + 1) % in)));
                i++;
            }
            t += 3;
        }
    }
    return SRM_OK;
}

/* The unit square [0, 1]² in z = 0 facing +z, N × N cells each split along the diagonal from
 * (x, y) to (x + 1, y + 1): the corners (1, 0) and (0, 1) are "ears", boundary vertices of a
 * single face, as in many CAD exports and height fields. */
static srm_status build_square(const double *p, srm_mesh *m, srm_error *err)
{
    const uint32_t n = (uint32_t)p[0], row = n + 1;
    srm_status st = alloc_model(m, (size_t)row * row, 2 * (size_t)n * n, err);
    if (st != SRM_OK) return st;
    for (uint32_t j = 0; j <= n; j++)
        for (uint32_t i = 0; i <= n; i++) {
            double *x = m->positions + 3 * ((size_t)j * row + i);
            x[0] = (double)i / n;
            x[1] = (double)j / n;
            x[2] = 0;
        }
    for (uint32_t j = 0; j < n; j++)
        for (uint32_t i = 0; i < n; i++) {
            uint32_t a = j * row + i, b = a + 1, c = b + row, d = a + row;
            uint32_t *t = m->triangles + 6 * ((size_t)j * n + i);
            put_tri(t, a, b, c);
            put_tri(t + 3, a, c, d);
        }
    return SRM_OK;
}

static srm_status build_genus(const double *p, srm_mesh *m, srm_error *err)
{
    return srm_procedural_genus((long)p[0], (long)p[1], m, err);
}

/* ---- the table and the spec parser ---- */

static const model_spec models[] = {
    {"icosphere", 1, {{"SUBDIV", 4, 0, 8, true}}, build_icosphere},
    {"torus",
     4,
     {{"R", 1, 1e-6, 1e6, false},
      {"r", 0.4, 1e-6, 1e6, false},
      {"NU", 96, 3, 4096, true},
      {"NV", 48, 3, 4096, true}},
     build_torus},
    {"genus", 2, {{"G", 2, 0, 32, true}, {"LEVELS", 3, 0, 6, true}}, build_genus},
    {"disk", 1, {{"RINGS", 40, 1, 1000, true}}, build_disk},
    {"square", 1, {{"N", 100, 1, 4096, true}}, build_square},
    {"cylinder",
     3,
     {{"HEIGHT", 2, 1e-6, 1e6, false}, {"NU", 96, 3, 4096, true}, {"NV", 36, 2, 4096, true}},
     build_cylinder},
    {"bumpy",
     3,
     {{"SUBDIV", 5, 0, 8, true}, {"AMP", 0.2, 0, 0.5, false}, {"FREQ", 4, 0, 32, false}},
     build_bumpy},
};
static const size_t model_count = sizeof models / sizeof models[0];

const char *srm_procedural_help(void)
{
    return "  @icosphere[:SUBDIV]          unit sphere: icosahedron split 1-to-4 SUBDIV times "
           "(default 4,\n"
           "                               at most 8); 10*4^SUBDIV+2 vertices\n"
           "  @torus[:R,r,NU,NV]           torus around z, radii R > r (default 1, 0.4), NU x NV "
           "grid\n"
           "                               (default 96 x 48)\n"
           "  @genus[:G,LEVELS]            closed surface of genus G (0..32, default 2): a plate "
           "with G\n"
           "                               holes, smoothed by LEVELS Loop subdivisions (0..6, "
           "default 3)\n"
           "  @disk[:RINGS]                planar unit disk facing +z, RINGS hexagonal rings "
           "(default 40)\n"
           "  @square[:N]                  planar unit square facing +z, N x N cells split along "
           "one\n"
           "                               diagonal (default 100)\n"
           "  @cylinder[:HEIGHT,NU,NV]     open tube of radius 1 along z (default height 2, NU 96 "
           "around,\n"
           "                               NV 36 rings)\n"
           "  @bumpy[:SUBDIV,AMP,FREQ]     sphere with smooth bumps: radius 1 + AMP*sin(FREQ "
           "x+.3)*\n"
           "                               sin(FREQ y+1.1)*sin(FREQ z+2.3) (default 5, 0.2, 4)\n"
           "  Empty parameters keep their default, e.g. @torus:,0.2\n";
}

static const model_spec *find_model(const char *name, size_t len)
{
    for (size_t i = 0; i < model_count; i++)
        if (strlen(models[i].name) == len && !strncmp(models[i].name, name, len)) return &models[i];
    return NULL;
}

static srm_status parse_param(const char *spec, const param_spec *ps, const char *text, size_t len,
                              double *value, srm_error *err)
{
    char buf[64];
    if (len == 0) {
        *value = ps->def;
        return SRM_OK;
    }
    if (len >= sizeof buf)
        return srm_fail(err, SRM_ERR_INVALID, "built-in model '%s': %s is too long", spec,
                        ps->name);
    memcpy(buf, text, len);
    buf[len] = 0;
    char *end;
    errno = 0;
    double v = strtod(buf, &end);
    if (errno || end == buf || *end || !isfinite(v))
        return srm_fail(err, SRM_ERR_INVALID, "built-in model '%s': %s = '%s' is not a number",
                        spec, ps->name, buf);
    if (ps->integer && v != floor(v))
        return srm_fail(err, SRM_ERR_INVALID, "built-in model '%s': %s = %s must be an integer",
                        spec, ps->name, buf);
    if (v < ps->min || v > ps->max)
        return srm_fail(err, SRM_ERR_INVALID,
                        "built-in model '%s': %s = %s is out of range (%g to %g)", spec, ps->name,
                        buf, ps->min, ps->max);
    *value = v;
    return SRM_OK;
}

/* "a,b,,d" into values; missing or empty fields take the defaults. */
static srm_status parse_params(const char *spec, const model_spec *ms, const char *args,
                               double *values, srm_error *err)
{
    for (int i = 0; i < ms->param_count; i++)
        values[i] = ms->params[i].def;
    if (!args) return SRM_OK;
    int i = 0;
    for (const char *s = args;; i++) {
        const char *comma = strchr(s, ',');
        size_t len = comma ? (size_t)(comma - s) : strlen(s);
        if (i >= ms->param_count)
            return srm_fail(err, SRM_ERR_INVALID,
                            "built-in model '%s': too many parameters (@%s takes %d)", spec,
                            ms->name, ms->param_count);
        srm_status st = parse_param(spec, &ms->params[i], s, len, &values[i], err);
        if (st != SRM_OK) return st;
        if (!comma) break;
        s = comma + 1;
    }
    return SRM_OK;
}

static srm_status unknown_model(const char *spec, srm_error *err)
{
    char names[256] = "";
    for (size_t i = 0; i < model_count; i++) {
        size_t used = strlen(names);
        snprintf(names + used, sizeof names - used, "%s@%s", i ? ", " : "", models[i].name);
    }
    return srm_fail(err, SRM_ERR_INVALID,
                    "unknown built-in model '%s' (known: %s; see 'srmesh --help')", spec, names);
}

srm_status srm_procedural(const char *spec, srm_mesh *mesh, srm_error *err)
{
    memset(mesh, 0, sizeof *mesh);
    if (!spec || spec[0] != '@')
        return srm_fail(err, SRM_ERR_INVALID, "built-in model spec '%s' does not start with '@'",
                        spec ? spec : "(null)");
    const char *name = spec + 1, *colon = strchr(name, ':');
    const model_spec *ms = find_model(name, colon ? (size_t)(colon - name) : strlen(name));
    if (!ms) return unknown_model(spec, err);
    double values[MAX_PARAMS];
    srm_status st = parse_params(spec, ms, colon ? colon + 1 : NULL, values, err);
    if (st != SRM_OK) return st;
    srm_error local;
    srm_error_clear(&local);
    st = ms->build(values, mesh, &local);
    if (st != SRM_OK) {
        srm_mesh_free(mesh);
        return srm_fail(err, st, "built-in model '%s': %s", spec, local.message);
    }
    return SRM_OK;
}
