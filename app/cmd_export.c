/* hexi export FRAMES.csv: contact frames back to CAD and viewers. */
#include "app/cli.h"
#include "cad_in/cad_in.h"
#include "reports/reports.h"

#include <string.h>

/* A --format name (or an output extension) resolved to a writer. */
typedef enum export_format { FMT_NONE, FMT_STEP, FMT_IGES, FMT_ANYSCRIPT, FMT_CSV, FMT_PLY, FMT_GLTF } export_format;

static const struct {
  const char *name;
  export_format format;
} format_names[] = {{"step", FMT_STEP}, {"stp", FMT_STEP},  {"iges", FMT_IGES}, {"igs", FMT_IGES},
                    {"anyscript", FMT_ANYSCRIPT}, {"any", FMT_ANYSCRIPT}, {"csv", FMT_CSV},
                    {"ply", FMT_PLY},   {"gltf", FMT_GLTF}, {"glb", FMT_GLTF}};

static export_format format_of(const char *name) {
  for (size_t i = 0; i < sizeof format_names / sizeof format_names[0]; i++)
    if (!strcmp(name, format_names[i].name)) return format_names[i].format;
  return FMT_NONE;
}

/* Keep only the frames whose name starts with prefix (all when NULL). */
static void select_frames(hexi_frameset *set, const char *prefix) {
  if (!prefix) return;
  size_t n = strlen(prefix);
  int k = 0;
  for (int i = 0; i < set->nframe; i++)
    if (!strncmp(set->frame[i].name, prefix, n)) set->frame[k++] = set->frame[i];
  set->nframe = k;
}

