/* A fixed preconditioner for L-BFGS (beyond the paper; DESIGN §5.5): the sparse factorization
 * P H Pᵀ = L D Lᵀ of a symmetric positive definite approximation H = Σ_g Σ_{u,v ∈ g} a_u · a_v
 * + β I of the objective's Hessian at the starting point (param.h), used as the change of
 * variables
 * y = y0 + Pᵀ L⁻ᵀ D^{−½} z. In z the Hessian is about the identity, so L-BFGS, whose iteration
 * count grows with the condition number, needs fewer iterations on a bilaplacian-like energy;
 * the gradient is ∇_z = D^{−½} L⁻¹ P ∇_y.
 *
 * The matrices are small (a few hundred variables) and factored once per region, so the fixed
 * costs of a general sparse package would dominate: H is assembled here, ordered by AMD
 * (libamd), and factored by the up-looking algorithm — row k of L solves
 * L(0:k, 0:k) D l = H(0:k, k) over the nonzeros that the elimination tree reaches from the
 * pattern of H(:, k). Plain C loops in a fixed order: the result does not depend on threads. */
#include "param.h"

#include <amd.h>
#include <math.h>
#include <string.h>

void srm_precond_free(srm_precond *pc)
{
    if (!pc) return;
    srm_free(pc->perm);
    srm_free(pc->col);
    srm_free(pc->row);
    srm_free(pc->val);
    srm_free(pc->scale);
    srm_free(pc->work);
    memset(pc, 0, sizeof *pc);
}

/* A symmetric matrix by columns, the entries on and above the diagonal (any order). */
typedef struct upper {
    uint32_t n;
    uint32_t *start; /* n + 1 */
    uint32_t *row;
    double *val;
} upper;

static void upper_free(upper *u)
{
    srm_free(u->start);
    srm_free(u->row);
    srm_free(u->val);
    memset(u, 0, sizeof *u);
}

/* An entry of A seen from its variable: its group and its values. */
typedef struct entry_ref {
    size_t group;
    const double *value;
} entry_ref;

static double dot(const double *a, const double *b, unsigned n)
{
    double s = 0.0;
    for (unsigned k = 0; k < n; k++)
        s += a[k] * b[k];
    return s;
}

/* Room for at least `need` entries in h's rows and values (doubling). */
static bool grow(upper *h, size_t *capacity, size_t need)
{
    size_t cap = 2 * *capacity > need ? 2 * *capacity : need;
    uint32_t *row = srm_realloc_array(h->row, cap, sizeof *row);
    if (!row) return false;
    h->row = row;
    double *val = srm_realloc_array(h->val, cap, sizeof *val);
    if (!val) return false;
    h->val = val;
    *capacity = cap;
    return true;
}

/* H = Σ_g Σ_{u, v ∈ g} a_u · a_v + β I: column v sums over the groups holding v, for u ≤ v, in
 * a dense scatter (acc, mark) of n entries. */
