/* PNG output through stb_image_write's callback interface into an atomic file. */
#include "png.h"

#include "atomic.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#define STBI_WRITE_NO_STDIO
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_MALLOC(sz) srm_alloc(sz)
#define STBIW_REALLOC(p, newsz) srm_realloc_array(p, newsz, 1)
#define STBIW_FREE(p) srm_free(p)
#include <stb_image_write.h>
/* No diagnostic pop: unused-function warnings for stb's static functions fire at the end of
 * the translation unit. */

static void write_chunk(void *context, void *data, int size)
{
    srm_atomic_file *af = context;
    if (size > 0) fwrite(data, 1, (size_t)size, af->fp);
}

srm_status srm_png_write(const char *path, int width, int height, const uint8_t *rgb, srm_error *err)
{
    if (width <= 0 || height <= 0 || width > 1 << 15 || height > 1 << 15)
        return srm_fail(err, SRM_ERR_INVALID, "%s: image size %dx%d is out of range", path, width, height);
    srm_atomic_file af;
    srm_status st = srm_atomic_begin(&af, path, err);
    if (st != SRM_OK) return st;
    if (!stbi_write_png_to_func(write_chunk, &af, width, height, 3, rgb, width * 3)) {
        srm_atomic_abort(&af);
        return srm_fail_at(err, SRM_ERR_IO, path, 0, -1, "%s: PNG encoding failed", path);
    }
    return srm_atomic_commit(&af, err);
}
