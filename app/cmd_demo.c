/* hexi demo [-o DIR]: the embedded default study on the bundled example
 * interfaces (data/examples/): a thigh cuff, a shank cuff, a foot strap and a
 * Chairless-Chair-like seat, each with its limb. Every interface is sampled into
 * contact frames with human nodes and exported for CAD and AnyBody. */
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"
#include "geom/geom.h"
#include "reports/reports.h"


/* One interface of the default study (sizes in m, angles in deg). */
typedef struct demo_interface {
  const char *name;      /* interface name, prefix of its frame names */
  const char *mesh;      /* interface mesh in data/examples (mm) */
  const char *limb;      /* matching limb mesh in data/examples (mm) */
  int seat;              /* 0: cuff, 1: seat */
  double every, spacing; /* cuff: line step (deg) and frame spacing (m) */
  int rows, cols;        /* seat: pressure-mat grid */
  double cell;           /* seat: square mat cell, m */
  double max_gap;        /* gaps above this are reported, m */
} demo_interface;

/* The study: cuff lines every 15 deg with frames 18 mm apart as in the thesis'
 * stair-assist exoskeleton (ch. 5); the foot strap with three frames across its
 * 40 mm width; the seat with one frame per cell of the 40 x 20 pressure mat of
 * 0.51 cm cells (ch. 4). */
static const demo_interface demo_frames[] = {
    {"thigh_cuff", "thigh_cuff.stl", "thigh_limb.stl", 0, 15, 0.018, 0, 0, 0, 0.02},
    {"shank_cuff", "shank_cuff.stl", "shank_limb.stl", 0, 15, 0.018, 0, 0, 0, 0.02},
    {"foot_strap", "foot_strap.stl", "foot_limb.stl", 0, 15, 0.0134, 0, 0, 0, 0.02},
    {"seat", "seat.stl", "seat_thigh.stl", 1, 0, 0, 40, 20, 0.0051, 0.03},
};
#define DEMO_NINTERFACE ((int)(sizeof demo_frames / sizeof demo_frames[0]))

/* Write one interface's frames in every CAD format. */
static hexi_status export_all(const hexi_frameset *set, const char *dir, const char *name, hexi_error *err) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s.csv", dir, name);
  if (report_frames_csv(set, path, err)) return err->status;
  snprintf(path, sizeof path, "%s/%s.step", dir, name);
  if (report_frames_step(set, NULL, path, err)) return err->status;
  snprintf(path, sizeof path, "%s/%s.igs", dir, name);
  if (report_frames_iges(set, NULL, path, err)) return err->status;
  snprintf(path, sizeof path, "%s/%s.any", dir, name);
  return report_frames_anyscript(set, NULL, path, err);
}

