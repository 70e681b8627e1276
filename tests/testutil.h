/* Shared helpers for the cmocka tests. */
#ifndef SRM_TESTUTIL_H
#define SRM_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "srmesh.h"

/* Directory of ../shared/models, or NULL when it does not exist (tests then skip). */
const char *srm_test_models_dir(void);
/* Full path of a model file in a static buffer, or NULL when the models folder or file is
 * absent. */
const char *srm_test_model_path(const char *name);
/* A fresh temporary directory for this process (created once, removed at exit). */
const char *srm_test_tmpdir(void);
/* Path `tmpdir/name` in a static rotating buffer (8 slots). */
const char *srm_test_tmpfile(const char *name);
/* Writes `size` bytes to path; fails the test on error. */
void srm_test_write_file(const char *path, const void *data, size_t size);
/* Writes a NUL-terminated string to path. */
void srm_test_write_text(const char *path, const char *text);

/* Allocation hooks (srm_set_allocator) that make call number fail_at fail (1-based; 0: none)
 * and count the blocks still live, so a leak shows up in the very run that caused it. */
typedef struct srm_test_counting_hooks {
    size_t calls;   /* malloc and realloc calls so far */
    size_t fail_at; /* the call number that fails (1-based); 0: none */
    size_t failed;  /* calls that were made to fail */
    long live;      /* blocks allocated and not yet freed */
} srm_test_counting_hooks;
srm_allocator srm_test_counting_allocator(srm_test_counting_hooks *h);

#define SRM_ASSERT_OK(expr)                                                                        \
    do {                                                                                           \
        srm_status st_ = (expr);                                                                   \
        if (st_ != SRM_OK) fail_msg("%s returned %s", #expr, srm_status_str(st_));                 \
    } while (0)

#define SRM_ASSERT_NEAR(a, b, tol)                                                                 \
    do {                                                                                           \
        double a_ = (a), b_ = (b), t_ = (tol);                                                     \
        if (!(a_ - b_ <= t_ && b_ - a_ <= t_))                                                     \
            fail_msg("%s = %.17g, expected %s = %.17g within %g", #a, a_, #b, b_, t_);             \
    } while (0)

#endif
