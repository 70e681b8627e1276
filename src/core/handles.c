/* Removal of small handles (topological noise, beyond the paper; after Guskov & Wood 2001).
 * A scan such as the Stanford dragon has dozens of tiny tunnels; each one forces the
 * chartification's tiles down to single vertices (a tile must be a disk, so every handle needs
 * tile boundaries around it), and the remesher cannot start.
 *
 * Geodesic balls of radius r (Dijkstra along edges) are grown from seeds that cover the
 * surface (a new seed wherever no earlier ball came within r/2). A ball whose Euler
 * characteristic is at least 2 below its number of boundary loops (a disk has χ = 1 and one
 * loop; disks touching only along edge paths have χ = loops) holds a handle, or wraps a thin
 * tube. Its faces are replaced by one fan per boundary loop around the loop's centroid,
 * which removes the handle: the Euler characteristic rises by 2 per handle. A ball is left
 * alone when that would cut the surface in two (its loops are not all joined through the rest
 * of the surface: a thin tube such as a tail, not a handle), when it touches the surface
 * boundary, or when a loop is not simple. Balls of one sweep do not overlap; sweeps repeat
 * until a sweep removes nothing. The radius grows from r/8 to r by doubling, so that small
 * handles go first, each in a ball of its own size (a large ball around a tiny tunnel often
 * meets other noise and has a loop that is not simple). */
#include "core.h"
#include "topo.h"

#include <math.h>
#include <string.h>

#define HANDLE_SWEEPS 8

typedef struct heap_item {
    double d;
    uint32_t v;
} heap_item;

typedef struct sweep {
    srm_mesh *m;
    srm_topo t;
    double radius;
    /* the current ball */
    double *dist;               /* V: INFINITY outside */
    uint32_t *ball, nball;      /* reached vertices */
    uint32_t *bface, nbface;    /* faces with three reached corners */
    uint8_t *in_ball;           /* F */
    uint32_t *bnext;            /* V: the ball-boundary half-edge leaving v, or SRM_NONE */
    uint32_t *loop_he, nloop_he, *loop_start, nloops;
    heap_item *heap;
    size_t nheap;
    uint32_t *queue, *seen, stamp; /* F: the connectivity search */
    uint32_t *label;               /* F: the loop whose outside reached the face */
    uint32_t *uf, *pending;        /* per loop: union-find parent, faces queued per region */
    uint8_t *covered, *locked;     /* V */
    /* the removals of this sweep */
    uint8_t *drop;                  /* F */
    uint32_t *fill, nfill;          /* 3 per new face; an index >= V is a new centre */
    double *centre;
    uint32_t ncentre;
} sweep;

static void heap_push(sweep *s, double d, uint32_t v)
{
    size_t i = s->nheap++;
    while (i > 0 && s->heap[(i - 1) / 2].d > d) {
        s->heap[i] = s->heap[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    s->heap[i] = (heap_item){d, v};
}

static heap_item heap_pop(sweep *s)
{
    heap_item top = s->heap[0], last = s->heap[--s->nheap];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= s->nheap) break;
        if (c + 1 < s->nheap && s->heap[c + 1].d < s->heap[c].d) c++;
        if (s->heap[c].d >= last.d) break;
        s->heap[i] = s->heap[c];
        i = c;
    }
    if (s->nheap) s->heap[i] = last;
    return top;
}