int cmd_export(int argc, char **argv) {
  const char *format = NULL, *output = NULL, *mesh_path = NULL, *unit = NULL, *prefix = NULL, *title = NULL;
  double glyph = REPORT_GLYPH_DEFAULT;
  int frames_only = 0;
  const cli_opt opts[] = {
      CLI_OPT_OUTPUT(&output, "FILE", NULL, "file to write (required)"),
      {"format", CLI_STRING, &format, 0, "FMT", NULL,
       "from the extension of -o (.step/.stp, .iges/.igs, .any, .csv, .ply, .gltf/.glb)",
       "step|iges|anyscript|csv|ply|gltf: STEP AP214 assembly (mm), IGES 5.3 points and lines (mm), AnyScript AnyRefNodes (m), "
       "frames CSV (m), ASCII PLY with coloured axes (mm) or glTF 2 (m; .glb for one binary file) for viewing"},
      {"mesh", CLI_STRING, &mesh_path, 0, "FILE", NULL, "none", "ply/gltf: the interface surface to show with the frames"},
      {"unit", CLI_STRING, &unit, 0, "mm|cm|m|in", NULL, "the file's own unit (mm for STL/OBJ/PLY/OFF)",
       "unit of the coordinates in the --mesh file"},
      {"glyph", CLI_DOUBLE, &glyph, 0, "M", "m", "0.005",
       "length of each drawn frame axis (STEP triad, IGES lines, PLY/glTF arrows)"},
      {"name", CLI_STRING, &prefix, 0, "PREFIX", NULL, "all frames",
       "export only the frames whose name starts with PREFIX (e.g. an interface: 'thigh_')"},
      {"frames-only", CLI_FLAG, &frames_only, 0, NULL, NULL, "off",
       "leave out the human-side nodes (hx,hy,hz) even when the CSV has them"},
      {"title", CLI_STRING, &title, 0, "NAME", NULL, "the CSV's file name without extension",
       "name of the STEP root assembly and of the file in its headers"},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("export", "FRAMES.csv -o FILE [options]",
                     "Write contact frames (a CSV from 'hexi frames') for CAD, AnyBody or a viewer. Every frame's\n"
                     "axes are x = t (along the limb), y = b = n x t, z = n (normal into the limb); see docs/export.md.",
                     opts, argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  if (!output) {
    fprintf(stderr, "hexi export: -o FILE is required; see 'hexi export --help'\n");
    return HEXI_EINPUT;
  }
  char ext[16];
  export_format fmt = format_of(format ? format : hexi_path_ext(output, ext, sizeof ext));
  if (fmt == FMT_NONE) {
    if (format)
      fprintf(stderr, "hexi export: unknown --format '%s'; use step, iges, anyscript, csv, ply or gltf\n", format);
    else
      fprintf(stderr, "hexi export: cannot tell the format from '%s'; give --format step|iges|anyscript|csv|ply|gltf "
              "or an extension .step, .iges, .any, .csv, .ply, .gltf or .glb\n", output);
    return HEXI_EINPUT;
  }
  if (!(glyph > 0)) {
    fprintf(stderr, "hexi export: --glyph %g m must be positive\n", glyph);
    return HEXI_EINPUT;
  }
  if ((mesh_path || unit) && fmt != FMT_PLY && fmt != FMT_GLTF) {
    fprintf(stderr, "hexi export: --mesh and --unit apply to --format ply and gltf only\n");
    return HEXI_EINPUT;
  }
  char title_buf[256];
  if (!title) {
    const char *base = strrchr(pos[0], '/');
    snprintf(title_buf, sizeof title_buf, "%s", base ? base + 1 : pos[0]);
    char *dot = strrchr(title_buf, '.');
    if (dot && dot != title_buf) *dot = '\0';
    title = title_buf;
  }

  const char *outputs[] = {output}, *inputs[] = {pos[0], mesh_path};
  if (hexi_output_paths_check(outputs, 1, inputs, 2, &err)) return cli_report("export", &err);
  hexi_frameset set;
  hexi_frameset_init(&set);
  hexi_mesh *mesh = NULL;
  if (cadin_frames_read_csv(pos[0], &set, &err)) goto fail;
  int nread = set.nframe;
  select_frames(&set, prefix);
  if (set.nframe == 0) {
    hexi_fail(&err, HEXI_EINPUT, "%s: none of its %d frames has a name starting with '%s'", pos[0], nread, prefix);
    goto fail;
  }
  if (report_frames_check(&set, pos[0], &err)) goto fail;
  if (mesh_path) {
    cadin_mesh_options mo = {unit, NULL};
    if (cadin_mesh_load(mesh_path, &mo, &mesh, &err)) goto fail;
  }
  report_export_options eo = {glyph, frames_only, title};
  const char *what = "";
  switch (fmt) {
  case FMT_STEP: what = "STEP AP214 assembly, mm"; report_frames_step(&set, &eo, output, &err); break;
  case FMT_IGES: what = "IGES 5.3, mm"; report_frames_iges(&set, &eo, output, &err); break;
  case FMT_ANYSCRIPT: what = "AnyScript, m"; report_frames_anyscript(&set, &eo, output, &err); break;
  case FMT_CSV: what = "frames CSV, m"; report_frames_csv(&set, output, &err); break;
  case FMT_PLY: what = "PLY, mm"; report_frames_view(&set, mesh, "ply", &eo, output, &err); break;
  case FMT_GLTF: {
    int glb = !strcmp(hexi_path_ext(output, ext, sizeof ext), "glb");
    what = glb ? "glTF 2 binary, m" : "glTF 2, m";
    report_frames_view(&set, mesh, glb ? "glb2" : "gltf2", &eo, output, &err);
    break;
  }
  case FMT_NONE: break;
  }
  if (err.status) goto fail;
  int nodes = set.has_nodes && !frames_only && fmt != FMT_PLY && fmt != FMT_GLTF;
  hexi_note("wrote %d frames%s to %s (%s)", set.nframe, nodes ? " and their human-side nodes" : "", output, what);
  hexi_mesh_free(mesh);
  hexi_frameset_free(&set);
  return 0;
fail:
  hexi_mesh_free(mesh);
  hexi_frameset_free(&set);
  return cli_report("export", &err);
}
