/* Safe cleaning of a triangle mesh (srm_mesh_clean): weld exactly coincident vertices, drop
 * degenerate and duplicate faces and unreferenced vertices, and turn a closed mesh that is
 * wound inward so that it faces outward. Each step only removes what validation (validate.c)
 * would report, keeps the relative order of what remains, and is counted in the report. */
#include "validate.h"

#include <string.h>

void srm_clean_options_default(srm_clean_options *opt)
{
    opt->weld_coincident_vertices = 0;
    opt->drop_degenerate_faces = 0;
    opt->drop_duplicate_faces = 1;
    opt->drop_unreferenced_vertices = 1;
    opt->orient_outward = 1;
}

static srm_status check_indices(const srm_mesh *m, srm_error *err)
{
    if (m->vertex_count >= UINT32_MAX || m->face_count >= UINT32_MAX / 3)
        return srm_fail(err, SRM_ERR_INVALID, "mesh too large to clean (%zu vertices, %zu faces)",
                        m->vertex_count, m->face_count);
    for (size_t i = 0; i < 3 * m->face_count; i++)
        if (m->triangles[i] >= m->vertex_count)
            return srm_fail(
                err, SRM_ERR_INVALID,
                "cannot clean: face %zu refers to vertex %u, but the mesh has only %zu vertices",
                i / 3, m->triangles[i], m->vertex_count);
    return SRM_OK;
}

/* Every vertex is replaced in the faces by the first vertex at the same position; the others
 * become unreferenced (and are dropped by the unreferenced step when it is on). */
static srm_status weld(srm_mesh *m, size_t *welded)
{
    uint32_t *rep = srm_alloc_array(m->vertex_count ? m->vertex_count : 1, sizeof *rep);
    size_t shared;
    if (!rep) return SRM_ERR_NOMEM;
    srm_status st = srm_coincident_vertices(m->positions, m->vertex_count, rep, &shared);
    if (st == SRM_OK) {
        for (size_t i = 0; i < 3 * m->face_count; i++)
            m->triangles[i] = rep[m->triangles[i]];
        for (size_t v = 0; v < m->vertex_count; v++)
            *welded += rep[v] != v;
    }
    srm_free(rep);
    return st;
}

/* Removes the faces with drop[f] != 0, keeping the order of the others. */
static void compact_faces(srm_mesh *m, const uint8_t *drop)
{
    size_t w = 0;
    for (size_t f = 0; f < m->face_count; f++) {
        if (drop[f]) continue;
        if (w != f) memmove(m->triangles + 3 * w, m->triangles + 3 * f, 3 * sizeof *m->triangles);
        w++;
    }
    m->face_count = w;
}

static size_t drop_degenerate(srm_mesh *m, uint8_t *drop)
{
    size_t n = 0;
    for (size_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = m->triangles + 3 * f;
        drop[f] = srm_face_repeats_index(t) || srm_face_has_zero_area(m->positions, t);
        n += drop[f];
    }
    if (n) compact_faces(m, drop);
    return n;
}

static srm_status drop_duplicates(srm_mesh *m, uint8_t *drop, size_t *removed)
{
    srm_status st =
        srm_mark_duplicate_faces(m->triangles, m->face_count, m->vertex_count, drop, removed);
    if (st == SRM_OK && *removed) compact_faces(m, drop);
    return st;
}

/* Removes the vertices no face uses, moving positions, texcoords and colors together. */
static srm_status drop_unreferenced(srm_mesh *m, size_t *removed)
{
    uint32_t *remap = srm_alloc_array(m->vertex_count ? m->vertex_count : 1, sizeof *remap);
    if (!remap) return SRM_ERR_NOMEM;
    for (size_t v = 0; v < m->vertex_count; v++)
        remap[v] = SRM_NONE;
    for (size_t i = 0; i < 3 * m->face_count; i++)
        remap[m->triangles[i]] = 0;
    size_t w = 0;
    for (size_t v = 0; v < m->vertex_count; v++) {
        if (remap[v] == SRM_NONE) continue;
        remap[v] = (uint32_t)w;
        if (w != v) {
            memcpy(m->positions + 3 * w, m->positions + 3 * v, 3 * sizeof *m->positions);
            if (m->texcoords)
                memcpy(m->texcoords + 2 * w, m->texcoords + 2 * v, 2 * sizeof *m->texcoords);
            if (m->colors) memcpy(m->colors + 3 * w, m->colors + 3 * v, 3);
        }
        w++;
    }
    for (size_t i = 0; i < 3 * m->face_count; i++)
        m->triangles[i] = remap[m->triangles[i]];
    *removed = m->vertex_count - w;
    m->vertex_count = w;
    srm_free(remap);
    return SRM_OK;
}

static void flip_faces(srm_mesh *m)
{
    for (size_t f = 0; f < m->face_count; f++) {
        uint32_t *t = m->triangles + 3 * f, x = t[1];
        t[1] = t[2];
        t[2] = x;
    }
}

/* Flips a closed, manifold, consistently oriented mesh with negative volume; an open or
 * defective mesh is left alone because its volume sign says nothing reliable. */
static srm_status orient(srm_mesh *m, bool allowed, srm_clean_report *rep, srm_error *err)
{
    srm_mesh_report r;
    srm_status st = srm_mesh_analyze(m, &r, err);
    if (st != SRM_OK) return st;
    rep->signed_volume_before = rep->signed_volume_after = r.signed_volume;
    if (allowed && r.manifold && r.orientation == SRM_ORIENTATION_IN) {
        flip_faces(m);
        rep->flipped = 1;
        rep->signed_volume_after = -r.signed_volume;
    }
    srm_mesh_report_free(&r);
    return SRM_OK;
}

srm_status srm_mesh_clean(srm_mesh *mesh, const srm_clean_options *opt, srm_clean_report *report,
                          srm_error *err)
{
    srm_clean_options defaults;
    srm_clean_report local;
    if (!opt) {
        srm_clean_options_default(&defaults);
        opt = &defaults;
    }
    if (!report) report = &local;
    memset(report, 0, sizeof *report);
    srm_status st = check_indices(mesh, err);
    if (st != SRM_OK) return st;
    uint8_t *drop = srm_alloc(mesh->face_count ? mesh->face_count : 1);
    if (!drop)
        return srm_fail(err, SRM_ERR_NOMEM, "out of memory cleaning a mesh of %zu faces",
                        mesh->face_count);
    if (opt->weld_coincident_vertices) st = weld(mesh, &report->welded_vertices);
    if (st == SRM_OK && opt->drop_degenerate_faces)
        report->removed_degenerate_faces = drop_degenerate(mesh, drop);
    if (st == SRM_OK && opt->drop_duplicate_faces)
        st = drop_duplicates(mesh, drop, &report->removed_duplicate_faces);
    if (st == SRM_OK && opt->drop_unreferenced_vertices)
        st = drop_unreferenced(mesh, &report->removed_unreferenced_vertices);
    srm_free(drop);
    if (st != SRM_OK)
        return srm_fail(err, st, "out of memory cleaning a mesh of %zu faces", mesh->face_count);
    return orient(mesh, opt->orient_outward != 0, report, err);
}