static double edge_length(const srm_mesh *m, uint32_t a, uint32_t b)
{
    const double *p = m->positions + 3 * (size_t)a, *q = m->positions + 3 * (size_t)b;
    return sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

/* Clears the previous ball, then Dijkstra from seed up to the radius. Each vertex enters the
 * heap at most once per improvement; the heap holds at most one entry per directed edge. */
static void grow_ball(sweep *s, uint32_t seed)
{
    for (uint32_t i = 0; i < s->nball; i++) s->dist[s->ball[i]] = INFINITY;
    for (uint32_t i = 0; i < s->nbface; i++) s->in_ball[s->bface[i]] = 0;
    s->nball = s->nbface = 0;
    s->nheap = 0;
    s->dist[seed] = 0.0;
    s->ball[s->nball++] = seed;
    heap_push(s, 0.0, seed);
    while (s->nheap) {
        heap_item it = heap_pop(s);
        if (it.d > s->dist[it.v]) continue;
        uint32_t h0 = s->t.out[it.v];
        for (uint32_t e = h0; e != SRM_NONE;) {
            uint32_t w = srm_he_dst(&s->t, e);
            double d = it.d + edge_length(s->m, it.v, w);
            if (d <= s->radius && d < s->dist[w]) {
                if (s->dist[w] == INFINITY) s->ball[s->nball++] = w;
                s->dist[w] = d;
                heap_push(s, d, w);
            }
            e = srm_topo_ccw(&s->t, e);
            if (e == h0) break;
        }
    }
    for (uint32_t i = 0; i < s->nball; i++) {
        uint32_t h0 = s->t.out[s->ball[i]];
        for (uint32_t e = h0; e != SRM_NONE;) {
            uint32_t f = e / 3;
            const uint32_t *c = s->t.tri + 3 * (size_t)f;
            if (!s->in_ball[f] && s->dist[c[0]] < INFINITY && s->dist[c[1]] < INFINITY &&
                s->dist[c[2]] < INFINITY) {
                s->in_ball[f] = 1;
                s->bface[s->nbface++] = f;
            }
            e = srm_topo_ccw(&s->t, e);
            if (e == h0) break;
        }
    }
}

/* The ball's boundary loops and Euler characteristic; false when the ball touches the surface
 * boundary or a loop is not simple or shorter than three edges. */
static bool ball_topology(sweep *s, long *euler)
{
    long inner = 0;
    s->nloop_he = 0;
    bool ok = true;
    for (uint32_t i = 0; i < s->nbface; i++)
        for (int k = 0; k < 3; k++) {
            uint32_t e = 3 * s->bface[i] + (uint32_t)k, tw = s->t.twin[e];
            if (tw == SRM_NONE) ok = false;
            else if (s->in_ball[tw / 3]) inner++;
            else {
                uint32_t a = s->t.tri[e];
                if (s->bnext[a] != SRM_NONE) ok = false; /* the loop passes a twice */
                s->bnext[a] = e;
                s->loop_he[s->nloop_he++] = e;
            }
        }
    long V = 0;
    for (uint32_t i = 0; i < s->nball; i++) {
        uint32_t v = s->ball[i], h0 = s->t.out[v];
        for (uint32_t e = h0; e != SRM_NONE;) {
            if (s->in_ball[e / 3]) {
                V++;
                break;
            }
            e = srm_topo_ccw(&s->t, e);
            if (e == h0) break;
        }
    }
    *euler = V - (inner / 2 + (long)s->nloop_he) + (long)s->nbface;
    /* order the boundary half-edges into loops (this consumes bnext) */
    uint32_t n = s->nloop_he, out = 0;
    uint32_t *order = s->queue; /* scratch, F >= n */
    s->nloops = 0;
    for (uint32_t i = 0; i < n && ok; i++) {
        uint32_t e = s->loop_he[i];
        if (s->bnext[s->t.tri[e]] != e) continue; /* already in a loop */
        s->loop_start[s->nloops++] = out;
        for (uint32_t x = e; x != SRM_NONE && s->bnext[s->t.tri[x]] == x;) {
            s->bnext[s->t.tri[x]] = SRM_NONE;
            order[out++] = x;
            x = s->bnext[srm_he_dst(&s->t, x)];
        }
        if (out - s->loop_start[s->nloops - 1] < 3) ok = false;
    }
    for (uint32_t i = 0; i < n; i++) s->bnext[s->t.tri[s->loop_he[i]]] = SRM_NONE;
    memcpy(s->loop_he, order, out * sizeof *order);
    s->loop_start[s->nloops] = out;
    return ok && out == n;
}

static uint32_t find_root(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

/* Whether the loops' outsides are all joined without entering the ball or a ball removed
 * before in this sweep (their fans join nothing). The outsides grow together, breadth first,
 * and merge where they meet; the search stops as soon as one region is closed off (the ball
 * separates it: a thin tube), so that costs the size of the smaller side, not the surface. */
static bool loops_joined(sweep *s)
{
    if (s->nloops < 2) return true;
    uint32_t *q = s->queue, head = 0, tail = 0, sets = s->nloops;
    uint32_t *parent = s->uf, *pending = s->pending;
    s->stamp++;
    for (uint32_t l = 0; l < s->nloops; l++) {
        parent[l] = l;
        pending[l] = 0;
        uint32_t f = s->t.twin[s->loop_he[s->loop_start[l]]] / 3;
        if (s->seen[f] == s->stamp) {
            uint32_t r = find_root(parent, s->label[f]);
            if (r != l) parent[l] = r, sets--;
            continue;
        }
        s->seen[f] = s->stamp;
        s->label[f] = l;
        pending[l]++;
        q[tail++] = f;
    }
    while (head < tail && sets > 1) {
        uint32_t f = q[head++], r = find_root(parent, s->label[f]);
        pending[r]--;
        for (int k = 0; k < 3; k++) {
            uint32_t tw = s->t.twin[3 * f + (uint32_t)k];
            if (tw == SRM_NONE || s->in_ball[tw / 3] || s->drop[tw / 3]) continue;
            uint32_t g = tw / 3;
            if (s->seen[g] == s->stamp) {
                uint32_t r2 = find_root(parent, s->label[g]);
                if (r2 != r) parent[r2] = r, pending[r] += pending[r2], sets--;
                continue;
            }
            s->seen[g] = s->stamp;
            s->label[g] = r;
            pending[r]++;
            q[tail++] = g;
        }
        if (pending[r] == 0 && sets > 1) return false; /* r's region is closed off */
    }
    return sets == 1;
}

/* Replaces the current ball by one fan per loop and locks its vertices for this sweep. */
static void remove_ball(sweep *s)
{
    uint32_t nv = (uint32_t)s->m->vertex_count;
    for (uint32_t i = 0; i < s->nbface; i++) s->drop[s->bface[i]] = 1;
    for (uint32_t l = 0; l < s->nloops; l++) {
        double *c = s->centre + 3 * (size_t)s->ncentre;
        c[0] = c[1] = c[2] = 0.0;
        uint32_t a = s->loop_start[l], b = s->loop_start[l + 1];
        for (uint32_t i = a; i < b; i++) {
            const double *p = s->m->positions + 3 * (size_t)s->t.tri[s->loop_he[i]];
            for (int d = 0; d < 3; d++) c[d] += p[d] / (double)(b - a);
        }
        for (uint32_t i = a; i < b; i++) {
            uint32_t e = s->loop_he[i], *f = s->fill + 3 * (size_t)s->nfill++;
            f[0] = s->t.tri[e];
            f[1] = srm_he_dst(&s->t, e);
            f[2] = nv + s->ncentre;
        }
        s->ncentre++;
    }
    for (uint32_t i = 0; i < s->nball; i++) {
        uint32_t v = s->ball[i], h0 = s->t.out[v];
        s->locked[v] = 1;
        for (uint32_t e = h0; e != SRM_NONE;) {
            s->locked[srm_he_dst(&s->t, e)] = 1;
            e = srm_topo_ccw(&s->t, e);
            if (e == h0) break;
        }
    }
}

/* One sweep over the seeds; returns the handles removed. */
static uint32_t sweep_once(sweep *s)
{
    uint32_t removed = 0, nv = (uint32_t)s->m->vertex_count;
    for (uint32_t seed = 0; seed < nv; seed++) {
        if (s->covered[seed] || s->locked[seed] || s->t.out[seed] == SRM_NONE) continue;
        grow_ball(s, seed);
        bool free_ball = true;
        for (uint32_t i = 0; i < s->nball; i++) {
            if (s->dist[s->ball[i]] <= 0.5 * s->radius) s->covered[s->ball[i]] = 1;
            if (s->locked[s->ball[i]]) free_ball = false;
        }
        long euler;
        if (!free_ball || !ball_topology(s, &euler)) continue;
        /* no loop: a whole closed component; a disk (χ = 1, one loop), or disks touching only
         * along edge paths (χ = loops): no handle to remove */
        if (s->nloops == 0 || (long)s->nloops - euler < 2 || !loops_joined(s)) continue;
        remove_ball(s);
        removed += (uint32_t)(((long)s->nloops - euler) / 2);
    }
    return removed;
}

/* Applies the sweep's removals to the mesh: dropped faces out, fans and centres in. */
static srm_status apply(sweep *s)
{
    srm_mesh *m = s->m, out;
    size_t nf = 0;
    for (size_t f = 0; f < m->face_count; f++) nf += !s->drop[f];
    srm_status st = srm_mesh_init(&out, m->vertex_count + s->ncentre, nf + s->nfill);
    if (st != SRM_OK) return st;
    memcpy(out.positions, m->positions, 3 * m->vertex_count * sizeof *out.positions);
    memcpy(out.positions + 3 * m->vertex_count, s->centre, 3 * (size_t)s->ncentre * sizeof *s->centre);
    size_t k = 0;
    for (size_t f = 0; f < m->face_count; f++)
        if (!s->drop[f]) memcpy(out.triangles + 3 * k++, m->triangles + 3 * f, 3 * sizeof *out.triangles);
    memcpy(out.triangles + 3 * k, s->fill, 3 * (size_t)s->nfill * sizeof *s->fill);
    srm_mesh_free(m);
    *m = out;
    return SRM_OK;
}

static void sweep_free(sweep *s)
{
    srm_topo_free(&s->t);
    srm_free(s->dist);
    srm_free(s->ball);
    srm_free(s->bface);
    srm_free(s->in_ball);
    srm_free(s->bnext);
    srm_free(s->loop_he);
    srm_free(s->loop_start);
    srm_free(s->heap);
    srm_free(s->queue);
    srm_free(s->seen);
    srm_free(s->label);
    srm_free(s->uf);
    srm_free(s->pending);
    srm_free(s->covered);
    srm_free(s->locked);
    srm_free(s->drop);
    srm_free(s->fill);
    srm_free(s->centre);
}

static srm_status sweep_init(sweep *s, srm_mesh *m, double radius, srm_error *err)
{
    memset(s, 0, sizeof *s);
    s->m = m;
    s->radius = radius;
    srm_status st = srm_topo_build(&s->t, m->triangles, m->face_count, m->vertex_count, err);
    if (st != SRM_OK) return st;
    size_t nv = m->vertex_count + 1, nf = m->face_count + 1, nh = 3 * m->face_count + 1;
    s->dist = srm_alloc_array(nv, sizeof *s->dist);
    s->ball = srm_alloc_array(nv, sizeof *s->ball);
    s->bface = srm_alloc_array(nf, sizeof *s->bface);
    s->in_ball = srm_calloc(nf, 1);
    s->bnext = srm_alloc_array(nv, sizeof *s->bnext);
    s->loop_he = srm_alloc_array(nh, sizeof *s->loop_he);
    s->loop_start = srm_alloc_array(nh + 1, sizeof *s->loop_start);
    s->heap = srm_alloc_array(nh, sizeof *s->heap);
    s->queue = srm_alloc_array(nh > nf ? nh : nf, sizeof *s->queue);
    s->seen = srm_calloc(nf, sizeof *s->seen);
    s->label = srm_alloc_array(nf, sizeof *s->label);
    s->uf = srm_alloc_array(nh, sizeof *s->uf);
    s->pending = srm_alloc_array(nh, sizeof *s->pending);
    s->covered = srm_calloc(nv, 1);
    s->locked = srm_calloc(nv, 1);
    s->drop = srm_calloc(nf, 1);
    s->fill = srm_alloc_array(nh, 3 * sizeof *s->fill);
    s->centre = srm_alloc_array(nh, 3 * sizeof *s->centre);
    if (!s->dist || !s->ball || !s->bface || !s->in_ball || !s->bnext || !s->loop_he ||
        !s->loop_start || !s->heap || !s->queue || !s->seen || !s->label || !s->uf ||
        !s->pending || !s->covered || !s->locked ||
        !s->drop || !s->fill || !s->centre)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory removing handles");
    for (size_t v = 0; v < nv; v++) s->dist[v] = INFINITY, s->bnext[v] = SRM_NONE;
    return SRM_OK;
}

srm_status srm_remove_handles(srm_mesh *mesh, double radius, size_t *removed, srm_error *err)
{
    *removed = 0;
    if (!(radius > 0.0) || !isfinite(radius))
        return srm_fail(err, SRM_ERR_INVALID, "the handle radius must be finite and > 0 (got %g)", radius);
    /* the half-edges are rebuilt only when a sweep changed the mesh */
    sweep s;
    bool ready = false;
    srm_status st = SRM_OK;
    for (double r = radius / 8; st == SRM_OK && r <= radius * (1 + 1e-12); r *= 2)
        for (int pass = 0; st == SRM_OK && pass < HANDLE_SWEEPS; pass++) {
            if (ready) {
                s.radius = r;
                memset(s.covered, 0, mesh->vertex_count + 1); /* nothing was locked or dropped */
            } else {
                ready = true;
                if ((st = sweep_init(&s, mesh, r, err)) != SRM_OK) break;
            }
            uint32_t n = sweep_once(&s);
            if (!n) break;
            st = apply(&s);
            *removed += n;
            sweep_free(&s);
            ready = false;
        }
    if (ready) sweep_free(&s);
    if (st == SRM_ERR_NOMEM) return srm_fail(err, st, "out of memory removing handles");
    return st;
}
