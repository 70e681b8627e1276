#include "testutil.h"

#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char tmpdir[256];

const char *srm_test_models_dir(void)
{
    const char *dir = getenv("SRM_MODELS_DIR");
    struct stat st;
    if (!dir || stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) return NULL;
    return dir;
}

const char *srm_test_model_path(const char *name)
{
    static char path[1024];
    const char *dir = srm_test_models_dir();
    struct stat st;
    if (!dir) return NULL;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (stat(path, &st) != 0) return NULL;
    return path;
}

static void remove_tmpdir(void)
{
    DIR *d = opendir(tmpdir);
    if (!d) return;
    struct dirent *e;
    char path[1024];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(path, sizeof path, "%s/%s", tmpdir, e->d_name);
        unlink(path);
    }
    closedir(d);
    rmdir(tmpdir);
}

const char *srm_test_tmpdir(void)
{
    if (!tmpdir[0]) {
        const char *base = getenv("TMPDIR");
        snprintf(tmpdir, sizeof tmpdir, "%s/srmtest.XXXXXX", base ? base : "/tmp");
        if (!mkdtemp(tmpdir)) fail_msg("mkdtemp failed");
        atexit(remove_tmpdir);
    }
    return tmpdir;
}

const char *srm_test_tmpfile(const char *name)
{
    static char bufs[8][1024];
    static int slot;
    char *buf = bufs[slot++ & 7];
    snprintf(buf, 1024, "%s/%s", srm_test_tmpdir(), name);
    return buf;
}

void srm_test_write_file(const char *path, const void *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f) fail_msg("cannot create %s", path);
    if (size && fwrite(data, 1, size, f) != size) fail_msg("cannot write %s", path);
    fclose(f);
}

void srm_test_write_text(const char *path, const char *text)
{
    srm_test_write_file(path, text, strlen(text));
}

static bool should_fail(srm_test_counting_hooks *h)
{
    h->calls++;
    if (h->fail_at && h->calls == h->fail_at) {
        h->failed++;
        return true;
    }
    return false;
}

static void *hook_malloc(size_t size, void *user)
{
    srm_test_counting_hooks *h = user;
    if (should_fail(h)) return NULL;
    void *p = malloc(size);
    if (p) h->live++;
    return p;
}

static void *hook_realloc(void *ptr, size_t size, void *user)
{
    srm_test_counting_hooks *h = user;
    if (should_fail(h)) return NULL;
    void *p = realloc(ptr, size);
    if (p && !ptr) h->live++;
    return p;
}

static void hook_free(void *ptr, void *user)
{
    srm_test_counting_hooks *h = user;
    if (ptr) h->live--;
    free(ptr);
}

srm_allocator srm_test_counting_allocator(srm_test_counting_hooks *h)
{
    return (srm_allocator){hook_malloc, hook_realloc, hook_free, h};
}
