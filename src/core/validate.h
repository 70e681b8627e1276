/* Defect predicates shared by validation (validate.c) and cleaning (clean.c), and the small
 * geometry of the flip tests (metric, unfolding, snapping): face normals, point distances. Not
 * installed. */
#ifndef SRM_VALIDATE_H
#define SRM_VALIDATE_H

#include "core.h"

#include <math.h>

/* True when the face repeats a vertex index. Indices must be in range. */
static inline bool srm_face_repeats_index(const uint32_t *t)
{
    return t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
}

/* Distance between two points of R^3. */
static inline double srm_distance3(const double *a, const double *b)
{
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* The face's normal, not normalized (its length is twice the area; CCW is positive). */
void srm_face_normal(const double *positions, const uint32_t *t, double n[3]);
/* The surface area of m, the sum of its faces' areas. */
double srm_mesh_area(const srm_mesh *m);
/* How well face t of (positions, ·) agrees with the surface of `input` under its vertices:
 * the sum of the cosines between its normal and the normals of input->triangles face[v] of
 * its vertices v (face[v] == SRM_NONE: not counted). Negative: the face is turned over. */
double srm_face_agreement(const double *positions, const uint32_t *t, const srm_mesh *input,
                          const uint32_t *face);
/* The unit normal of each face of m (3 per face; zero for a degenerate face), and the same
 * agreement for a face with corners t and normal n (srm_face_normal) given those of the input's
 * faces: for callers that judge many faces against one input (srm_face_agreement is this with
 * the normals found on the fly). */
void srm_face_unit_normals(const srm_mesh *m, double *unit_normals);
double srm_normal_agreement(const double n[3], const uint32_t *t, const double *unit_normals,
                            const uint32_t *face);

/* True when the face's area is zero up to SRM_DEGENERATE_TOLERANCE (see srmesh.h); false
 * when a corner is not finite. Indices must be in range and distinct. */
bool srm_face_has_zero_area(const double *positions, const uint32_t *t);

/* Marks (dup[f] = 1) every in-range face whose vertex set equals that of an earlier face;
 * faces with an out-of-range index are never marked. Returns the number marked in *count. */
srm_status srm_mark_duplicate_faces(const uint32_t *triangles, size_t face_count,
                                    size_t vertex_count, uint8_t *dup, size_t *count);

/* rep[v] = the smallest index of a vertex with exactly the same (finite) position as v, or v
 * itself (also for non-finite positions); *count = the vertices whose position repeats that of
 * an earlier vertex (rep[v] != v), i.e. what welding would remove. -0.0 and +0.0 are the same
 * coordinate. Expected O(n) (hashing). */
srm_status srm_coincident_vertices(const double *positions, size_t vertex_count, uint32_t *rep,
                                   size_t *count);

#endif
