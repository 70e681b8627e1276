/* Internal pieces of the built-in models (procedural.c, procedural_genus.c). Not installed. */
#ifndef SRM_PROCEDURAL_H
#define SRM_PROCEDURAL_H

#include "core.h"

/* Splits every triangle 1-to-4 at its edge midpoints. With loop = true the positions follow
 * Loop's subdivision rules (Loop 1987; closed meshes only), so repeated splits converge to a
 * smooth surface; otherwise old vertices stay and new ones are the edge midpoints. The mesh
 * must be manifold and consistently oriented; orientation is kept. */
srm_status srm_subdivide(srm_mesh *mesh, bool loop, srm_error *err);

/* Closed genus-G surface: a plate with G holes in a row, smoothed by `levels` Loop steps. */
srm_status srm_procedural_genus(long genus, long levels, srm_mesh *mesh, srm_error *err);

/* The largest number of triangles a built-in model may have. */
#define SRM_PROCEDURAL_MAX_FACES ((size_t)1 << 23)

#endif
