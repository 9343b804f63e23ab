/* cli_spacetime.h - the space-time options that busca run, busca sumo and
 * busca fcd share: --spacetime FILE (.png, .svg or .pdf: a figure with
 * axes and a colour key), --spacetime-scale auto|raw|C|CxS (cells x steps
 * per pixel; raw = the exact image, one pixel per cell and step, PNG only,
 * no axes) and --spacetime-bin auto|priority|mean. */
#ifndef BUSCA_CLI_SPACETIME_H
#define BUSCA_CLI_SPACETIME_H

#include "busca_measure.h"
#include "busca_plot.h"
#include "busca_status.h"

typedef struct cli_spacetime {
  const char *path; /* --spacetime; NULL: none */
  int raw;          /* --spacetime-scale raw */
  busca_plot_spacetime_def def;
} cli_spacetime;

void cli_spacetime_init(cli_spacetime *s);

/* If argv[*i] is --spacetime, --spacetime-scale or --spacetime-bin: parses
 * it, advances *i past its value and returns 1; 0 if it is another
 * argument; -1 after reporting a bad or missing value. */
int cli_spacetime_option(const char *command, int argc, char **argv, int *i, cli_spacetime *s);

/* 1 if argv[i] is one of these options and takes the next argument. */
int cli_spacetime_takes_value(const char *arg);

/* After parsing: the format from the path's extension (PNG for "-", a
 * device or a FIFO without one; raw needs a PNG); 0 after reporting. */
int cli_spacetime_check(const char *command, cli_spacetime *s);

/* The help lines of the three options. */
void cli_spacetime_usage(const char *what);

/* A title naming the model and the road's parameters: "PREFIX: L = 500,
 * N = 1, ρ = 0.2, f_{B} = 1, α = 0.01" (and c, d, T_wait when not the
 * defaults). */
void cli_spacetime_title(const char *prefix, const busca_road_def *road, char *buf, size_t size);

/* Writes the diagram of st to s->path with this title; passengers: the
 * data have waiting passengers (FCD has none). */
busca_status cli_spacetime_write(const cli_spacetime *s, const busca_spacetime *st,
                                 const char *title, int passengers, busca_diag *diag);

#endif
