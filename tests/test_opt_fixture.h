/* Parameterizations known exactly, for the optimizer tests: a base mesh refined to level K
 * with src/sample/refine.h gives an input mesh whose vertices have exact parameters (their
 * refinement sites). Bases: octahedron and icosahedron (input pushed onto the unit sphere,
 * valences 4 and 5), an open pyramid (boundary edges, boundary base vertices) and a flat torus
 * (every base vertex of valence 6, so every R_b is the affine flattening of its hexagon;
 * with uniform mean-value weights 1/6 the exact parameterization then has J = 0 exactly and is
 * the unique minimizer of any region with fixed surroundings). */
#ifndef SRM_TEST_OPT_FIXTURE_H
#define SRM_TEST_OPT_FIXTURE_H

#include "testutil.h"

#include "core/topo.h"
#include "param/param.h"
#include "sample/refine.h"

#include <math.h>
#include <stdlib.h>

typedef enum fx_kind { FX_OCTA, FX_ICOSA, FX_PYRAMID, FX_TORUS } fx_kind;

typedef struct opt_fixture {
    srm_mesh base;
    srm_topo base_topo;
    srm_atlas atlas;
    srm_refinement ref;
    srm_mesh input;
    srm_topo topo;
    srm_mvp mvp;
    srm_uv *uv;
    srm_uv *exact;
    uint32_t K;
} opt_fixture;

static uint64_t fx_rng = 0x2545F4914F6CDD1Dull;
static inline double fx_rnd(void) /* uniform in [0, 1) */
{
    fx_rng ^= fx_rng << 13;
    fx_rng ^= fx_rng >> 7;
    fx_rng ^= fx_rng << 17;
    return (double)(fx_rng >> 11) * (1.0 / 9007199254740992.0);
}

