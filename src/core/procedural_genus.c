/* Built-in closed surface of genus G ("@genus:G,LEVELS").
 *
 * A coarse polyhedron is built first: a plate of (2G+1) x 3 cells, one cell thick, in which the
 * cells (1,1), (3,1), ..., (2G-1,1) are holes; its top, bottom, hole walls and rim are quads,
 * each split into 4 triangles around its centre (so every coarse triangle is a right-angled
 * isosceles-like triangle, no slivers). That polyhedron is closed, manifold, outward oriented
 * and has chi = 2 - 2G. Loop subdivision (Loop 1987) then rounds it LEVELS times: it keeps the
 * connectivity type (hence the genus) and the orientation, converges to a smooth (C1 at the
 * few irregular vertices, C2 elsewhere) surface, and keeps triangles well shaped. */
#include "procedural.h"

#include <string.h>

#define SOLID_WIDTH 1.0
#define HOLE_WIDTH 1.2
#define THICKNESS 1.0

typedef struct plate {
    uint32_t cols, rows, nx, ny; /* cells and lattice points per direction */
    double *x, *y;               /* lattice coordinates */
} plate;

static bool is_solid(const plate *p, long c, long r)
{
    if (c < 0 || r < 0 || c >= (long)p->cols || r >= (long)p->rows) return false;
    return !(c % 2 == 1 && r == 1);
}

static uint32_t lattice(const plate *p, uint32_t i, uint32_t j, bool bottom)
{
    return (bottom ? p->nx * p->ny : 0) + j * p->nx + i;
}

static void put_quad(uint32_t *q, uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    q[0] = a;
    q[1] = b;
    q[2] = c;
    q[3] = d;
}

/* Writes the coarse quads (4 indices each, CCW seen from outside) and returns their number;
 * with quads == NULL only counts them. */
static size_t plate_quads(const plate *p, uint32_t *quads)
{
    size_t n = 0;
    for (uint32_t r = 0; r < p->rows; r++)
        for (uint32_t c = 0; c < p->cols; c++) {
            if (!is_solid(p, c, r)) continue;
            const uint32_t ci[4] = {c, c + 1, c + 1, c}, cj[4] = {r, r, r + 1, r + 1};
            const long nc[4] = {c, (long)c + 1, c, (long)c - 1},
                       nr[4] = {(long)r - 1, r, (long)r + 1, r};
            if (quads) {
                put_quad(quads + 4 * n, lattice(p, c, r, false), lattice(p, c + 1, r, false),
                         lattice(p, c + 1, r + 1, false), lattice(p, c, r + 1, false));
                put_quad(quads + 4 * (n + 1), lattice(p, c, r + 1, true),
                         lattice(p, c + 1, r + 1, true), lattice(p, c + 1, r, true),
                         lattice(p, c, r, true));
            }
            n += 2;
            for (int e = 0; e < 4; e++) { /* cell edge a -> b (CCW), wall where nothing is across */
                if (is_solid(p, nc[e], nr[e])) continue;
                uint32_t ai = ci[e], aj = cj[e], bi = ci[(e + 1) % 4], bj = cj[(e + 1) % 4];
                if (quads)
                    put_quad(quads + 4 * n, lattice(p, bi, bj, false), lattice(p, ai, aj, false),
                             lattice(p, ai, aj, true), lattice(p, bi, bj, true));
                n++;
            }
        }
    return n;
}

static void plate_coordinates(plate *p)
{
    double x = 0, y = 0;
    for (uint32_t i = 0; i < p->nx; i++) {
        p->x[i] = x;
        if (i < p->cols) x += i % 2 ? HOLE_WIDTH : SOLID_WIDTH;
    }
    for (uint32_t j = 0; j < p->ny; j++) {
        p->y[j] = y;
        if (j < p->rows) y += j == 1 ? HOLE_WIDTH : SOLID_WIDTH;
    }
    for (uint32_t i = 0; i < p->nx; i++)
        p->x[i] -= 0.5 * x; /* centre on the origin */
    for (uint32_t j = 0; j < p->ny; j++)
        p->y[j] -= 0.5 * y;
}

/* Lattice vertices (top then bottom), then one centre per quad, each quad a fan of 4. */
static void coarse_mesh(const plate *p, const uint32_t *quads, size_t nq, srm_mesh *m)
{
    for (int layer = 0; layer < 2; layer++)
        for (uint32_t j = 0; j < p->ny; j++)
            for (uint32_t i = 0; i < p->nx; i++) {
                double *v = m->positions + 3 * (size_t)lattice(p, i, j, layer == 1);
                v[0] = p->x[i];
                v[1] = p->y[j];
                v[2] = layer ? -0.5 * THICKNESS : 0.5 * THICKNESS;
            }
    const uint32_t base = 2 * p->nx * p->ny;
    for (size_t q = 0; q < nq; q++) {
        const uint32_t *c = quads + 4 * q, centre = base + (uint32_t)q;
        double *v = m->positions + 3 * (size_t)centre;
        for (int k = 0; k < 3; k++) {
            v[k] = 0;
            for (int i = 0; i < 4; i++)
                v[k] += 0.25 * m->positions[3 * (size_t)c[i] + k];
        }
        for (int i = 0; i < 4; i++) {
            uint32_t *t = m->triangles + 3 * (4 * q + (size_t)i);
            t[0] = c[i];
            t[1] = c[(i + 1) % 4];
            t[2] = centre;
        }
    }
}

srm_status srm_procedural_genus(long genus, long levels, srm_mesh *m, srm_error *err)
{
    memset(m, 0, sizeof *m);
    plate p = {.cols = 2 * (uint32_t)genus + 1, .rows = 3};
    p.nx = p.cols + 1;
    p.ny = p.rows + 1;
    size_t nq = plate_quads(&p, NULL);
    if (((4 * nq) << (2 * levels)) > SRM_PROCEDURAL_MAX_FACES)
        return srm_fail(err, SRM_ERR_INVALID,
                        "too many triangles (%zu, at most %zu): lower G or LEVELS",
                        (4 * nq) << (2 * levels), SRM_PROCEDURAL_MAX_FACES);
    p.x = srm_alloc_array(p.nx, sizeof *p.x);
    p.y = srm_alloc_array(p.ny, sizeof *p.y);
    uint32_t *quads = srm_alloc_array(nq, 4 * sizeof *quads);
    srm_status st = SRM_ERR_NOMEM;
    if (p.x && p.y && quads && srm_mesh_init(m, 2 * (size_t)p.nx * p.ny + nq, 4 * nq) == SRM_OK) {
        plate_coordinates(&p);
        plate_quads(&p, quads);
        coarse_mesh(&p, quads, nq, m);
        st = SRM_OK;
    } else {
        srm_fail(err, st, "out of memory");
    }
    srm_free(p.x);
    srm_free(p.y);
    srm_free(quads);
    for (long i = 0; i < levels && st == SRM_OK; i++)
        st = srm_subdivide(m, true, err);
    if (st != SRM_OK) srm_mesh_free(m);
    return st;
}
