/* Shared pieces of the srmesh command-line tool: the subcommand table, exit codes, and
 * helpers for messages and loading meshes. */
#ifndef SRM_CLI_H
#define SRM_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "srmesh.h"

enum { EXIT_OK = 0, EXIT_FAILURE_INPUT = 1, EXIT_USAGE = 2 };

typedef struct cli_command {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv); /* argv[0] is the command name */
} cli_command;

/* One entry point per subcommand, each in its own cmd_NAME.c. */
int cmd_convert(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_quality(int argc, char **argv);
int cmd_info(int argc, char **argv);
int cmd_smooth(int argc, char **argv);
int cmd_exaggerate(int argc, char **argv);
int cmd_chartify(int argc, char **argv);
int cmd_remesh(int argc, char **argv);
int cmd_parameterize(int argc, char **argv);
/* CLI_COMMAND_DECLARATIONS */

/* "srmesh CMD: message" on stderr. */
void cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Prints a library error (its message, or the status name) on stderr. */
void cli_report(const char *cmd, srm_status st, const srm_error *err);
/* The same, naming the input file first unless the message already starts with it. */
void cli_report_file(const char *cmd, const char *path, srm_status st, const srm_error *err);
/* Prints the usage error and a hint to --help; returns EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Parses a whole decimal integer / finite double, false when the text is not one. */
bool cli_parse_long(const char *text, long min, long max, long *out);
bool cli_parse_double(const char *text, double *out);

/* Writes a JSON string literal (quoted and escaped). */
void cli_json_string(FILE *f, const char *s);

/* True when progress should be shown (stderr is a terminal and not --quiet). */
bool cli_stderr_is_tty(void);

/* Writes `mesh` with a colour per tile (label[v]: tile = base vertex, other values grey): a
 * greedy colouring of the base mesh's vertex graph, so neighbouring tiles differ. */
srm_status cli_write_tiles(const char *path, const srm_mesh *mesh, const srm_mesh *base,
                           const uint32_t *label, srm_error *err);

#endif
