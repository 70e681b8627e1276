/* Splitting a mesh into its large and its small connected components, and joining meshes, for
 * `srmesh remesh --small-components drop|keep` (issue 10: components too small for a base mesh
 * are set aside, dropped or copied unchanged into the output). */
#ifndef SRM_CLI_COMPONENTS_H
#define SRM_CLI_COMPONENTS_H

#include "srmesh.h"

typedef struct cli_component_split {
    size_t components;       /* connected components (through shared vertices) with a face */
    size_t small_components; /* of them, those with fewer than min_vertices used vertices */
    size_t small_vertices, small_faces;
} cli_component_split;

/* big gets the faces of the components with at least min_vertices used vertices, small the
 * others, each with only its used vertices, in the input's relative order (positions only).
 * Indices must be in range (a cleaned mesh). On failure both are empty. */
srm_status cli_split_components(const srm_mesh *in, size_t min_vertices, srm_mesh *big, srm_mesh *small,
                                cli_component_split *info, srm_error *err);

/* out = a's vertices and faces followed by b's (positions only). */
srm_status cli_join_meshes(const srm_mesh *a, const srm_mesh *b, srm_mesh *out, srm_error *err);

#endif