static bool assemble(const srm_precond_rows *a, double damping, upper *h)
{
    uint32_t n = a->n;
    const unsigned wd = a->width;
    size_t nnz = a->start[a->count], capacity = 16 * (size_t)n; /* grown as needed */
    memset(h, 0, sizeof *h);
    uint32_t *vstart = srm_calloc((size_t)n + 1, sizeof *vstart);
    entry_ref *vref = srm_alloc_array(nnz ? nnz : 1, sizeof *vref);
    double *acc = srm_calloc(n, sizeof *acc);
    uint32_t *mark = srm_alloc_array(n, sizeof *mark), *list = srm_alloc_array(n, sizeof *list);
    bool ok = vstart && vref && acc && mark && list;
    double trace = 0.0;
    for (size_t g = 0; ok && g < a->count; g++) {
        for (size_t e = a->start[g]; e < a->start[g + 1]; e++) {
            vstart[a->var[e] + 1]++;
            trace += dot(a->value + wd * e, a->value + wd * e, wd);
        }
    }
    if (ok) {
        for (uint32_t v = 0; v < n; v++)
            vstart[v + 1] += vstart[v];
        for (size_t g = 0; g < a->count; g++) /* the entries of each variable, by group */
            for (size_t e = a->start[g]; e < a->start[g + 1]; e++)
                vref[vstart[a->var[e]]++] = (entry_ref){g, a->value + wd * e};
        for (uint32_t v = n; v > 0; v--)
            vstart[v] = vstart[v - 1];
        vstart[0] = 0;
        h->n = n;
        h->start = srm_alloc_array((size_t)n + 1, sizeof *h->start);
        h->row = srm_alloc_array(capacity, sizeof *h->row);
        h->val = srm_alloc_array(capacity, sizeof *h->val);
        ok = h->start && h->row && h->val;
    }
    if (ok) {
        const double beta = damping * (trace > 0.0 ? trace / n : 1.0);
        for (uint32_t v = 0; v < n; v++)
            mark[v] = SRM_NONE;
        uint32_t k = 0;
        for (uint32_t v = 0; v < n; v++) {
            uint32_t len = 0;
            mark[v] = v, acc[v] = beta, list[len++] = v;
            for (uint32_t q = vstart[v]; q < vstart[v + 1]; q++) {
                const entry_ref *ref = &vref[q];
                for (size_t f = a->start[ref->group]; f < a->start[ref->group + 1]; f++) {
                    uint32_t u = a->var[f];
                    if (u > v) continue;
                    if (mark[u] != v) mark[u] = v, acc[u] = 0.0, list[len++] = u;
                    acc[u] += dot(ref->value, a->value + wd * f, wd);
                }
            }
            if (k + (size_t)len > capacity && !(ok = grow(h, &capacity, k + (size_t)len))) break;
            h->start[v] = k;
            for (uint32_t i = 0; i < len; i++)
                h->row[k] = list[i], h->val[k++] = acc[list[i]];
        }
        if (ok) h->start[n] = k;
    }
    srm_free(vstart);
    srm_free(vref);
    srm_free(acc);
    srm_free(mark);
    srm_free(list);
    if (!ok) upper_free(h);
    return ok;
}

/* B = P H Pᵀ (row k of B is variable perm[k]), on and above the diagonal; the diagonal
 * separately. Counting sort by the new column. */
static bool permute(const upper *h, const uint32_t *inverse, upper *b, double *diag)
{
    uint32_t n = h->n;
    memset(b, 0, sizeof *b);
    b->n = n;
    b->start = srm_calloc((size_t)n + 1, sizeof *b->start);
    b->row = srm_alloc_array(h->start[n] ? h->start[n] : 1, sizeof *b->row);
    b->val = srm_alloc_array(h->start[n] ? h->start[n] : 1, sizeof *b->val);
    if (!b->start || !b->row || !b->val) {
        upper_free(b);
        return false;
    }
    for (uint32_t v = 0; v < n; v++)
        for (uint32_t e = h->start[v]; e < h->start[v + 1]; e++) {
            uint32_t i = inverse[h->row[e]], j = inverse[v];
            if (i != j) b->start[(i > j ? i : j) + 1]++;
        }
    for (uint32_t k = 0; k < n; k++)
        b->start[k + 1] += b->start[k];
    for (uint32_t v = 0; v < n; v++)
        for (uint32_t e = h->start[v]; e < h->start[v + 1]; e++) {
            uint32_t i = inverse[h->row[e]], j = inverse[v];
            if (i == j) {
                diag[i] = h->val[e];
                continue;
            }
            uint32_t col = i > j ? i : j, slot = b->start[col]++;
            b->row[slot] = i > j ? j : i;
            b->val[slot] = h->val[e];
        }
    for (uint32_t k = n; k > 0; k--)
        b->start[k] = b->start[k - 1];
    b->start[0] = 0;
    return true;
}

