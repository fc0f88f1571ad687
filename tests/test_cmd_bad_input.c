/* The bad-input catalogue (issue 13): every command given input that used to crash, pass silently
 * or clobber a file, run as a user runs it. Each case states its input, the exit code, a piece of
 * the message, and the state of its output before and after: an output folder or file that existed
 * is left exactly as it was (a sentinel file in it keeps its content), and no output appears where
 * there was none. The messages themselves are tested in depth next to their code; here the contract
 * of the command line is. */
#include "support.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* One case: files to write first (name, text), the arguments (a printf format with numbered
 * arguments: %1$s .. %3$s the scratch paths of file[0..2], %4$s the output's), the exit code, a
 * message piece. */
typedef struct bad_case {
  const char *what;
  const char *file[3][2]; /* scratch name, content */
  const char *args;       /* printf format with numbered arguments: the three files' paths, then the output's */
  const char *output;     /* scratch name of the output (a file or a folder) */
  int output_is_dir;      /* 1: a folder that exists before, with a sentinel file in it */
  int code;
  const char *message;
} bad_case;

#define SQUAT_MOT HEXI_DATA_DIR "/examples/motion/squat.mot"

static const bad_case CASES[] = {
    {"a PLY face beyond the vertices",
     {{"bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"}},
     "mesh-info '%1$s'%2$.0s%3$.0s --json > '%4$s'", "mesh_info.json", 0, 2, "refers to vertex 7, but the file has 3 vertices"},
    {"a subject height in mm",
     {{NULL, NULL}}, "model-info%1$.0s%2$.0s%3$.0s --height 1800 --mass 75 --json > '%4$s'", "model_info.json", 0, 2,
     "it looks like millimetres"},
    {"an unknown key in a solve problem",
     {{"pwr.json", "{\"m\": 1, \"n\": 1, \"criterion\": {\"type\": \"poly\", \"pwr\": 4}}\n"}},
     "solve '%1$s'%2$.0s%3$.0s -o '%4$s'", "solution.json", 0, 2, "unknown key \"pwr\""},
    {"a frame spacing in the wrong unit",
     {{NULL, NULL}}, "frames " HEXI_DATA_DIR "/examples/shank_cuff.stl --cuff --spacing 1e-9%1$.0s%2$.0s%3$.0s -o '%4$s'",
     "frames.csv", 0, 2, "a frame spacing of 1e-09 m"},
    {"two outputs naming one file",
     {{NULL, NULL}}, "id --motion " SQUAT_MOT " --to 0.1%1$.0s%2$.0s%3$.0s -o '%4$s' --joint-loads '%4$s'", "p.sto", 0, 2,
     "name the same file"},
    {"a shape written to a name that is not STL",
     {{NULL, NULL}}, "shape cuff --radius 0.065%1$.0s%2$.0s%3$.0s -o '%4$s'", "shape.obj", 0, 2, "STL"},
    {"a frames CSV with a column twice",
     {{"dup.csv", "name,line,node,angle_deg,ox,oy,oz,nx,ny,nz,tx,ty,tz,bx,by,bz,area_m2,ox\n"
                  "f,0,0,0,0,0,0,1,0,0,0,1,0,0,0,1,0.001,5\n"}},
     "export '%1$s'%2$.0s%3$.0s -o '%4$s'", "dup.step", 0, 2, "column 'ox' appears twice"},
    {"a study with a second YAML document",
     {{"twodocs.yaml", "posture: {knee_angle_r: -30}\n---\nposture: {knee_angle_r: -60}\n"}},
     "run '%1$s'%2$.0s%3$.0s -o '%4$s'", "twodocs_out", 1, 2, "a second YAML document starts here"},
    {"a study that cannot balance (no floor)",
     {{"nofloor.yaml", "posture: {knee_angle_r: -30}\n"}},
     "run '%1$s'%2$.0s%3$.0s -o '%4$s'", "nofloor_out", 1, 1, "the model cannot balance"},
    {"an analysis window past the motion",
     {{"window.yaml", "motion: {file: " SQUAT_MOT ", from: 1, to: 10}\n"}},
     "id '%1$s'%2$.0s%3$.0s -o '%4$s'", "window_out", 1, 2, "reaches past the motion"},
    {"an attachment position in cm",
     {{"cm.yaml", "posture: {knee_angle_r: -60, hip_flexion_r: 40}\nexoskeleton:\n  file: " HEXI_DATA_DIR
                  "/examples/exo/knee_exo.yaml\n  attachments:\n    - {frame: thigh_cuff_centre, body: femur_r, xyz: [8, -5, 0], "
                  "rpy: [-90, 0, 0]}\n    - {frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0], "
                  "constrain: [tx, ty]}\n"}},
     "id '%1$s'%2$.0s%3$.0s -o '%4$s'", "cm_out", 1, 2, "cannot be placed on its attachments"},
    {"a closed loop of exoskeleton joints",
     {{"loop.yaml", "name: loop\nsegments:\n  - {name: a, mass: 1, com: [0, 0, 0], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}\n"
                    "  - {name: b, mass: 1, com: [0, 0, 0], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}\njoints:\n"
                    "  - {name: j1, type: revolute, parent: a, child: b, axis: [0, 1, 0]}\n"
                    "  - {name: j2, type: revolute, parent: b, child: a, axis: [0, 1, 0]}\nframes:\n  - {name: fa, segment: a}\n"},
      {"loop_study.yaml", "exoskeleton:\n  file: LOOP\n  attachments:\n    - {frame: fa, body: femur_r}\n"}},
     "id '%2$s'%1$.0s%3$.0s -o '%4$s'", "loop_out", 1, 2, "is in a closed loop of joints"},
};
#define NCASE ((int)(sizeof CASES / sizeof CASES[0]))

