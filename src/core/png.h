/* PNG output (stb_image_write), written atomically. */
#ifndef SRM_PNG_H
#define SRM_PNG_H

#include "core.h"

/* Writes an 8-bit RGB image (3 bytes per pixel, rows top to bottom). */
srm_status srm_png_write(const char *path, int width, int height, const uint8_t *rgb, srm_error *err);

#endif
