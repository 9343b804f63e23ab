/* cli_sweep.h - the `busca sweep` command (its own header: tests call it in process).
 *
 *   busca sweep SCENARIO [--jobs K] [-o FILE] [--resume] [--quiet] [--dry-run]
 *                        [PARAMETER FLAGS]
 *
 * Runs every grid point x trial of a scenario file (busca_scenario_xml.h),
 * CA and SUMO points alike (busca_experiment.h: CA-only grids on busca_sweep,
 * others on busca_exec_local with worker processes), and writes the result
 * table (busca_csv.h), one row per realisation in realisation order,
 * byte-identical for any --jobs
 * (--dry-run only checks the file and prints its size and cost).
 * With -o FILE rows go to FILE.partial (flushed row by row), renamed to FILE
 * when complete; an existing FILE.partial of the same scenario is resumed
 * after its last complete row. SIGINT/SIGTERM stop cleanly and keep the
 * .partial. Progress goes to stderr when it is a terminal. */
#ifndef BUSCA_CLI_SWEEP_H
#define BUSCA_CLI_SWEEP_H

#ifdef __cplusplus
extern "C" {
#endif

/* Exit codes of cli_sweep_main. */
enum {
  BUSCA_SWEEP_EXIT_OK = 0,
  BUSCA_SWEEP_EXIT_FAILURE = 1,   /* I/O or run error */
  BUSCA_SWEEP_EXIT_USAGE = 2,     /* bad command line or scenario file */
  BUSCA_SWEEP_EXIT_INTERRUPTED = 130 /* 128 + SIGINT (143 for SIGTERM) */
};

/* Runs the command; argv[0] is the command name ("sweep"), options and the
 * scenario path follow in any order. Errors are one line
 * "busca sweep: <message>" on stderr; --help prints usage to stdout.
 * Returns the exit code. */
int cli_sweep_main(int argc, char **argv);

/* `busca _worker sweep ARGS...`: a worker process of busca_exec_local. Builds
 * the same grid from the same arguments and serves realisations on
 * stdin/stdout (busca_exec_serve) until stdin closes. */
int cli_sweep_worker_main(int argc, char **argv);

#ifdef __cplusplus
}
#endif
#endif