static void run_case(const bad_case *c) {
  char paths[3][4096] = {"", "", ""}, out[4096], args[16384], sentinel[4200], cmd[8400];
  for (int k = 0; k < 3 && c->file[k][0]; k++) {
    snprintf(paths[k], sizeof paths[k], "%s", test_tmp(c->file[k][0]));
    const char *text = c->file[k][1];
    /* the study names the exoskeleton file written before it */
    char *fixed = NULL;
    const char *loop = strstr(text, "LOOP");
    if (loop) {
      fixed = malloc(strlen(text) + 4200);
      snprintf(fixed, strlen(text) + 4200, "%.*s%s%s", (int)(loop - text), text, paths[0], loop + 4);
      text = fixed;
    }
    test_write_text(paths[k], text);
    free(fixed);
  }
  snprintf(out, sizeof out, "%s", test_tmp(c->output));
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
  assert_int_equal(system(cmd), 0);
  if (c->output_is_dir) {
    assert_int_equal(mkdir(out, 0755), 0);
    snprintf(sentinel, sizeof sentinel, "%s/earlier_run.txt", out);
    test_write_text(sentinel, "from an earlier run\n");
  }
  snprintf(args, sizeof args, c->args, paths[0], paths[1], paths[2], out);
  const char *log = test_tmp("bad_input.log");
  int code = test_run_hexi(args, log);
  char *text = test_read_file(log, NULL);
  if (code != c->code || !text || !strstr(text, c->message))
    fprintf(stderr, "case '%s': hexi %s\nexpected exit %d and '%s'; got exit %d:\n%s\n", c->what, args, c->code,
            c->message, code, text ? text : "");
  assert_int_equal(code, c->code);
  assert_non_null(text);
  assert_non_null(strstr(text, c->message));
  free(text);
  if (c->output_is_dir) {
    /* the folder holds only what it held: the sentinel, unchanged */
    char *kept = test_read_file(sentinel, NULL);
    assert_non_null(kept);
    assert_string_equal(kept, "from an earlier run\n");
    free(kept);
    snprintf(cmd, sizeof cmd, "test \"$(ls -A '%s' | wc -l)\" -eq 1", out);
    assert_int_equal(system(cmd), 0);
  } else if (!strstr(c->args, "> '")) {
    assert_false(test_file_exists(out)); /* no output where there was none */
  }
}

static void catalogue(void **state) {
  (void)state;
  for (int i = 0; i < NCASE; i++) run_case(&CASES[i]);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(catalogue)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