/* The elimination tree (parent) and the count of each column of L below the diagonal. */
static void symbolic(const upper *b, uint32_t *parent, uint32_t *count, uint32_t *flag)
{
    for (uint32_t k = 0; k < b->n; k++) {
        parent[k] = SRM_NONE;
        flag[k] = k;
        count[k] = 0;
        for (uint32_t e = b->start[k]; e < b->start[k + 1]; e++)
            for (uint32_t i = b->row[e]; flag[i] != k; i = parent[i]) {
                if (parent[i] == SRM_NONE) parent[i] = k;
                count[i]++; /* L(k, i) ≠ 0 */
                flag[i] = k;
            }
    }
}

typedef struct factor_work {
    uint32_t *parent, *count, *flag, *pattern;
    double *x;
    double *val; /* L in double precision while it is computed */
} factor_work;

/* Row by row: the sparse triangular solve for row k of L over the nonzeros of the
 * elimination tree's reach (in topological order), then its diagonal. False when a pivot is
 * not positive. */
static bool numeric(const upper *b, const double *diag, srm_precond *pc, factor_work *w)
{
    uint32_t n = b->n;
    double *d = pc->scale; /* D first, D^{−½} at the end */
    for (uint32_t k = 0; k < n; k++)
        w->count[k] = 0;
    for (uint32_t k = 0; k < n; k++) {
        uint32_t top = n;
        w->flag[k] = k;
        for (uint32_t e = b->start[k]; e < b->start[k + 1]; e++) {
            uint32_t i = b->row[e], len = 0;
            w->x[i] += b->val[e];
            for (; w->flag[i] != k; i = w->parent[i]) {
                w->pattern[len++] = i;
                w->flag[i] = k;
            }
            while (len > 0)
                w->pattern[--top] = w->pattern[--len];
        }
        double dk = diag[k];
        for (; top < n; top++) {
            uint32_t i = w->pattern[top];
            double xi = w->x[i];
            w->x[i] = 0.0;
            uint32_t end = pc->col[i] + w->count[i];
            for (uint32_t e = pc->col[i]; e < end; e++)
                w->x[pc->row[e]] -= w->val[e] * xi;
            double lki = xi / d[i];
            dk -= lki * xi;
            pc->row[end] = k;
            w->val[end] = lki;
            w->count[i]++;
        }
        if (!(dk > 0.0) || !isfinite(dk)) return false;
        d[k] = dk;
    }
    for (uint32_t k = 0; k < n; k++)
        d[k] = 1.0 / sqrt(d[k]);
    return true;
}

/* SRM_ERR_NOMEM, or SRM_ERR_NUMERIC for a pivot that is not positive. */
static srm_status factor(srm_precond *pc, const upper *h, const int *order)
{
    uint32_t n = h->n;
    upper b;
    factor_work w;
    memset(&b, 0, sizeof b);
    memset(&w, 0, sizeof w);
    w.parent = srm_alloc_array(n, sizeof *w.parent);
    w.count = srm_alloc_array(n, sizeof *w.count);
    w.flag = srm_alloc_array(n, sizeof *w.flag);
    w.pattern = srm_alloc_array(n, sizeof *w.pattern);
    w.x = srm_calloc(n, sizeof *w.x);
    double *diag = srm_alloc_array(n, sizeof *diag);
    pc->n = n;
    pc->perm = srm_alloc_array(n, sizeof *pc->perm);
    pc->col = srm_alloc_array((size_t)n + 1, sizeof *pc->col);
    pc->scale = srm_alloc_array(n, sizeof *pc->scale);
    pc->work = srm_alloc_array(n, 2 * sizeof *pc->work);
    srm_status st = SRM_OK;
    bool ok = w.parent && w.count && w.flag && w.pattern && w.x && diag && pc->perm && pc->col &&
              pc->scale && pc->work;
    if (ok) {
        for (uint32_t k = 0; k < n; k++)
            pc->perm[k] = (uint32_t)order[k], w.flag[order[k]] = k; /* flag: the inverse */
        ok = permute(h, w.flag, &b, diag);
    }
    if (ok) {
        symbolic(&b, w.parent, w.count, w.flag);
        pc->col[0] = 0;
        for (uint32_t k = 0; k < n; k++)
            pc->col[k + 1] = pc->col[k] + w.count[k];
        pc->row = srm_alloc_array(pc->col[n] ? pc->col[n] : 1, sizeof *pc->row);
        pc->val = srm_alloc_array(pc->col[n] ? pc->col[n] : 1, sizeof *pc->val);
        w.val = srm_alloc_array(pc->col[n] ? pc->col[n] : 1, sizeof *w.val);
        ok = pc->row && pc->val && w.val;
        if (ok && !numeric(&b, diag, pc, &w)) st = SRM_ERR_NUMERIC;
        for (uint32_t e = 0; ok && st == SRM_OK && e < pc->col[n]; e++)
            pc->val[e] = (float)w.val[e];
    }
    upper_free(&b);
    srm_free(w.parent);
    srm_free(w.count);
    srm_free(w.flag);
    srm_free(w.pattern);
    srm_free(w.x);
    srm_free(w.val);
    srm_free(diag);
    return ok ? st : SRM_ERR_NOMEM;
}

