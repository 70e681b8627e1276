/* libFuzzer harness for one mesh reader (SRM_FUZZ_FORMAT, set by fuzz/CMakeLists.txt): any
 * input must give either a valid mesh (indices in range, finite positions) or an error with a
 * message and an empty mesh; crashes, leaks, undefined behaviour and huge allocations are
 * found by the sanitizers and libFuzzer's malloc limit. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "srmesh.h"

static int finite(double v)
{
    return v - v == 0; /* false for NaN and ±Inf */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    srm_mesh mesh;
    srm_read_report report;
    srm_error err;
    memset(&err, 0, sizeof err);
    srm_status st = srm_read_mesh_memory(data, size, SRM_FUZZ_FORMAT, "fuzz", &mesh, &report, &err);
    if (st != SRM_OK) {
        if (!err.message[0] || mesh.positions || mesh.triangles || mesh.vertex_count)
            __builtin_trap();
        return 0;
    }
    for (size_t i = 0; i < 3 * mesh.face_count; i++)
        if (mesh.triangles[i] >= mesh.vertex_count) __builtin_trap();
    for (size_t i = 0; i < 3 * mesh.vertex_count; i++)
        if (!finite(mesh.positions[i])) __builtin_trap();
    if (report.has_texcoords != (mesh.texcoords != NULL)) __builtin_trap();
    if (report.has_colors != (mesh.colors != NULL)) __builtin_trap();
    srm_mesh_free(&mesh);
    return 0;
}
