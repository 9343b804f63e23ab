/* cli.h - the busca command's shared pieces: parameter flags from the
 * parameter table, error reporting, progress on a terminal. The command
 * uses only the modules' public headers. */
#ifndef BUSCA_CLI_H
#define BUSCA_CLI_H

#include <signal.h>
#include <stdio.h>
#include <stdint.h>

#include "busca_params.h"
#include "busca_run.h"
#include "busca_status.h"

/* Prints "busca <command>: <message>" on stderr (one line). */
void cli_error(const char *command, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* If argv[*i] is a parameter flag ("--density 0.3" or "--density=0.3"),
 * sets it, advances *i past its value and returns 1; 0 if it is not one;
 * -1 after reporting an error (bad value, missing value). */
int cli_param_flag(const char *command, int argc, char **argv, int *i, busca_params *p);

/* Value of option argv[*i] ("--opt VALUE" or "--opt=VALUE") if its name is
 * `name`: returns the value and advances *i; NULL if argv[*i] is another
 * option; reports and sets *bad when the value is missing. */
const char *cli_option(const char *command, int argc, char **argv, int *i, const char *name,
                       int *bad);

/* Parses a finite number; reports ("bad value 'x' for NAME: allowed is a
 * number") and returns 0 on error. */
int cli_number(const char *command, const char *name, const char *text, double *out);

/* Parses a whole decimal integer in [min, max]; reports and returns 0 on error. */
int cli_integer(const char *command, const char *name, const char *text, int64_t min,
                int64_t max, int64_t *out);

/* An unknown option of `command` ("run", "sweep", "bench", "net", "plot",
 * "analyze", "sumo", "sumo -c", "fcd"): "busca run: unknown option
 * '--densty': did you mean --density? (see busca run --help)". The
 * suggestion is the command's option (or parameter flag) nearest to what was
 * typed (edit distance over the name without "=value", '_' read as '-'),
 * when it is near and unique; cli_suggest_flag returns it (NULL: none). */
void cli_unknown_option(const char *command, const char *arg);
const char *cli_suggest_flag(const char *command, const char *arg);

/* Prints the exit status convention shared by every command, for --help. */
void cli_print_exit_status(FILE *fp);

/* Prints every parameter flag with its help and default, for --help. */
void cli_print_param_flags(void);

/* Progress on stderr, only when stderr is a terminal, at most ~5 per second. */
typedef struct cli_progress {
  int enabled;
  double start, last;
} cli_progress;
void cli_progress_init(cli_progress *p);
void cli_progress_update(cli_progress *p, const char *what, double done, double total);
void cli_progress_done(cli_progress *p);

double cli_now(void);

/* Replaces this process by `program` from this program's own directory,
 * running `program argv[0] argv[1] ...` (argv[0] the command name): how
 * `busca`, which does not link SUMO (its start-up stays a few ms instead
 * of loading libsumo's ~200 libraries), hands `busca sumo` to busca-sumo.
 * Returns (exit code 1) only when that failed, after reporting. */
int cli_exec_sibling(const char *command, const char *program, int argc, char **argv);

/* SIGINT / SIGTERM during a long run: cli_signals_catch installs a handler
 * that stores the signal in cli_stop_signal (0 until then) and restores the
 * default action, so that a second Ctrl-C stops at once; the command stops
 * cleanly at its next check. cli_signals_restore puts the old handlers back. */
extern volatile sig_atomic_t cli_stop_signal;
void cli_signals_catch(void);
void cli_signals_restore(void);

/* The commands. */
int cli_run_main(int argc, char **argv);
int cli_bench_main(int argc, char **argv);
int cli_net_main(int argc, char **argv);
int cli_plot_main(int argc, char **argv);
int cli_analyze_main(int argc, char **argv);
int cli_sumo_main(int argc, char **argv);
int cli_fcd_main(int argc, char **argv);
int cli_merge_main(int argc, char **argv);

/* `busca sumo -c SCENARIO.sumocfg` / `--net ...` (cli_netsim.c): whether
 * argv asks for it, and the command. */
int cli_netsim_wanted(int argc, char **argv);
int cli_netsim_main(int argc, char **argv);

/* From cli_sumo.c, --gui for both modes of `busca sumo`. In busca it
 * re-executes the command as busca-gui (the libtraci build) from this
 * program's directory and returns 1 only when that failed (*exit_code 1).
 * In busca-gui it checks for a display and passes --quit-on-end to
 * sumo-gui: 0 to go on, or 1 with *exit_code 2 (no display). */
int cli_sumo_gui(int quit_on_end, int argc, char **argv, int *exit_code);

#endif
