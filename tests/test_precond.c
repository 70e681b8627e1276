/* The L-BFGS preconditioner (precond.c): its change of variables y = y0 + T z whitens the
 * matrix it factors (Tᵀ H T = I, H computed here independently from the groups; also a dense
 * H), the gradient
 * map is exactly the transpose of T, a matrix that is not positive definite is refused, and on
 * a quadratic with the condition number of a bilaplacian L-BFGS over z converges in a few
 * iterations where over y it stops far from the minimum. */
#include "testutil.h"

#include "param/param.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double rnd(void) { return rand() / (double)RAND_MAX; }

/* Groups of a chain of n points: the second difference (1, −2, 1) of every interior point,
 * scaled per group and per value, plus `extra` random groups of three points. */
typedef struct chain {
    srm_precond_rows rows;
    double *dense; /* H without β, n × n */
} chain;

/* c->dense = Σ_g Σ_{i, j ∈ g} a_i · a_j, from the groups alone. */
static void dense_from_groups(chain *c)
{
    const srm_precond_rows *a = &c->rows;
    const uint32_t n = a->n;
    memset(c->dense, 0, (size_t)n * n * sizeof *c->dense);
    for (size_t g = 0; g < a->count; g++)
        for (size_t i = a->start[g]; i < a->start[g + 1]; i++)
            for (size_t j = a->start[g]; j < a->start[g + 1]; j++) {
                double d = 0;
                for (int q = 0; q < 4; q++) d += a->value[4 * i + q] * a->value[4 * j + q];
                c->dense[(size_t)a->var[i] * n + a->var[j]] += d;
            }
}

static void chain_build(chain *c, uint32_t n, uint32_t extra)
{
    srm_precond_rows *a = &c->rows;
    memset(a, 0, sizeof *a);
    a->n = n;
    a->width = 4;
    size_t groups = (n - 2) + extra;
    a->start = malloc((groups + 1) * sizeof *a->start);
    a->var = malloc(3 * groups * sizeof *a->var);
    a->value = malloc(12 * groups * sizeof *a->value);
    c->dense = malloc((size_t)n * n * sizeof *c->dense);
    size_t e = 0;
    a->start[0] = 0;
    for (size_t g = 0; g < groups; g++) {
        uint32_t v[3];
        double coef[3] = {1.0, -2.0, 1.0};
        if (g < n - 2) {
            v[0] = (uint32_t)g, v[1] = (uint32_t)g + 1, v[2] = (uint32_t)g + 2;
        } else {
            for (int k = 0; k < 3; k++) v[k] = (uint32_t)(rnd() * n) % n, coef[k] = 2 * rnd() - 1;
            v[1] = (v[0] + 1) % n, v[2] = (v[0] + 3) % n;
        }
        double s = 0.5 + rnd();
        for (int k = 0; k < 3; k++, e++) {
            a->var[e] = v[k];
            for (int q = 0; q < 4; q++) a->value[4 * e + q] = s * coef[k] * (q == 0 ? 1.0 : 0.3 * q);
        }
        a->start[g + 1] = e;
    }
    a->count = groups;
    dense_from_groups(c);
}

static void chain_free(chain *c)
{
    free(c->rows.start);
    free(c->rows.var);
    free(c->rows.value);
    free(c->dense);
}

/* The β that srm_precond_factor adds: damping × the mean diagonal of the groups' part. */
static double added_beta(const chain *c, double damping)
{
    double trace = 0;
    for (uint32_t i = 0; i < c->rows.n; i++) trace += c->dense[(size_t)i * c->rows.n + i];
    return damping * trace / c->rows.n;
}

/* out = (H + β I) ⊗ I₂ applied to the pairs in x. */
static void apply_h(const chain *c, double beta, const double *x, double *out)
{
    uint32_t n = c->rows.n;
    for (uint32_t i = 0; i < n; i++)
        for (int d = 0; d < 2; d++) {
            double s = beta * x[2 * i + d];
            for (uint32_t j = 0; j < n; j++) s += c->dense[(size_t)i * n + j] * x[2 * j + d];
            out[2 * i + d] = s;
        }
}

