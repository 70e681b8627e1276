/* Fitting the output to the input surface (beyond the paper; fit.h). */
#include "sample/fit.h"

#include "core/bvh.h" /* srm_closest_point_triangle3 */
#include "core/topo.h"
#include "core/validate.h"

#include <math.h>
#include <string.h>

/* The 3-point rule: sample j sits at 2/3 of corner j and 1/6 of the other two. */
#define RULE_NEAR (2.0 / 3.0)
#define RULE_FAR (1.0 / 6.0)
/* Jacobi on a mass matrix: the off-diagonal row sums equal the diagonal, so the undamped
 * iteration matrix reaches eigenvalue -1 (the checkerboard); half steps converge. */
#define JACOBI_STEP 0.5
/* the guard: a face keeps cos(turn) >= 1/2 (60 degrees) and half its area */
#define GUARD_MIN_COS 0.5
#define GUARD_MIN_AREA 0.5
/* bounds of the closest-point walk: steps, and faces around one vertex */
#define WALK_STEPS 64
#define WALK_FAN 64

/* A face corner's share of its vertex's row of the normal equations: the products of the
 * samples' coefficients b c of that corner with those of each corner of the face, and with the
 * samples' distances, weighted. Single precision: the offsets need no more. */
typedef struct corner_row {
    float a[3];
    float rhs;
} corner_row;

typedef struct fit_state {
    const srm_mesh *input, *out;
    const srm_topo *input_topo;
    const uint32_t *source;
    uint32_t *start, *faces; /* the faces around each output vertex (CSR) */
    uint32_t *slot;          /* per face corner 3f + c: its place k in that CSR */
    corner_row *row;         /* per place k: that face corner's share of the row */
    double *normal;          /* unit vertex normals, 0 where undefined */
    double *input_normal;    /* unit normals of the input faces, 0 where undefined */
    double *weight, *err2;   /* per output face: area / 3, and its samples' weighted r^2 */
    /* the normal equations, row v over v and its neighbours: at row_start(v), count[v] entries */
    uint32_t *column, *count;
    double *value, *rhs, *offset, *next;
} fit_state;

static double rule_bary(unsigned sample, unsigned corner)
{
    return sample == corner ? RULE_NEAR : RULE_FAR;
}

/* Area-weighted unit vertex normals (each vertex sums its own faces: no race, fixed order). */
static void vertex_normals(fit_state *s)
{
    const srm_mesh *m = s->out;
#pragma omp parallel for schedule(static)
    for (size_t v = 0; v < m->vertex_count; v++) {
        double n[3] = {0, 0, 0};
        for (uint32_t k = s->start[v]; k < s->start[v + 1]; k++) {
            double fn[3];
            srm_face_normal(m->positions, m->triangles + 3 * (size_t)s->faces[k], fn);
            n[0] += fn[0], n[1] += fn[1], n[2] += fn[2];
        }
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int c = 0; c < 3; c++)
            s->normal[3 * v + c] = l > 0 ? n[c] / l : 0.0;
    }
}

static double face_closest(const srm_mesh *in, uint32_t f, const double p[3], double q[3],
                           double bary[3])
{
    const uint32_t *t = in->triangles + 3 * (size_t)f;
    return srm_closest_point_triangle3(p, in->positions + 3 * (size_t)t[0],
                                       in->positions + 3 * (size_t)t[1],
                                       in->positions + 3 * (size_t)t[2], q, bary);
}

/* Of the faces around input vertex v, other than f, the one closer to p than *best (updating
 * *best, q, bary); SRM_NONE when none is. */