srm_status srm_precond_factor(srm_precond *pc, const srm_precond_rows *a, double damping)
{
    memset(pc, 0, sizeof *pc);
    if (a->n == 0 || a->n > INT32_MAX) return SRM_ERR_INVALID;
    upper h;
    if (!assemble(a, damping, &h)) return SRM_ERR_NOMEM;
    int *order = srm_alloc_array(a->n, sizeof *order);
    srm_status st = SRM_ERR_NOMEM;
    if (order) {
        int amd = amd_order((int)a->n, (const int *)h.start, (const int *)h.row, order, NULL, NULL);
        st = amd >= AMD_OK ? factor(pc, &h, order)
                           : amd == AMD_OUT_OF_MEMORY ? SRM_ERR_NOMEM : SRM_ERR_INVALID;
    }
    srm_free(order);
    upper_free(&h);
    if (st != SRM_OK) srm_precond_free(pc);
    return st;
}

/* Both coordinates in one pass over L: work holds the pairs (2 per point). */
void srm_precond_to_y(const srm_precond *pc, const double *y0, const double *z, double *y)
{
    double *w = pc->work;
    const uint32_t n = pc->n;
    for (uint32_t k = 0; k < n; k++) {
        w[2 * k] = pc->scale[k] * z[2 * k];
        w[2 * k + 1] = pc->scale[k] * z[2 * k + 1];
    }
    for (uint32_t j = n; j-- > 0;) { /* Lᵀ w = D^{−½} z */
        double s0 = w[2 * j], s1 = w[2 * j + 1];
        for (uint32_t e = pc->col[j]; e < pc->col[j + 1]; e++) {
            const double l = pc->val[e], *wi = w + 2 * pc->row[e];
            s0 -= l * wi[0];
            s1 -= l * wi[1];
        }
        w[2 * j] = s0, w[2 * j + 1] = s1;
    }
    for (uint32_t k = 0; k < n; k++) {
        size_t i = 2 * (size_t)pc->perm[k];
        y[i] = y0[i] + w[2 * k];
        y[i + 1] = y0[i + 1] + w[2 * k + 1];
    }
}

void srm_precond_gradient(const srm_precond *pc, const double *gy, double *gz)
{
    const uint32_t n = pc->n;
    for (uint32_t k = 0; k < n; k++) {
        gz[2 * k] = gy[2 * (size_t)pc->perm[k]];
        gz[2 * k + 1] = gy[2 * (size_t)pc->perm[k] + 1];
    }
    for (uint32_t j = 0; j < n; j++) { /* L gz = P gy */
        const double g0 = gz[2 * j], g1 = gz[2 * j + 1];
        for (uint32_t e = pc->col[j]; e < pc->col[j + 1]; e++) {
            const double l = pc->val[e];
            double *gi = gz + 2 * pc->row[e];
            gi[0] -= l * g0;
            gi[1] -= l * g1;
        }
    }
    for (uint32_t k = 0; k < n; k++) {
        gz[2 * k] *= pc->scale[k];
        gz[2 * k + 1] *= pc->scale[k];
    }
}
