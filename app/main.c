/* hexi — designs the physical interface between a person and an exoskeleton.
 * The executable: dispatches to subcommands (app/cmd_*.c). */
#include "app/cli.h"

#include <string.h>

#ifndef HEXI_VERSION
#define HEXI_VERSION "dev"
#endif

int cmd_mesh_info(int argc, char **argv);
int cmd_frames(int argc, char **argv);
int cmd_shape(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_demo(int argc, char **argv);
int cmd_solve(int argc, char **argv);
int cmd_model_info(int argc, char **argv);
int cmd_id(int argc, char **argv);
int cmd_run(int argc, char **argv);

static const cli_command commands[] = {
    {"demo", "run the embedded default study on the bundled example interfaces into out/demo/", cmd_demo},
    {"mesh-info", "describe a mesh: units, extents, counts, components, borders, orientation, area", cmd_mesh_info},
    {"frames", "place contact frames on a cuff or seat (and their nodes on the limb)", cmd_frames},
    {"export", "write contact frames for CAD, AnyBody or a viewer (STEP, IGES, AnyScript, CSV, PLY, glTF)", cmd_export},
    {"shape", "write a parametric cuff, seat or limb as STL", cmd_shape},
    {"bench", "run a benchmark (frames, recruit) and print its timings", cmd_bench},
    {"model-info", "describe an OpenSim model: bodies, joints, coordinates, muscles, counts, total mass", cmd_model_info},
    {"id", "inverse dynamics of a motion with external loads (or of a study file) into an OpenSim-style .sto", cmd_id},
    {"run", "run a study file: inverse dynamics, muscle recruitment, joint reactions per frame into a folder", cmd_run},
    {"solve", "solve one muscle recruitment problem given in JSON (fast dual Newton or Ipopt)", cmd_solve},
};
static const int ncommands = (int)(sizeof commands / sizeof commands[0]);

static void usage(FILE *fp) {
  fprintf(fp,
          "usage: hexi COMMAND [options]\n\n"
          "hexi places contact frames on exoskeleton interface surfaces exported from CAD,\n"
          "solves the musculoskeletal model with contact inside the muscle recruitment, and\n"
          "sends designs back to CAD.\n\ncommands:\n");
  for (int i = 0; i < ncommands; i++) fprintf(fp, "  %-12s %s\n", commands[i].name, commands[i].summary);
  fprintf(fp,
          "\n'hexi COMMAND --help' lists the command's options with units and defaults.\n"
          "Exit codes: 0 success, 1 the computation failed, 2 bad input or usage.\n");
}

int main(int argc, char **argv) {
  hexi_outfile_cleanup_on_signals(); /* an interrupted run leaves no temporaries behind */
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("hexi %s\n", HEXI_VERSION);
    return 0;
  }
  for (int i = 0; i < ncommands; i++)
    if (!strcmp(argv[1], commands[i].name)) return commands[i].run(argc - 1, argv + 1);
  fprintf(stderr, "hexi: unknown command '%s'; 'hexi --help' lists the commands\n", argv[1]);
  return 2;
}