static uint32_t closer_in_fan(const fit_state *s, uint32_t h0, uint32_t f, const double p[3],
                              double *best, double q[3], double bary[3])
{
    uint32_t found = SRM_NONE, h = h0;
    for (int dir = 0; dir < 2; dir++) { /* counter-clockwise, then clockwise past a boundary */
        for (unsigned n = 0; n < WALK_FAN; n++) {
            h = dir == 0 ? srm_topo_ccw(s->input_topo, h) : srm_topo_cw(s->input_topo, h);
            if (h == SRM_NONE || h == h0) break;
            double gq[3], gb[3], d = face_closest(s->input, srm_he_face(h), p, gq, gb);
            if (srm_he_face(h) != f && d < *best) {
                *best = d, found = srm_he_face(h);
                memcpy(q, gq, sizeof gq);
                memcpy(bary, gb, sizeof gb);
            }
        }
        if (h == h0) break; /* an interior fan: seen whole */
        h = h0;
    }
    return found;
}

/* The closest point q to p on the input, by walking from input face f: while the closest point
 * of the current face lies on its border, move to the closest face around that border's
 * corners, if it is closer; while it lies inside, to a closer face across one of its edges (a
 * crease). Strictly decreasing, so it ends, at a local minimum: for a point this close to the
 * surface (a part of an output edge), the closest point. A point within on2 (squared) of a
 * face lies on it: the walk ends there. Starts from f's closest point (q, bary, at squared
 * distance best), and returns the face. */
static uint32_t closest_by_walk(const fit_state *s, uint32_t f, const double p[3], double on2,
                                double best, double q[3], double bary[3])
{
    for (unsigned step = 0; step < WALK_STEPS && best > on2; step++) {
        const double at[3] = {bary[0], bary[1], bary[2]}; /* the search may overwrite bary */
        uint32_t next = SRM_NONE;
        if (at[0] > 0 && at[1] > 0 && at[2] > 0) { /* inside: a crease may hide a closer face */
            for (unsigned k = 0; k < 3; k++) {
                const uint32_t h = s->input_topo->twin[3 * f + k];
                double gq[3], gb[3], d;
                if (h != SRM_NONE &&
                    (d = face_closest(s->input, srm_he_face(h), p, gq, gb)) < best) {
                    best = d, next = srm_he_face(h);
                    memcpy(q, gq, sizeof gq);
                    memcpy(bary, gb, sizeof gb);
                }
            }
        } else {
            for (unsigned k = 0; k < 3; k++) {
                if (!(at[k] > 0)) continue;
                uint32_t g = closer_in_fan(s, 3 * f + k, f, p, &best, q, bary);
                if (g != SRM_NONE) next = g;
            }
        }
        if (next == SRM_NONE) break;
        f = next;
    }
    return f;
}

/* Of the input faces the corners t of an output face lie on, the one closest to p (a vertex
 * snapped onto an input vertex or edge names one face around it, which need not be the one
 * under the output face), from corner `first` on, ending at one within on2 (squared) of p;
 * its squared distance, closest point and barycentric coordinates in *best, q, bary; SRM_NONE
 * when no corner's is known. */
static uint32_t nearest_source(const fit_state *s, const uint32_t t[3], unsigned first,
                               const double p[3], double on2, double *best, double q[3],
                               double bary[3])
{
    uint32_t best_face = SRM_NONE;
    *best = INFINITY;
    for (unsigned k = 0; k < 3 && *best > on2; k++) {
        const uint32_t f = s->source[t[(first + k) % 3]];
        if (f == SRM_NONE || f == best_face) continue;
        double fq[3], fb[3], d = face_closest(s->input, f, p, fq, fb);
        if (d < *best) {
            *best = d, best_face = f;
            memcpy(q, fq, sizeof fq);
            memcpy(bary, fb, sizeof fb);
        }
    }
    return best_face;
}

/* The closest input point of each rule point of output face f, walked to from the nearest of
 * the input faces its corners lie on (its own corner's first): its distance r along that input
 * face's unit normal m, and the coefficients c_k = n_k . m of the corners (all 0 when no
 * closest point is known or the input face is degenerate: no weight). */
