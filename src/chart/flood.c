/* Multi-source Dijkstra flooding over the edge graph with Euclidean edge lengths (paper §2,
 * after Klein et al.): the discrete Voronoi tiling of the seeds. One binary heap with lazy
 * deletion (stale entries are skipped when popped), reused from one flood to the next. */
#include "chart.h"

#include "core/validate.h"

#include <math.h>
#include <string.h>

void srm_edge_graph_free(srm_edge_graph *g)
{
    if (!g) return;
    srm_free(g->start);
    srm_free(g->nbr);
    srm_free(g->length);
    memset(g, 0, sizeof *g);
}


srm_status srm_edge_graph_build(const srm_topo *topo, const double *positions, srm_edge_graph *g)
{
    memset(g, 0, sizeof *g);
    const uint32_t nv = topo->vertex_count, ne = topo->edge_count;
    g->vertex_count = nv;
    g->start = srm_calloc((size_t)nv + 1, sizeof *g->start);
    g->nbr = srm_alloc_array(2 * (size_t)ne, sizeof *g->nbr);
    g->length = srm_alloc_array(2 * (size_t)ne, sizeof *g->length);
    if (!g->start || !g->nbr || !g->length) {
        srm_edge_graph_free(g);
        return SRM_ERR_NOMEM;
    }
    for (uint32_t e = 0; e < ne; e++) {
        uint32_t h = topo->edge_he[e];
        g->start[srm_he_src(topo, h) + 1]++;
        g->start[srm_he_dst(topo, h) + 1]++;
    }
    for (uint32_t v = 0; v < nv; v++)
        g->start[v + 1] += g->start[v];
    /* fill with a moving cursor per vertex, then restore the starts */
    for (uint32_t e = 0; e < ne; e++) {
        uint32_t h = topo->edge_he[e];
        uint32_t a = srm_he_src(topo, h), b = srm_he_dst(topo, h);
        double len = srm_distance3(positions + 3 * (size_t)a, positions + 3 * (size_t)b);
        uint32_t ia = g->start[a]++, ib = g->start[b]++;
        g->nbr[ia] = b;
        g->length[ia] = len;
        g->nbr[ib] = a;
        g->length[ib] = len;
    }
    for (uint32_t v = nv; v > 0; v--)
        g->start[v] = g->start[v - 1];
    g->start[0] = 0;
    return SRM_OK;
}

void srm_flood_heap_free(srm_flood_heap *h)
{
    if (!h) return;
    srm_free(h->key);
    srm_free(h->vertex);
    memset(h, 0, sizeof *h);
}

/* Orders by distance, then by vertex index, so that the pop order never depends on the heap's
 * internal layout beyond its contents. */
static bool heap_less(const srm_flood_heap *h, size_t i, size_t j)
{
    if (h->key[i] != h->key[j]) return h->key[i] < h->key[j];
    return h->vertex[i] < h->vertex[j];
}

static void heap_swap(srm_flood_heap *h, size_t i, size_t j)
{
    double k = h->key[i];
    uint32_t v = h->vertex[i];
    h->key[i] = h->key[j];
    h->vertex[i] = h->vertex[j];
    h->key[j] = k;
    h->vertex[j] = v;
}

static srm_status heap_push(srm_flood_heap *h, double key, uint32_t v)
{
    if (h->count == h->capacity) {
        size_t cap = h->capacity ? 2 * h->capacity : 1024;
        double *k = srm_realloc_array(h->key, cap, sizeof *k);
        if (!k) return SRM_ERR_NOMEM;
        h->key = k;
        uint32_t *vv = srm_realloc_array(h->vertex, cap, sizeof *vv);
        if (!vv) return SRM_ERR_NOMEM;
        h->vertex = vv;
        h->capacity = cap;
    }
    size_t i = h->count++;
    h->key[i] = key;
    h->vertex[i] = v;
    while (i > 0) {
        size_t parent = (i - 1) / 2;
        if (!heap_less(h, i, parent)) break;
        heap_swap(h, i, parent);
        i = parent;
    }
    return SRM_OK;
}

