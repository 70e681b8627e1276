/* Allocation hooks (srm_set_allocator) and overflow-checked array allocation. The hooks are the
 * library's only process-wide state; they are set once by the embedding application. */
#include "core.h"

#include <stdlib.h>
#include <string.h>

static void *default_malloc(size_t size, void *user)
{
    (void)user;
    return malloc(size);
}

static void *default_realloc(void *ptr, size_t size, void *user)
{
    (void)user;
    return realloc(ptr, size);
}

static void default_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}

static srm_allocator hooks = {default_malloc, default_realloc, default_free, NULL};

void srm_set_allocator(const srm_allocator *allocator)
{
    if (allocator && allocator->malloc_fn && allocator->realloc_fn && allocator->free_fn)
        hooks = *allocator;
    else
        hooks = (srm_allocator){default_malloc, default_realloc, default_free, NULL};
}

void *srm_alloc(size_t size)
{
    return hooks.malloc_fn(size ? size : 1, hooks.user);
}

void *srm_calloc(size_t count, size_t size)
{
    size_t total;
    if (!srm_mul_size(count, size, &total)) return NULL;
    void *p = srm_alloc(total);
    if (p) memset(p, 0, total ? total : 1);
    return p;
}

void *srm_alloc_array(size_t count, size_t size)
{
    size_t total;
    if (!srm_mul_size(count, size, &total)) return NULL;
    return srm_alloc(total);
}

void *srm_realloc_array(void *ptr, size_t count, size_t size)
{
    size_t total;
    if (!srm_mul_size(count, size, &total)) return NULL;
    return hooks.realloc_fn(ptr, total ? total : 1, hooks.user);
}

void srm_free(void *ptr)
{
    if (ptr) hooks.free_fn(ptr, hooks.user);
}

bool srm_mul_size(size_t a, size_t b, size_t *out)
{
    if (b != 0 && a > SIZE_MAX / b) return false;
    *out = a * b;
    return true;
}

bool srm_add_size(size_t a, size_t b, size_t *out)
{
    if (a > SIZE_MAX - b) return false;
    *out = a + b;
    return true;
}
