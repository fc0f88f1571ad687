/* cli.h — the hexi command line: a table of subcommands and a small table-driven
 * option parser that also writes each command's --help (every option with its
 * unit and default). No science lives in app/. */
#ifndef HEXI_APP_CLI_H
#define HEXI_APP_CLI_H

#include "core/core.h"
#include "study/study.h"

typedef enum cli_type {
  CLI_FLAG,    /* --name            sets *(int*)dest = 1 */
  CLI_STRING,  /* --name VALUE      *(const char**)dest = VALUE */
  CLI_DOUBLE,  /* --name X          *(double*)dest = X (finite) */
  CLI_INT,     /* --name N          *(int*)dest = N */
  CLI_DOUBLES  /* --name X,Y,...    exactly count numbers into (double*)dest */
} cli_type;

typedef struct cli_opt {
  const char *name;   /* long option name without "--" */
  cli_type type;
  void *dest;         /* where the value goes (see cli_type) */
  int count;          /* CLI_DOUBLES: how many comma-separated numbers */
  const char *meta;   /* name of the value shown in --help ("M", "DX,DY,DZ") */
  const char *unit;   /* unit of the value ("m", "deg", NULL when none) */
  const char *defval; /* default as shown in --help, NULL when none / required */
  const char *help;   /* one-line meaning */
  int *seen;          /* optional: set to 1 when the option was given */
  const char *alias;  /* optional one-letter short form without "-" ("o" for -o), NULL when none */
} cli_opt;

/* The options every command spells the same way. */
#define CLI_OPT_OUTPUT(dest, meta, defval, help) {"output", CLI_STRING, (dest), 0, (meta), NULL, (defval), (help), NULL, "o"}
#define CLI_OPT_JSON(dest, help) {"json", CLI_FLAG, (dest), 0, NULL, NULL, "off", (help)}
#define CLI_OPT_THREADS(dest, defval) {"threads", CLI_INT, (dest), 0, "N", NULL, (defval), "threads for sampling"}

/* hexi solve --solver ipopt warns above this many unknowns (a long wait). */
#define CLI_IPOPT_WARN_UNKNOWNS 50000

/* Parse argv[1..argc-1] (argv[0] is the command name). Options are matched
 * against opts (terminated by an entry with name NULL); --quiet and --help are
 * always accepted; an option with an alias is also matched by "-<alias>" (an
 * argument "-x" that matches no alias stays positional). Remaining arguments go to pos (at most max_pos); fewer than
 * min_pos is a usage error. Returns 0 to go on, 2 after printing a usage error,
 * or -1 after printing help (the caller then exits 0). */
int cli_parse(const char *command, const char *synopsis, const char *description, const cli_opt *opts,
              int argc, char **argv, const char **pos, int min_pos, int max_pos, int *npos);

/* Print an error record as "hexi <command>: message" and return its exit code. */
int cli_report(const char *command, const hexi_error *err);

/* Meshes from this many triangles make long work (CGAL analysis and repair take
 * seconds): commands then show stage progress on stderr (silenced by --quiet). */
#define CLI_PROGRESS_MIN_TRIANGLES 100000

/* hexi's bundled data folder: $HEXI_DATA when set and not empty, else the data/ folder hexi
 * was built from. */
const char *cli_data_dir(void);
/* Path of the bundled default human model (gait2392) into buf, under cli_data_dir(). Returns buf. */
const char *cli_default_model(char *buf, size_t size);

/* The study form of a command (hexi id STUDY.yaml -o DIR): 1 when the first positional
 * argument of argv (skipping options and their values) ends in .yaml or .yml. */
int cli_study_form(int argc, char **argv);

/* The variants of one study file compiled, run and written (hexi run / hexi id STUDY, and the demo):
 * study[k] and its run time seconds[k] for variant k. */
typedef struct cli_study_set {
  int n;
  study **study;
  double *seconds;
} cli_study_set;
/* Read source, compile and run every variant (nothing written when one fails), then write each into
 * out_dir/<variant>/ (a study without contact: out_dir) and results.json (run); dump >= 0 also
 * writes each variant's recruitment problem of that time frame. set is filled even on error (free it). */
hexi_status cli_study_run(const char *source, study_mode mode, const char *out_dir, int dump, cli_study_set *set,
                          hexi_error *err);
void cli_study_set_free(cli_study_set *set);
/* hexi id STUDY.yaml -o DIR (app/cmd_study.c), which cmd_id dispatches to. */
int cmd_id_study(int argc, char **argv);

/* Subcommands: each is int cmd_<name>(int argc, char **argv), argv[0] the name. */
typedef struct cli_command {
  const char *name;
  const char *summary;
  int (*run)(int argc, char **argv);
} cli_command;

#endif