static void face_samples(const fit_state *s, size_t f, double r[3], double c[3][3])
{
    const srm_mesh *m = s->out;
    const uint32_t *t = m->triangles + 3 * f;
    const double *x[3] = {m->positions + 3 * (size_t)t[0], m->positions + 3 * (size_t)t[1],
                          m->positions + 3 * (size_t)t[2]};
    for (unsigned j = 0; j < 3; j++) {
        r[j] = c[j][0] = c[j][1] = c[j][2] = 0.0;
        double p[3], q[3] = {0, 0, 0}, bary[3] = {0, 0, 0}, d2;
        for (int k = 0; k < 3; k++)
            p[k] =
                rule_bary(j, 0) * x[0][k] + rule_bary(j, 1) * x[1][k] + rule_bary(j, 2) * x[2][k];
        /* on the surface to a billionth of the distance to the nearest corner */
        const double on = 1e-9 * srm_distance3(p, x[j]), on2 = on * on;
        uint32_t g = nearest_source(s, t, j, p, on2, &d2, q, bary);
        if (g == SRM_NONE) continue;
        g = closest_by_walk(s, g, p, on2, d2, q, bary);
        const double *mn = s->input_normal + 3 * (size_t)g;
        r[j] = (q[0] - p[0]) * mn[0] + (q[1] - p[1]) * mn[1] + (q[2] - p[2]) * mn[2];
        for (int k = 0; k < 3; k++) {
            const double *n = s->normal + 3 * (size_t)t[k];
            c[j][k] = n[0] * mn[0] + n[1] * mn[1] + n[2] * mn[2];
        }
    }
}

/* Samples every output face and writes its corners' shares of the normal equations, each at
 * its place in the CSR of its vertex (so that a row is then summed from consecutive entries). */
static void find_samples(fit_state *s)
{
    const srm_mesh *m = s->out;
#pragma omp parallel for schedule(dynamic, 1024)
    for (size_t f = 0; f < m->face_count; f++) {
        double n[3], r[3], c[3][3];
        srm_face_normal(m->positions, m->triangles + 3 * f, n);
        const double w = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 3.0;
        face_samples(s, f, r, c);
        s->weight[f] = w;
        s->err2[f] = w * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        for (unsigned corner = 0; corner < 3; corner++) {
            corner_row *row = &s->row[s->slot[3 * f + corner]];
            double rhs = 0.0, a[3] = {0, 0, 0};
            for (unsigned j = 0; j < 3; j++) {
                const double mine = w * rule_bary(j, corner) * c[j][corner];
                rhs += mine * r[j];
                for (unsigned k = 0; k < 3; k++)
                    a[k] += mine * rule_bary(j, k) * c[j][k];
            }
            row->rhs = (float)rhs;
            for (unsigned k = 0; k < 3; k++)
                row->a[k] = (float)a[k];
        }
    }
}

/* Row v has room for v and its neighbours: as many as its faces, one more on a boundary. */
static size_t row_start(const fit_state *s, size_t v)
{
    return (size_t)s->start[v] + 2 * v;
}

/* Row v of the normal equations, summed over the faces around v. */
static void assemble_row(fit_state *s, size_t v)
{
    const size_t at = row_start(s, v);
    uint32_t n = 0;
    double rhs = 0.0;
    for (uint32_t k = s->start[v]; k < s->start[v + 1]; k++) {
        const uint32_t *t = s->out->triangles + 3 * (size_t)s->faces[k];
        const corner_row *row = &s->row[k];
        rhs += row->rhs;
        for (unsigned c = 0; c < 3; c++) {
            uint32_t e = 0;
            while (e < n && s->column[at + e] != t[c])
                e++;
            if (e == n) s->column[at + n] = t[c], s->value[at + n++] = 0.0;
            s->value[at + e] += row->a[c];
        }
    }
    s->count[v] = n;
    s->rhs[v] = rhs;
}

static double diagonal(const fit_state *s, size_t v)
{
    const size_t at = row_start(s, v);
    for (uint32_t e = 0; e < s->count[v]; e++)
        if (s->column[at + e] == v) return s->value[at + e];
    return 0.0;
}

