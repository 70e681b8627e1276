/* Colours of srm_render: the neutral surface grey, valence classes (what makes the regular
 * patches of a semi-regular mesh visible) and the scalar colour map of distance pictures. */
#include "render/render.h"

#include <stdlib.h>

const float srm_render_neutral[3] = {0.80f, 0.80f, 0.78f};

typedef struct valence_class {
    const char *label;
    float rgb[3];
} valence_class;

/* Indexed by valence (boundary vertices: valence + 2) clamped to 4..8. */
static const valence_class valence_classes[5] = {
    {"<=4", {0.15f, 0.30f, 0.90f}},
    {"5", {0.00f, 0.75f, 0.85f}},
    {"6", {0.80f, 0.80f, 0.78f}},
    {"7", {1.00f, 0.60f, 0.10f}},
    {">=8", {0.85f, 0.10f, 0.10f}},
};

void srm_valence_color(uint32_t valence, int boundary, float rgb[3])
{
    uint32_t v = boundary ? valence + 2 : valence;
    int k = v <= 4 ? 0 : v >= 8 ? 4 : (int)v - 4;
    for (int c = 0; c < 3; c++) rgb[c] = valence_classes[k].rgb[c];
}

int srm_valence_legend_count(void)
{
    return 5;
}

const char *srm_valence_legend_entry(int i, float rgb[3])
{
    for (int c = 0; c < 3; c++) rgb[c] = valence_classes[i].rgb[c];
    return valence_classes[i].label;
}

static int compare_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

srm_status srm_vertex_valence(const uint32_t *triangles, size_t face_count, size_t vertex_count,
                              uint32_t *valence, uint8_t *boundary, srm_error *err)
{
    size_t n = 3 * face_count;
    uint64_t *edges = srm_alloc_array(n, sizeof *edges);
    if (!edges) return srm_fail(err, SRM_ERR_NOMEM, "out of memory for %zu edges", n);
    for (size_t h = 0; h < n; h++) {
        uint32_t a = triangles[h], b = triangles[h % 3 == 2 ? h - 2 : h + 1];
        uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
        edges[h] = (uint64_t)lo << 32 | hi;
    }
    qsort(edges, n, sizeof *edges, compare_u64);
    for (size_t v = 0; v < vertex_count; v++) {
        valence[v] = 0;
        boundary[v] = 0;
    }
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && edges[j] == edges[i]) j++;
        uint32_t a = (uint32_t)(edges[i] >> 32), b = (uint32_t)edges[i];
        if (a != b) { /* a degenerate face's repeated corner is no neighbour */
            valence[a]++;
            valence[b]++;
            if (j - i == 1) boundary[a] = boundary[b] = 1;
        }
        i = j;
    }
    srm_free(edges);
    return SRM_OK;
}

void srm_colormap(double t, float rgb[3])
{
    /* control points of a perceptually ordered blue - teal - green - yellow ramp */
    static const float stops[5][3] = {
        {0.27f, 0.00f, 0.33f}, {0.23f, 0.32f, 0.55f}, {0.13f, 0.57f, 0.55f},
        {0.37f, 0.79f, 0.38f}, {0.99f, 0.91f, 0.14f},
    };
    if (!(t > 0)) t = 0; /* also NaN */
    if (t > 1) t = 1;
    double x = t * 4;
    int k = (int)x;
    if (k > 3) k = 3;
    double w = x - k;
    for (int c = 0; c < 3; c++) rgb[c] = (float)((1 - w) * stops[k][c] + w * stops[k + 1][c]);
}