/* max |Tᵀ (H + β) T − I| over every `stride`-th column, T the preconditioner's map. */
static double whitening_error(const srm_precond *pc, const chain *c, double beta, uint32_t stride)
{
    const uint32_t n = c->rows.n;
    double *zero = calloc(2 * n, sizeof *zero), *z = calloc(2 * n, sizeof *z);
    double *t = malloc(2 * n * sizeof *t), *ht = malloc(2 * n * sizeof *ht);
    double *col = malloc(2 * n * sizeof *col);
    double worst = 0;
    for (uint32_t i = 0; i < 2 * n; i += stride) {
        memset(z, 0, 2 * n * sizeof *z);
        z[i] = 1.0;
        srm_precond_to_y(pc, zero, z, t);
        apply_h(c, beta, t, ht);
        srm_precond_gradient(pc, ht, col);
        for (uint32_t j = 0; j < 2 * n; j++) worst = fmax(worst, fabs(col[j] - (i == j)));
    }
    free(zero), free(z), free(t), free(ht), free(col);
    return worst;
}

static void test_whitens_the_matrix(void **state)
{
    (void)state;
    srand(7);
    const uint32_t n = 60;
    const double damping = 1e-3;
    chain c;
    chain_build(&c, n, 25);
    srm_precond pc;
    SRM_ASSERT_OK(srm_precond_factor(&pc, &c.rows, damping));
    /* single-precision L: the identity to about 1e-7 times the growth of the solves */
    assert_true(whitening_error(&pc, &c, added_beta(&c, damping), 1) < 1e-4);
    srm_precond_free(&pc);
    chain_free(&c);
}

/* One group holding every point: H is dense (n² / 2 entries, more than the assembly reserves
 * at first), and still whitened. */
static void test_dense_matrix(void **state)
{
    (void)state;
    srand(13);
    const uint32_t n = 80;
    chain c;
    chain_build(&c, n, 0);
    srm_precond_rows *a = &c.rows; /* replace the last group by one over all points */
    size_t first = a->start[a->count - 1];
    a->var = realloc(a->var, (first + n) * sizeof *a->var);
    a->value = realloc(a->value, 4 * (first + n) * sizeof *a->value);
    for (uint32_t v = 0; v < n; v++) {
        a->var[first + v] = v;
        for (int q = 0; q < 4; q++) a->value[4 * (first + v) + q] = 2 * rnd() - 1;
    }
    a->start[a->count] = first + n;
    dense_from_groups(&c);
    srm_precond pc;
    SRM_ASSERT_OK(srm_precond_factor(&pc, a, 1e-3));
    assert_true(pc.col[n] >= n * (n - 1) / 2 - n); /* L is (nearly) full */
    assert_true(whitening_error(&pc, &c, added_beta(&c, 1e-3), 7) < 1e-4);
    srm_precond_free(&pc);
    chain_free(&c);
}

static void test_gradient_map_is_the_transpose(void **state)
{
    (void)state;
    srand(11);
    const uint32_t n = 80;
    chain c;
    chain_build(&c, n, 40);
    srm_precond pc;
    SRM_ASSERT_OK(srm_precond_factor(&pc, &c.rows, 1e-6));
    double *y0 = malloc(2 * n * sizeof *y0), *z = malloc(2 * n * sizeof *z);
    double *g = malloc(2 * n * sizeof *g), *y = malloc(2 * n * sizeof *y);
    double *gz = malloc(2 * n * sizeof *gz);
    for (int trial = 0; trial < 5; trial++) {
        for (uint32_t i = 0; i < 2 * n; i++)
            y0[i] = 2 * rnd() - 1, z[i] = 2 * rnd() - 1, g[i] = 2 * rnd() - 1;
        srm_precond_to_y(&pc, y0, z, y);
        srm_precond_gradient(&pc, g, gz);
        double lhs = 0, rhs = 0, scale = 0; /* <g, T z> = <Tᵀ g, z> */
        for (uint32_t i = 0; i < 2 * n; i++) {
            lhs += g[i] * (y[i] - y0[i]);
            rhs += gz[i] * z[i];
            scale += fabs(g[i] * (y[i] - y0[i])) + fabs(gz[i] * z[i]);
        }
        assert_true(fabs(lhs - rhs) <= 1e-13 * scale);
    }
    free(y0), free(z), free(g), free(y), free(gz);
    srm_precond_free(&pc);
    chain_free(&c);
}