static void solve_offsets(fit_state *s)
{
    const size_t nv = s->out->vertex_count;
#pragma omp parallel for schedule(static)
    for (size_t v = 0; v < nv; v++) {
        assemble_row(s, v);
        s->offset[v] = 0.0;
    }
    double total = 0.0; /* in order: lambda is the same for any thread count */
    for (size_t v = 0; v < nv; v++)
        total += diagonal(s, v);
    const double lambda = nv ? SRM_FIT_DAMPING * total / (double)nv : 0;
    for (unsigned sweep = 0; sweep < SRM_FIT_SWEEPS; sweep++) {
#pragma omp parallel for schedule(static)
        for (size_t v = 0; v < nv; v++) {
            const size_t at = row_start(s, v);
            double r = s->rhs[v] - lambda * s->offset[v], d = lambda;
            for (uint32_t e = 0; e < s->count[v]; e++) {
                r -= s->value[at + e] * s->offset[s->column[at + e]];
                if (s->column[at + e] == v) d += s->value[at + e];
            }
            /* a vertex no sample sees (or without a normal) has an empty row: it stays */
            s->next[v] = d > lambda ? s->offset[v] + JACOBI_STEP * r / d : 0.0;
        }
        double *t = s->offset;
        s->offset = s->next;
        s->next = t;
    }
}

/* Whether face f, with its corners offset, keeps its orientation and area (GUARD_*), and, if
 * it faced the way of the input under its corners (srm_normal_agreement, the flip count's
 * test), still does: a face already turned 50 degrees at a sharp corner (a tetrahedron's) may
 * not turn the other 60 and flip against the input. */
static bool face_keeps(const fit_state *s, const double *moved, size_t f)
{
    const uint32_t *t = s->out->triangles + 3 * f;
    double before[3], after[3];
    srm_face_normal(s->out->positions, t, before);
    srm_face_normal(moved, t, after);
    const double b2 = before[0] * before[0] + before[1] * before[1] + before[2] * before[2];
    const double a2 = after[0] * after[0] + after[1] * after[1] + after[2] * after[2];
    if (!(b2 > 0)) return true; /* degenerate as resampled: nothing to keep */
    const double dot = before[0] * after[0] + before[1] * after[1] + before[2] * after[2];
    if (!(a2 >= GUARD_MIN_AREA * GUARD_MIN_AREA * b2 && dot >= GUARD_MIN_COS * sqrt(a2 * b2)))
        return false;
    return srm_normal_agreement(before, t, s->input_normal, s->source) < 0 ||
           srm_normal_agreement(after, t, s->input_normal, s->source) >= 0;
}

/* Applies the offsets under the guard; returns the number of vertices it cut back. A face that
 * fails halves its corners' offsets (once a round), from round SRM_FIT_GUARD_ROUNDS on drops
 * them: a failing face has a corner still offset, so this ends. The faces are judged in
 * parallel (fails: room for a flag per face); which fail decides the halving, not their order. */
static uint32_t apply_offsets(fit_state *s, double *moved, uint8_t *cut, uint8_t *fails)
{
    const srm_mesh *m = s->out;
    const int64_t nv = (int64_t)m->vertex_count, nf = (int64_t)m->face_count;
    memset(cut, 0, (size_t)nv);
    for (unsigned round = 0;; round++) {
#pragma omp parallel for schedule(static)
        for (int64_t v = 0; v < nv; v++)
            for (int c = 0; c < 3; c++)
                moved[3 * v + c] = m->positions[3 * v + c] + s->offset[v] * s->normal[3 * v + c];
#pragma omp parallel for schedule(static)
        for (int64_t f = 0; f < nf; f++)
            fails[f] = !face_keeps(s, moved, (size_t)f);
        const uint8_t mark = (uint8_t)(round % 255 + 1);
        bool all_keep = true;
        for (int64_t f = 0; f < nf; f++) {
            if (!fails[f]) continue;
            all_keep = false;
            for (int k = 0; k < 3; k++) {
                const uint32_t v = m->triangles[3 * f + k];
                if (cut[v] == mark) continue; /* once a round */
                s->offset[v] = round < SRM_FIT_GUARD_ROUNDS ? 0.5 * s->offset[v] : 0.0;
                cut[v] = mark;
            }
        }
        if (all_keep) break;
    }
    uint32_t limited = 0;
    for (int64_t v = 0; v < nv; v++)
        limited += cut[v] != 0;
    return limited;
}