int cmd_demo(int argc, char **argv) {
  const char *out_dir = "out/demo";
  const char *data_dir = cli_data_dir();
  int nthread = geom_default_threads();
  const cli_opt opts[] = {
      CLI_OPT_OUTPUT(&out_dir, "DIR", "out/demo", "directory for the results (created)"),
      {"data", CLI_STRING, &data_dir, 0, "DIR", NULL, "$HEXI_DATA, else the data/ folder hexi was built from",
       "hexi's bundled data (examples/ inside)"},
      CLI_OPT_THREADS(&nthread, "the machine's cores"),
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("demo", "[-o DIR]",
                     "Run the embedded default study: sample the bundled example interfaces (thigh cuff,\n"
                     "shank cuff, foot strap, seat) into contact frames with their nodes on the limb, and\n"
                     "write each as CSV, STEP, IGES and AnyScript (<interface>.csv/.step/.igs/.any) into DIR;\n"
                     "then run the bundled thesis studies (data/examples/chairless_chair, knee_exo) with every\n"
                     "interface model into DIR/<study>/ and print their summary (docs/contact.md).",
                     opts, argc, argv, pos, 0, 0, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  if (nthread < 1) {
    fprintf(stderr, "hexi demo: --threads must be positive\n");
    return 2;
  }
  hexi_error err;
  hexi_error_clear(&err);

  geom_interface_result res[DEMO_NINTERFACE];
  char mesh_path[DEMO_NINTERFACE][4096], limb_path[DEMO_NINTERFACE][4096];
  int ndone = 0;
  rc = 0;
  for (int i = 0; i < DEMO_NINTERFACE; i++) {
    const demo_interface *d = &demo_frames[i];
    snprintf(mesh_path[i], sizeof mesh_path[i], "%s/examples/%s", data_dir, d->mesh);
    snprintf(limb_path[i], sizeof limb_path[i], "%s/examples/%s", data_dir, d->limb);
    geom_interface_files files = {mesh_path[i], "mm", NULL, limb_path[i], "mm"};
    geom_interface_options opt;
    geom_interface_defaults(&opt);
    opt.name = d->name;
    opt.kind = d->seat ? GEOM_INTERFACE_SEAT : GEOM_INTERFACE_CUFF;
    opt.max_gap = d->max_gap;
    opt.nthread = nthread;
    opt.progress_min_triangles = CLI_PROGRESS_MIN_TRIANGLES;
    if (d->seat) {
      opt.rows = d->rows;
      opt.cols = d->cols;
      opt.has_cell = 1;
      opt.cell_w = opt.cell_l = d->cell;
    } else {
      opt.every_deg = d->every;
      opt.spacing = d->spacing;
    }
    hexi_note("demo: %s (%s)", d->name, mesh_path[i]);
    if (geom_interface_run(&files, &opt, &res[i], &err)) {
      rc = cli_report("demo", &err);
      break;
    }
    ndone++;
  }
  /* Export only once every interface sampled, so bad input writes no file; the
   * files appear together at the end, or none when one fails. */
  hexi_outfile_batch_begin();
  if (rc == 0 && hexi_mkdir_p(out_dir, &err)) rc = cli_report("demo", &err);
  for (int i = 0; rc == 0 && i < ndone; i++)
    if (export_all(&res[i].set, out_dir, demo_frames[i].name, &err)) rc = cli_report("demo", &err);
  if (rc == 0) {
    printf("hexi demo: contact frames on the bundled example interfaces, written to %s/\n\n", out_dir);
    report_interface_table(stdout, ndone, res);
    printf("\nskipped: cuff lines where the ray from the axis meets no surface (the cuff's opening);\n"
           "seat cells outside the load-bearing surface. Files per interface: .csv (frames, m),\n"
           ".step (AP214 assembly, one named component per frame, mm), .igs (IGES 5.3, mm),\n"
           ".any (AnyScript AnyRefNodes, m).\n");
  }
  for (int i = 0; i < ndone; i++) geom_interface_result_free(&res[i]);
  /* the bundled studies of the thesis, every variant, with their summary */
  static const char *const studies[][2] = {{"chairless_chair", "study.yaml"}, {"knee_exo", "study.yaml"}};
  for (int i = 0; rc == 0 && i < (int)(sizeof studies / sizeof studies[0]); i++) {
    char path[4200], dir[4200];
    snprintf(path, sizeof path, "%s/examples/%s/%s", data_dir, studies[i][0], studies[i][1]);
    snprintf(dir, sizeof dir, "%s/%s", out_dir, studies[i][0]);
    hexi_note("demo: study %s", path);
    cli_study_set set;
    if (cli_study_run(path, STUDY_RUN, dir, -1, &set, &err)) rc = cli_report("demo", &err);
    else {
      printf("\n%s (%s), written to %s/\n", studies[i][0], path, dir);
      report_variants_table(stdout, (const study *const *)set.study, set.n);
    }
    cli_study_set_free(&set);
  }
  if (hexi_outfile_batch_end(rc ? HEXI_ECOMPUTE : HEXI_OK, &err) && !rc) rc = cli_report("demo", &err);
  return rc;
}
