/* cli_figure.h - the figure side of `busca plot`: the options that say how
 * series are drawn (--format, --legend, --legend-title, --name, --label,
 * --font-size, --no-markers, --no-grid), the format of -o, and the legend
 * entries of the series ("ρ = 0.3, α = 10^{−2}", from cli_labels, or as
 * --name and --label say). The data side (reading, --by, --where,
 * averaging) is cli_plot's. */
#ifndef BUSCA_CLI_FIGURE_H
#define BUSCA_CLI_FIGURE_H

#include <stddef.h>

#include "busca_plot.h"

enum { CLI_FIGURE_MAX_LABELS = 64, CLI_FIGURE_MAX_NAMES = 16 };

/* --label COLUMN=VALUE=TEXT, or --name COLUMN=TEXT (value NULL). */
typedef struct cli_figure_rule {
  char column[128], value[128];
  const char *text;
  int used;
} cli_figure_rule;

typedef struct cli_figure_opts {
  cli_figure_rule labels[CLI_FIGURE_MAX_LABELS], names[CLI_FIGURE_MAX_NAMES];
  int n_labels, n_names;
  const char *format; /* --format, else from -o */
} cli_figure_opts;

/* If argv[*i] is one of the options above: parses it into f / def,
 * advances *i past its value, returns 1; 0 if it is another argument; -1
 * after reporting a bad or missing value. */
int cli_figure_option(const char *command, int argc, char **argv, int *i, cli_figure_opts *f,
                      busca_plot_def *def);

/* After parsing: def->format from --format or the extension of out (SVG
 * for "-", a device or a FIFO without one); --name and --label name --by
 * columns. 0 after reporting. */
int cli_figure_check(const char *command, const cli_figure_opts *f, busca_plot_def *def,
                     const char *out, const char *const *by, int n_by);

/* The legend entry of a series whose --by columns have these values
 * (malloc'd; NULL without memory). --label values match as --where values
 * do (busca_filter). Marks the --label rules used. */
char *cli_figure_label(cli_figure_opts *f, const char *const *by, const char *const *values,
                       int n_by);

/* Every --label matched a series; 0 after reporting the first that did not. */
int cli_figure_labels_used(const char *command, const cli_figure_opts *f);

/* The default axis label of a column: its description, else its name. */
const char *cli_figure_axis_label(const char *column);

/* The help of the figure and legend options. */
void cli_figure_usage(void);

#endif
