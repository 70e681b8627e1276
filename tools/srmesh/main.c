/* srmesh: command-line front end of libsrmesh. `srmesh <command> [options]`. */
#include "cli.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const cli_command commands[] = {
    {"convert", "convert a mesh between OBJ, OFF, PLY and STL", cmd_convert},
    {"render", "draw a mesh into a PNG picture", cmd_render},
    {"compare", "surface distance between two meshes (Metro-style)", cmd_compare},
    {"quality", "triangle roundness, area and valence statistics", cmd_quality},
    {"info", "counts, topology, orientation and validation findings of a mesh", cmd_info},
    {"smooth", "implicit mean-curvature flow of a mesh (unit-diagonal time)", cmd_smooth},
    {"exaggerate", "exaggerated mesh (1 + a) X - a X_a of the anisotropic extension", cmd_exaggerate},
    {"chartify", "Voronoi tiles and the base mesh dual to them (paper §2)", cmd_chartify},
    {"remesh", "turn a mesh into a semi-regular mesh (the whole pipeline)", cmd_remesh},
    {"parameterize", "chartify and initially parameterize a mesh, textured OBJ (paper §4.1)", cmd_parameterize},
    /* CLI_COMMAND_TABLE */
};
static const size_t command_count = sizeof commands / sizeof commands[0];

static void print_help(FILE *f)
{
    fprintf(f, "usage: srmesh <command> [options]\n"
               "       srmesh <command> --help\n"
               "       srmesh --version\n\n"
               "Turns irregular triangle meshes into semi-regular meshes.\n\ncommands:\n");
    for (size_t i = 0; i < command_count; i++)
        fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\nExit codes: 0 success, 1 bad input or failure, 2 bad usage.\n");
    fprintf(f, "\nWherever a MESH file is accepted, a built-in model can be given instead:\n%s",
            srm_procedural_help());
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_help(stderr);
        return EXIT_USAGE;
    }
    const char *name = argv[1];
    if (!strcmp(name, "--help") || !strcmp(name, "-h") || !strcmp(name, "help")) {
        print_help(stdout);
        return EXIT_OK;
    }
    if (!strcmp(name, "--version") || !strcmp(name, "-V")) {
        printf("srmesh %s\n", SRM_VERSION_STRING);
        return EXIT_OK;
    }
    for (size_t i = 0; i < command_count; i++)
        if (!strcmp(name, commands[i].name)) return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "srmesh: unknown command '%s' (see 'srmesh --help')\n", name);
    return EXIT_USAGE;
}