static void test_refuses_what_it_cannot_factor(void **state)
{
    (void)state;
    chain c;
    chain_build(&c, 20, 0);
    srm_precond pc;
    /* the second difference alone is singular (constants and linear functions) */
    assert_int_equal(srm_precond_factor(&pc, &c.rows, 0.0), SRM_ERR_NUMERIC);
    assert_null(pc.col);
    c.rows.n = 0;
    assert_int_equal(srm_precond_factor(&pc, &c.rows, 1e-6), SRM_ERR_INVALID);
    chain_free(&c);
}

/* F(y) = ½ yᵀ (H ⊗ I₂) y − bᵀ y with and without the change of variables. */
typedef struct quadratic {
    const chain *c;
    double beta;
    const double *b;
    const srm_precond *pc; /* nullable */
    double *y, *gy, *zero;
} quadratic;

static double quad_eval(const quadratic *q, const double *y, double *g)
{
    apply_h(q->c, q->beta, y, g);
    double f = 0;
    for (uint32_t i = 0; i < 2 * q->c->rows.n; i++) {
        f += 0.5 * y[i] * g[i] - q->b[i] * y[i];
        g[i] -= q->b[i];
    }
    return f;
}

static lbfgsfloatval_t quad_evaluate(void *instance, const lbfgsfloatval_t *x, lbfgsfloatval_t *g,
                                     const int n, const lbfgsfloatval_t step)
{
    (void)n, (void)step;
    const quadratic *q = instance;
    if (!q->pc) return quad_eval(q, x, g);
    srm_precond_to_y(q->pc, q->zero, x, q->y);
    double f = quad_eval(q, q->y, q->gy);
    srm_precond_gradient(q->pc, q->gy, g);
    return f;
}

static int iterations_seen;
static int quad_progress(void *instance, const lbfgsfloatval_t *x, const lbfgsfloatval_t *g,
                         const lbfgsfloatval_t fx, const lbfgsfloatval_t xnorm,
                         const lbfgsfloatval_t gnorm, const lbfgsfloatval_t step, int n, int k,
                         int ls)
{
    (void)instance, (void)x, (void)g, (void)fx, (void)xnorm, (void)gnorm, (void)step, (void)n,
        (void)ls;
    iterations_seen = k;
    return 0;
}

static void test_lbfgs_converges_fast_over_z(void **state)
{
    (void)state;
    srand(3);
    const uint32_t n = 100;
    const double damping = 1e-6;
    chain c;
    chain_build(&c, n, 0);
    srm_precond pc;
    SRM_ASSERT_OK(srm_precond_factor(&pc, &c.rows, damping));
    double *b = malloc(2 * n * sizeof *b), *x = calloc(2 * n, sizeof *x);
    for (uint32_t i = 0; i < 2 * n; i++) b[i] = 2 * rnd() - 1;
    quadratic q = {&c, added_beta(&c, damping), b, &pc, malloc(2 * n * sizeof(double)),
                   malloc(2 * n * sizeof(double)), calloc(2 * n, sizeof(double))};
    double fmin = 0; /* F at the solution of (H + β) y = b, from the preconditioned run */
    srm_opt_lbfgs((int)(2 * n), x, quad_evaluate, quad_progress, &q);
    int with = iterations_seen;
    srm_precond_to_y(&pc, q.zero, x, q.y);
    fmin = quad_eval(&q, q.y, q.gy);
    double gnorm = 0, bnorm = 0;
    for (uint32_t i = 0; i < 2 * n; i++) gnorm += q.gy[i] * q.gy[i], bnorm += b[i] * b[i];
    assert_true(sqrt(gnorm) < 1e-6 * sqrt(bnorm)); /* the residual (H + β) y − b */
    q.pc = NULL;
    memset(x, 0, 2 * n * sizeof *x);
    srm_opt_lbfgs((int)(2 * n), x, quad_evaluate, quad_progress, &q);
    double f_plain = quad_eval(&q, x, q.gy);
    /* condition number about 1e6 (β / the largest eigenvalue) */
    assert_true(with <= 5);
    /* F(0) = 0: over y, L-BFGS stops (its relative-decrease test, or the cap) with less than
     * half of the decrease to the minimum */
    assert_true(f_plain > 0.5 * fmin);
    free(b), free(x), free(q.y), free(q.gy), free(q.zero);
    srm_precond_free(&pc);
    chain_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whitens_the_matrix),
        cmocka_unit_test(test_dense_matrix),
        cmocka_unit_test(test_gradient_map_is_the_transpose),
        cmocka_unit_test(test_refuses_what_it_cannot_factor),
        cmocka_unit_test(test_lbfgs_converges_fast_over_z),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
