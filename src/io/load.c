/* srm_load_mesh: what every command accepts as its input mesh, a file path or a built-in
 * model spec "@name[:params]" (see srm_procedural). */
#include "io.h"

#include <string.h>

srm_status srm_load_mesh(const char *spec, srm_mesh *mesh, srm_read_report *report,
                         srm_error *err)
{
    if (report) memset(report, 0, sizeof *report);
    if (spec && spec[0] == '@') {
        srm_status st = srm_procedural(spec, mesh, err);
        if (st == SRM_OK && report) {
            report->has_texcoords = mesh->texcoords != NULL;
            report->has_colors = mesh->colors != NULL;
        }
        return st;
    }
    return srm_read_mesh(spec, mesh, report, err);
}
