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

static int compare_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

static void sort_small(uint32_t *a, size_t n)
{
    if (n > 32) {
        qsort(a, n, sizeof *a, compare_u32);
        return;
    }
    for (size_t i = 1; i < n; i++) { /* insertion sort: fans are small */
        uint32_t x = a[i];
        size_t j = i;
        for (; j > 0 && a[j - 1] > x; j--) a[j] = a[j - 1];
        a[j] = x;
    }
}

/* Each face around v names two neighbours; after sorting, a neighbour named once is across
 * an edge with one face (a boundary edge). */
static void count_vertex(const srm_mesh *m, const uint32_t *first, const uint32_t *faces,
                         uint32_t v, uint32_t *scratch, uint32_t *valence, uint8_t *boundary)
{
    size_t n = 0;
    for (uint32_t i = first[v]; i < first[v + 1]; i++) {
        const uint32_t *t = m->triangles + 3 * (size_t)faces[i];
        for (int k = 0; k < 3; k++)
            if (t[k] != v) scratch[n++] = t[k];
    }
    sort_small(scratch, n);
    uint32_t count = 0;
    uint8_t open = 0;
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && scratch[j] == scratch[i]) j++;
        count++;
        if (j - i == 1) open = 1;
        i = j;
    }
    valence[v] = count;
    boundary[v] = open;
}

srm_status srm_vertex_valence(const srm_mesh *m, uint32_t *valence, uint8_t *boundary,
                              srm_error *err)
{
    uint32_t *first = NULL, *faces = NULL, *scratch = NULL;
    srm_status st = srm_vertex_faces(m, &first, &faces, err);
    if (st == SRM_OK) {
        scratch = srm_alloc_array(6 * m->face_count + 1, sizeof *scratch);
        if (!scratch) st = srm_fail(err, SRM_ERR_NOMEM, "out of memory for valences");
    }
    if (st == SRM_OK) {
        long long n = (long long)m->vertex_count;
#pragma omp parallel for schedule(dynamic, 1024)
        for (long long v = 0; v < n; v++) /* v's slice of scratch: 2 per face around it */
            count_vertex(m, first, faces, (uint32_t)v, scratch + 2 * (size_t)first[v], valence,
                         boundary);
    }
    srm_free(first);
    srm_free(faces);
    srm_free(scratch);
    return st;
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