static void free_state(fit_state *s)
{
    srm_free(s->start);
    srm_free(s->faces);
    srm_free(s->slot);
    srm_free(s->row);
    srm_free(s->normal);
    srm_free(s->input_normal);
    srm_free(s->weight);
    srm_free(s->err2);
    srm_free(s->column);
    srm_free(s->count);
    srm_free(s->value);
    srm_free(s->rhs);
    srm_free(s->offset);
    srm_free(s->next);
}

srm_status srm_fit_to_surface(const srm_mesh *input, const srm_topo *input_topo,
                              const uint32_t *source, srm_mesh *out, srm_fit_stats *stats,
                              srm_error *err)
{
    memset(stats, 0, sizeof *stats);
    if (!out->face_count) return SRM_OK;
    fit_state s;
    memset(&s, 0, sizeof s);
    s.input = input;
    s.input_topo = input_topo;
    s.source = source;
    s.out = out;
    const size_t nv = out->vertex_count, nf = out->face_count;
    s.normal = srm_alloc_array(nv, 3 * sizeof *s.normal);
    s.input_normal = srm_alloc_array(input->face_count + 1, 3 * sizeof *s.input_normal);
    s.row = srm_alloc_array(nf, 3 * sizeof *s.row);
    s.weight = srm_alloc_array(nf, sizeof *s.weight);
    s.err2 = srm_alloc_array(nf, sizeof *s.err2);
    const size_t entries = 3 * nf + 2 * nv; /* row_start */
    s.column = srm_alloc_array(entries, sizeof *s.column);
    s.value = srm_alloc_array(entries, sizeof *s.value);
    s.count = srm_alloc_array(nv, sizeof *s.count);
    s.rhs = srm_alloc_array(nv, sizeof *s.rhs);
    s.offset = srm_alloc_array(nv, sizeof *s.offset);
    s.next = srm_alloc_array(nv, sizeof *s.next);
    if (srm_mesh_vertex_faces(out, &s.start, &s.faces, &s.slot) != SRM_OK || !s.normal ||
        !s.input_normal || !s.row || !s.weight || !s.err2 || !s.column || !s.value || !s.count ||
        !s.rhs || !s.offset || !s.next) {
        free_state(&s);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory fitting the output to the input");
    }
    vertex_normals(&s);
    srm_face_unit_normals(input, s.input_normal);
    find_samples(&s);
    double sum = 0.0, area = 0.0; /* in order: the same for any thread count */
    for (size_t f = 0; f < nf; f++) {
        area += 3.0 * s.weight[f];
        sum += s.err2[f];
    }
    solve_offsets(&s);
    double *moved = srm_alloc_array(nv, 3 * sizeof *moved);
    uint8_t *cut = srm_alloc_array(nv + 1, 1), *fails = srm_alloc_array(nf, 1);
    if (!moved || !cut || !fails) {
        srm_free(moved);
        srm_free(cut);
        srm_free(fails);
        free_state(&s);
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory fitting the output to the input");
    }
    stats->limited = apply_offsets(&s, moved, cut, fails);
    srm_free(fails);
    memcpy(out->positions, moved, 3 * nv * sizeof *moved);
    double sq = 0.0;
    for (size_t v = 0; v < nv; v++) {
        stats->moved += s.offset[v] != 0.0;
        sq += s.offset[v] * s.offset[v];
        stats->offset_max = fmax(stats->offset_max, fabs(s.offset[v]));
    }
    stats->offset_rms = nv ? sqrt(sq / (double)nv) : 0.0;
    stats->rms_before = area > 0 ? sqrt(sum / area) : 0.0;
    srm_free(moved);
    srm_free(cut);
    free_state(&s);
    return SRM_OK;
}
