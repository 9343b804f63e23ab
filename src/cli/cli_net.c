/* cli_net.c - `busca net`: a closed SUMO ring network for the CA's L and N. */
#include <stdio.h>
#include <string.h>

#include "busca_net.h"
#include "cli.h"

static const char *const CMD = "net";

static void usage(void) {
  printf(
      "usage: busca net --cells L --lanes N -o FILE.net.xml [--edges E] [--netconvert PATH]\n"
      "\n"
      "Generates a closed ring of N lanes whose every lane is 5.5 L metres long,\n"
      "drawn as a circle, built with SUMO's netconvert. Lane 0 (rightmost) is the\n"
      "CA's lane 1 beside the sidewalk and the only lane admitting buses.\n"
      "\n"
      "  --cells L        ring length in 5.5 m cells (default 500)\n"
      "  --lanes N        lanes (default 1)\n"
      "  --edges E        edges of the ring (default min(64, max(3, L/4)); SUMO\n"
      "                   runs faster with many short edges)\n"
      "  --netconvert P   netconvert program (default: netconvert on PATH)\n"
      "  -o FILE          the network (written whole or not at all)\n");
  cli_print_exit_status(stdout);
}

int cli_net_main(int argc, char **argv) {
  busca_net_def def = busca_net_def_default();
  const char *out = NULL;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      usage();
      return 0;
    }
    int bad = 0;
    const char *v;
    int64_t n;
    if ((v = cli_option(CMD, argc, argv, &i, "--cells", &bad))) {
      if (!cli_integer(CMD, "--cells", v, 3, 100000000, &n)) return 2;
      def.cells = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--lanes", &bad))) {
      if (!cli_integer(CMD, "--lanes", v, 1, 4, &n)) return 2;
      def.lanes = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--edges", &bad))) {
      if (!cli_integer(CMD, "--edges", v, 3, 100000000, &n)) return 2;
      def.edges = (int)n;
    } else if ((v = cli_option(CMD, argc, argv, &i, "--netconvert", &bad))) {
      def.netconvert = v;
    } else if ((v = cli_option(CMD, argc, argv, &i, "-o", &bad))) {
      out = v;
    } else {
      if (!bad) cli_unknown_option(CMD, argv[i]);
      return 2;
    }
    if (bad) return 2;
  }
  if (!out) {
    cli_error(CMD, "no output file: give -o FILE.net.xml");
    return 2;
  }
  busca_diag diag;
  if (busca_net_write(&def, out, &diag) != BUSCA_OK) {
    cli_error(CMD, "%s", diag.message);
    return 1;
  }
  return 0;
}