static void heap_pop(srm_flood_heap *h, double *key, uint32_t *v)
{
    *key = h->key[0];
    *v = h->vertex[0];
    h->count--;
    if (h->count == 0) return;
    h->key[0] = h->key[h->count];
    h->vertex[0] = h->vertex[h->count];
    size_t i = 0;
    for (;;) {
        size_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < h->count && heap_less(h, l, m)) m = l;
        if (r < h->count && heap_less(h, r, m)) m = r;
        if (m == i) break;
        heap_swap(h, i, m);
        i = m;
    }
}

/* Runs Dijkstra from whatever is in the heap; a vertex's label follows its predecessor. */
static srm_status propagate(const srm_edge_graph *g, srm_flood_heap *heap, uint32_t *label,
                            double *dist)
{
    while (heap->count) {
        double d;
        uint32_t u;
        heap_pop(heap, &d, &u);
        if (d > dist[u]) continue; /* stale */
        for (uint32_t i = g->start[u]; i < g->start[u + 1]; i++) {
            uint32_t w = g->nbr[i];
            double nd = d + g->length[i];
            if (nd < dist[w]) {
                dist[w] = nd;
                label[w] = label[u];
                if (heap_push(heap, nd, w) != SRM_OK) return SRM_ERR_NOMEM;
            }
        }
    }
    return SRM_OK;
}

srm_status srm_flood(const srm_edge_graph *g, const uint32_t *seeds, uint32_t seed_count,
                     srm_flood_heap *heap, uint32_t *label, double *dist)
{
    for (uint32_t v = 0; v < g->vertex_count; v++) {
        label[v] = SRM_NONE;
        dist[v] = INFINITY;
    }
    heap->count = 0;
    for (uint32_t s = 0; s < seed_count; s++) {
        uint32_t v = seeds[s];
        dist[v] = 0.0;
        label[v] = s;
        if (heap_push(heap, 0.0, v) != SRM_OK) return SRM_ERR_NOMEM;
    }
    return propagate(g, heap, label, dist);
}

srm_status srm_flood_update(const srm_edge_graph *g, const uint32_t *seeds, uint32_t seed_count,
                            const uint32_t *old_seeds, uint32_t old_count, srm_flood_heap *heap,
                            uint32_t *label, double *dist)
{
    /* A vertex of an unchanged tile keeps its distance: its shortest path runs inside its tile.
     * The vertices of moved tiles are recomputed from the new seeds and from the frontier of the
     * tiles that stay; propagation also lets new or moved seeds take vertices from the rest. */
    const uint32_t nv = g->vertex_count;
    heap->count = 0;
    bool any = false;
    for (uint32_t t = 0; t < old_count && !any; t++)
        any = seeds[t] != old_seeds[t];
    if (any) {
        for (uint32_t v = 0; v < nv; v++) {
            uint32_t l = label[v];
            if (l != SRM_NONE && l < old_count && seeds[l] != old_seeds[l]) {
                label[v] = SRM_NONE;
                dist[v] = INFINITY;
            }
        }
        for (uint32_t v = 0; v < nv; v++) {
            if (label[v] != SRM_NONE || g->start[v] == g->start[v + 1]) continue;
            for (uint32_t i = g->start[v]; i < g->start[v + 1]; i++) {
                uint32_t w = g->nbr[i];
                if (label[w] != SRM_NONE && heap_push(heap, dist[w], w) != SRM_OK)
                    return SRM_ERR_NOMEM;
            }
        }
    }
    for (uint32_t t = 0; t < seed_count; t++) {
        if (t < old_count && seeds[t] == old_seeds[t]) continue;
        uint32_t v = seeds[t];
        dist[v] = 0.0;
        label[v] = t;
        if (heap_push(heap, 0.0, v) != SRM_OK) return SRM_ERR_NOMEM;
    }
    return propagate(g, heap, label, dist);
}

srm_status srm_flood_add(const srm_edge_graph *g, uint32_t source, uint32_t source_label,
                         srm_flood_heap *heap, uint32_t *label, double *dist)
{
    heap->count = 0;
    dist[source] = 0.0;
    label[source] = source_label;
    if (heap_push(heap, 0.0, source) != SRM_OK) return SRM_ERR_NOMEM;
    return propagate(g, heap, label, dist);
}