static inline void fx_octa(srm_mesh *m)
{
    static const double p[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    static const uint32_t t[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    SRM_ASSERT_OK(srm_mesh_init(m, 6, 8));
    memcpy(m->positions, p, sizeof p);
    memcpy(m->triangles, t, sizeof t);
}

/* The icosahedron (±1, ±φ, 0) and cyclic permutations; faces = triples at mutual distance 2,
 * oriented outward. */
static inline void fx_icosa(srm_mesh *m)
{
    const double g = 0.5 * (1.0 + sqrt(5.0));
    double p[12][3];
    int n = 0;
    for (int c = 0; c < 3; c++)
        for (int s1 = -1; s1 <= 1; s1 += 2)
            for (int s2 = -1; s2 <= 1; s2 += 2) {
                p[n][c] = s1;
                p[n][(c + 1) % 3] = s2 * g;
                p[n][(c + 2) % 3] = 0.0;
                n++;
            }
    SRM_ASSERT_OK(srm_mesh_init(m, 12, 20));
    memcpy(m->positions, p, sizeof p);
    uint32_t f = 0;
    for (uint32_t i = 0; i < 12; i++)
        for (uint32_t j = i + 1; j < 12; j++)
            for (uint32_t k = j + 1; k < 12; k++) {
                double dij = 0, djk = 0, dik = 0;
                for (int c = 0; c < 3; c++) {
                    dij += (p[i][c] - p[j][c]) * (p[i][c] - p[j][c]);
                    djk += (p[j][c] - p[k][c]) * (p[j][c] - p[k][c]);
                    dik += (p[i][c] - p[k][c]) * (p[i][c] - p[k][c]);
                }
                if (fabs(dij - 4) > 1e-9 || fabs(djk - 4) > 1e-9 || fabs(dik - 4) > 1e-9) continue;
                double e1[3], e2[3], nn[3], dot = 0;
                for (int c = 0; c < 3; c++) {
                    e1[c] = p[j][c] - p[i][c];
                    e2[c] = p[k][c] - p[i][c];
                }
                nn[0] = e1[1] * e2[2] - e1[2] * e2[1];
                nn[1] = e1[2] * e2[0] - e1[0] * e2[2];
                nn[2] = e1[0] * e2[1] - e1[1] * e2[0];
                for (int c = 0; c < 3; c++)
                    dot += nn[c] * (p[i][c] + p[j][c] + p[k][c]);
                uint32_t *t = m->triangles + 3 * f++;
                t[0] = i;
                t[1] = dot > 0 ? j : k;
                t[2] = dot > 0 ? k : j;
            }
    assert_int_equal(f, 20);
}

/* An open pyramid: apex 0 over a pentagon 1..5, plus a ring of five more faces hanging down
 * (vertices 6..10), so there are interior and boundary base vertices and boundary edges. */
static inline void fx_pyramid(srm_mesh *m)
{
    SRM_ASSERT_OK(srm_mesh_init(m, 11, 15));
    const double PI = 3.14159265358979323846;
    m->positions[0] = m->positions[1] = 0.0;
    m->positions[2] = 0.6;
    for (int i = 0; i < 5; i++) {
        double a = 2 * PI * i / 5, b = a + PI / 5;
        m->positions[3 * (1 + i)] = cos(a);
        m->positions[3 * (1 + i) + 1] = sin(a);
        m->positions[3 * (1 + i) + 2] = 0.0;
        m->positions[3 * (6 + i)] = 1.3 * cos(b);
        m->positions[3 * (6 + i) + 1] = 1.3 * sin(b);
        m->positions[3 * (6 + i) + 2] = -0.7;
    }
    uint32_t f = 0;
    for (uint32_t i = 0; i < 5; i++) {
        uint32_t a = 1 + i, b = 1 + (i + 1) % 5, c = 6 + i;
        uint32_t *t = m->triangles + 3 * f;
        t[0] = 0, t[1] = a, t[2] = b;
        t[3] = a, t[4] = c, t[5] = b;
        f += 2;
    }
    for (uint32_t i = 0; i < 5; i++) {
        uint32_t *t = m->triangles + 3 * f++;
        t[0] = 1 + (i + 1) % 5, t[1] = 6 + i, t[2] = 6 + (i + 1) % 5;
    }
}

/* A 5×5 torus grid, every vertex of valence 6. */
static inline void fx_torus(srm_mesh *m)
{
    const uint32_t N = 5;
    const double PI = 3.14159265358979323846;
    SRM_ASSERT_OK(srm_mesh_init(m, N * N, 2 * N * N));
    for (uint32_t i = 0; i < N; i++)
        for (uint32_t j = 0; j < N; j++) {
            double a = 2 * PI * i / N, b = 2 * PI * j / N;
            double *q = m->positions + 3 * (i * N + j);
            q[0] = (3 + cos(b)) * cos(a);
            q[1] = (3 + cos(b)) * sin(a);
            q[2] = sin(b);
        }
    uint32_t f = 0;
    for (uint32_t i = 0; i < N; i++)
        for (uint32_t j = 0; j < N; j++) {
            uint32_t a = i * N + j, b = ((i + 1) % N) * N + j, c = ((i + 1) % N) * N + (j + 1) % N,
                     d = i * N + (j + 1) % N;
            uint32_t *t = m->triangles + 3 * f;
            t[0] = a, t[1] = b, t[2] = c;
            t[3] = a, t[4] = c, t[5] = d;
            f += 2;
        }
}

static inline void fx_build(opt_fixture *fx, fx_kind kind, uint32_t K, double h)
{
    memset(fx, 0, sizeof *fx);
    fx->K = K;
    switch (kind) {
    case FX_OCTA:
        fx_octa(&fx->base);
        break;
    case FX_ICOSA:
        fx_icosa(&fx->base);
        break;
    case FX_PYRAMID:
        fx_pyramid(&fx->base);
        break;
    default:
        fx_torus(&fx->base);
        break;
    }
    SRM_ASSERT_OK(srm_topo_build(&fx->base_topo, fx->base.triangles, fx->base.face_count,
                                 fx->base.vertex_count, NULL));
    srm_chart_params params;
    srm_chart_params_default(&params);
    params.h = h;
    SRM_ASSERT_OK(srm_atlas_build(&fx->atlas, &fx->base_topo, &params, NULL));
    SRM_ASSERT_OK(srm_refine_build(&fx->ref, &fx->base_topo, K, NULL));
    size_t nf = srm_refine_face_count(&fx->ref, K);
    SRM_ASSERT_OK(srm_mesh_init(&fx->input, fx->ref.vertex_count, nf));
    srm_refine_faces(&fx->ref, K, fx->input.triangles);
    uint32_t nv = fx->ref.vertex_count;
    fx->uv = calloc(nv, sizeof *fx->uv);
    fx->exact = calloc(nv, sizeof *fx->exact);
    for (uint32_t v = 0; v < nv; v++) {
        const srm_sample_site *s = &fx->ref.site[v];
        const uint32_t *c = fx->base.triangles + 3 * s->face;
        double bary[3] = {(double)(fx->ref.n - s->i - s->j) / fx->ref.n, (double)s->i / fx->ref.n,
                          (double)s->j / fx->ref.n};
        double p[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
                p[d] += bary[k] * fx->base.positions[3 * c[k] + d];
        double len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        bool sphere = kind == FX_OCTA || kind == FX_ICOSA;
        for (int d = 0; d < 3; d++)
            fx->input.positions[3 * v + d] = sphere ? p[d] / len : p[d];
        fx->uv[v].face = s->face;
        for (int k = 0; k < 3; k++)
            fx->uv[v].bary[k] = bary[k];
        fx->exact[v] = fx->uv[v];
    }
    SRM_ASSERT_OK(srm_topo_build(&fx->topo, fx->input.triangles, nf, nv, NULL));
    SRM_ASSERT_OK(srm_mvp_build(&fx->mvp, &fx->topo, fx->input.positions, NULL));
    if (kind == FX_TORUS) /* the flat torus: uniform weights, unit areas */
        for (uint32_t v = 0; v < nv; v++) {
            fx->mvp.area[v] = 1.0;
            uint32_t s = fx->mvp.start[v], e = fx->mvp.start[v + 1];
            for (uint32_t j = s; j < e; j++)
                fx->mvp.weight[j] = 1.0 / (double)(e - s);
        }
}

static inline void fx_free(opt_fixture *fx)
{
    free(fx->uv);
    free(fx->exact);
    srm_mvp_free(&fx->mvp);
    srm_topo_free(&fx->topo);
    srm_mesh_free(&fx->input);
    srm_refine_free(&fx->ref);
    srm_atlas_free(&fx->atlas);
    srm_topo_free(&fx->base_topo);
    srm_mesh_free(&fx->base);
}

/* Moves v within its face by up to amp (barycentric units) along the simplex of its positive
 * coordinates: base vertices stay, vertices on base edges stay on them. */
static inline void fx_perturb_vertex(srm_uv *s, double amp)
{
    unsigned pos[3], n = 0;
    for (unsigned k = 0; k < 3; k++)
        if (s->bary[k] > 0.0) pos[n++] = k;
    if (n < 2) return;
    double d[3] = {0, 0, 0}, mean = 0;
    for (unsigned i = 0; i < n; i++) {
        d[i] = (2 * fx_rnd() - 1) * amp;
        mean += d[i] / n;
    }
    double t = 1.0;
    for (unsigned i = 0; i < n; i++) {
        double di = d[i] - mean;
        if (s->bary[pos[i]] + di < 0.0) t = fmin(t, 0.5 * s->bary[pos[i]] / -di);
    }
    for (unsigned i = 0; i < n; i++)
        s->bary[pos[i]] += t * (d[i] - mean);
}

/* Perturbs every vertex by up to frac of the grid spacing 1/2^K. */
static inline void fx_perturb_all(opt_fixture *fx, double frac)
{
    for (uint32_t v = 0; v < fx->ref.vertex_count; v++)
        fx_perturb_vertex(&fx->uv[v], frac / fx->ref.n);
}

/* uv arrays equal field by field (srm_uv has padding after face). */
static inline void fx_assert_same_uv(const srm_uv *a, const srm_uv *b, size_t n)
{
    for (size_t v = 0; v < n; v++) {
        assert_int_equal(a[v].face, b[v].face);
        assert_memory_equal(a[v].bary, b[v].bary, sizeof a[v].bary);
    }
}

/* Largest distance between the current and exact parameters of any vertex, measured in the
 * chart of the exact face's corner with the largest coordinate (on the flat torus R_b is an
 * isometry, so this is the base-metric distance); +∞ when a vertex left that chart's star. */
static inline double fx_max_error(const opt_fixture *fx)
{
    double worst = 0.0;
    for (uint32_t v = 0; v < fx->ref.vertex_count; v++) {
        const srm_uv *e = &fx->exact[v];
        unsigned k = e->bary[0] >= e->bary[1] && e->bary[0] >= e->bary[2] ? 0
                     : e->bary[1] >= e->bary[2]                           ? 1
                                                                          : 2;
        uint32_t b = fx->atlas.tri[3 * e->face + k];
        double p[2], q[2];
        if (!srm_chart_map(&fx->atlas, b, &fx->uv[v], p)) return INFINITY;
        srm_chart_map(&fx->atlas, b, e, q);
        double d = hypot(p[0] - q[0], p[1] - q[1]);
        if (d > worst) worst = d;
    }
    return worst;
}

/* The optimizer's problem and per-thread scratch over a fixture, for single region steps. */
typedef struct region_env {
    srm_opt_problem p;
    srm_opt_workspace ws;
    double *stretch; /* the stretch term's weights, NULL for the paper's F alone */
} region_env;

/* With the stretch term of weight gamma (0: the paper's F alone). */
static inline void env_init_stretch(region_env *e, opt_fixture *fx, double gamma)
{
    SRM_ASSERT_OK(srm_opt_problem_init(&e->p, &fx->topo, &fx->mvp, &fx->atlas, fx->uv, NULL));
    SRM_ASSERT_OK(srm_opt_workspace_init(&e->ws, fx->topo.vertex_count, NULL));
    SRM_ASSERT_OK(srm_stretch_weights(&fx->topo, fx->input.positions, fx->atlas.face_count, gamma,
                                      1.0, &e->stretch, NULL));
    e->p.stretch_c = e->stretch;
    e->p.stretch_x = fx->input.positions;
}

static inline void env_init(region_env *e, opt_fixture *fx) { env_init_stretch(e, fx, 0.0); }

static inline void env_free(region_env *e)
{
    srm_opt_workspace_free(&e->ws);
    srm_opt_problem_free(&e->p);
    srm_free(e->stretch);
}

/* One region step (srm_opt_edge_region or srm_opt_vertex_region) and the stretch it leaves
 * (cost, evaluated on fx->uv). */
typedef srm_status (*region_step_fn)(const srm_opt_problem *p, uint32_t id, srm_opt_workspace *ws,
                                     srm_region_result *res, srm_error *err);
typedef double (*stretch_now_fn)(void *ctx);

/* From the squeezed parameterization in fx->uv, a step of region id without the stretch term
 * and one with it: both are accepted and raise neither J nor the chart flips, and the stretch
 * ends lower with the term than without, which is lower than the squeeze's. */
static inline void check_squeeze_relieved(opt_fixture *fx, region_env *without, region_env *with,
                                          region_step_fn step, uint32_t id, stretch_now_fn cost,
                                          void *ctx)
{
    size_t n = fx->topo.vertex_count;
    srm_uv *squeezed = malloc(n * sizeof *squeezed);
    assert_non_null(squeezed);
    memcpy(squeezed, fx->uv, n * sizeof *squeezed);
    double j0 = srm_energy(&fx->mvp, &fx->atlas, fx->uv, 1), s0 = cost(ctx), after[2];
    uint32_t flips0 = srm_count_chart_flips(&fx->topo, &fx->atlas, fx->uv);
    region_env *envs[2] = {without, with};
    for (int i = 0; i < 2; i++) {
        memcpy(fx->uv, squeezed, n * sizeof *squeezed);
        srm_opt_problem_index(&envs[i]->p);
        srm_region_result res;
        SRM_ASSERT_OK(step(&envs[i]->p, id, &envs[i]->ws, &res, NULL));
        assert_true(res.accepted);
        assert_true(srm_energy(&fx->mvp, &fx->atlas, fx->uv, 1) <= j0);
        assert_true(srm_count_chart_flips(&fx->topo, &fx->atlas, fx->uv) <= flips0);
        after[i] = cost(ctx);
    }
    if (!(after[1] < after[0] && after[0] < s0))
        fail_msg("stretch squeezed %.9g, after the step without the term %.9g, with it %.9g", s0,
                 after[0], after[1]);
    free(squeezed);
}

#endif
