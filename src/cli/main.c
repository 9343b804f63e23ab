/* main.c - the busca command: dispatches to its subcommands. */
#include <stdio.h>
#include <string.h>

#include "busca_plot.h"
#include "cli_sweep.h"
#include "cli.h"

static const char usage[] =
    "busca - the Dailisan & Lim bus-car cellular automaton, and its SUMO coupling\n"
    "\n"
    "usage: busca COMMAND [OPTIONS]   (busca COMMAND --help for each)\n"
    "\n"
    "commands:\n"
    "  run      one scenario: realisations of the CA, a CSV row each\n"
    "  sweep    a parameter grid from a scenario file, on all cores\n"
    "  merge    the shard files of a sweep (sweep --shard I/N) into its CSV\n"
    "  bench    speed and memory figures of the CA core\n"
    "  net      generate a SUMO ring network\n"
    "  plot     line plots (SVG, PDF, PNG) from result CSVs, averaged over trials\n"
    "  analyze  crossovers (alpha*, rho*) with bootstrap intervals, line fits\n"
    "  sumo     the CA's bus rules on SUMO vehicles (coupled run)\n"
    "  fcd      flow, speeds and a space-time diagram from an FCD file\n"
    "\n"
    "`busca` alone prints this help. `busca run` runs the built-in default\n"
    "scenario (MODEL.md's defaults); on a terminal it prints a summary, to a\n"
    "pipe or with -o FILE it writes the CSV.\n"
    "\n"
    "Exit status, every command: 0 done, 2 a bad command line or input (unknown\n"
    "option, bad value, refused scenario), 1 a run-time failure (a file that\n"
    "cannot be read or written, a failed simulation), 128 + signal when\n"
    "interrupted. Misspelt options get a suggestion; numbers accept 0.3, 1e-4,\n"
    "10^-1.6 and 1/3.\n";

static int dispatch(int argc, char **argv) {
  if (argc < 2) {
    fputs(usage, stdout);
    return 0;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    fputs(usage, stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    puts("busca 0.1.0");
    return 0;
  }
  if (!strcmp(cmd, "run")) return cli_run_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "sweep")) return cli_sweep_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "_worker")) return cli_sweep_worker_main(argc - 2, argv + 2);
  if (!strcmp(cmd, "merge")) return cli_merge_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "bench")) return cli_bench_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "net")) return cli_net_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "plot")) return cli_plot_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "analyze")) return cli_analyze_main(argc - 1, argv + 1);
  if (!strcmp(cmd, "sumo")) return cli_sumo_main(argc - 1, argv + 1); /* busca-sumo's */
  if (!strcmp(cmd, "fcd")) return cli_fcd_main(argc - 1, argv + 1);
  fprintf(stderr,
          "busca: unknown command '%s': allowed are run, sweep, merge, bench, net, plot, analyze, sumo, fcd\n",
          cmd);
  return 2;
}

int main(int argc, char **argv) {
  int rc = dispatch(argc, argv);
  busca_plot_release(); /* cairo's and fontconfig's caches, for leak checkers */
  return rc;
}
