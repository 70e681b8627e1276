/* A tiny 5x7 bitmap font (printable ASCII) drawn into RGB buffers: labels of rendered
 * pictures (colour-bar scales, valence legends, histogram axes). Glyphs are drawn on a 6x9
 * cell (one column of spacing, two rows of line gap), each font pixel a scale x scale block. */
#ifndef SRM_FONT_H
#define SRM_FONT_H

#include <stdint.h>

#define SRM_FONT_GLYPH_W 5
#define SRM_FONT_GLYPH_H 7
#define SRM_FONT_ADVANCE 6 /* horizontal cell size in font pixels */
#define SRM_FONT_LINE 9    /* vertical cell size in font pixels */

/* Rows of the glyph of character c (bit 4 = leftmost column), or NULL when c has no glyph
 * (outside printable ASCII 32..126). */
const uint8_t *srm_font_glyph(char c);

/* Width and height in pixels of text drawn at scale (multi-line text: '\n' breaks lines;
 * the trailing spacing column of the last glyph is not counted). */
int srm_font_text_width(const char *text, int scale);
int srm_font_text_height(const char *text, int scale);

/* Draws text with its top-left corner at (x, y) into an RGB buffer of width x height pixels
 * (3 bytes per pixel, rows top to bottom), clipping to the buffer. Characters without a glyph
 * are drawn as '?'. scale < 1 is treated as 1. */
void srm_font_draw(uint8_t *rgb, int width, int height, int x, int y, const char *text,
                   int scale, const uint8_t color[3]);

#endif
