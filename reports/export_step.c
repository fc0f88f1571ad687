/* Contact frames as a STEP AP214 assembly (ISO 10303-21) that CAD opens as named
 * coordinate systems. Written by hand: the only STEP writer among hexi's
 * libraries is OpenCASCADE, which is for tests only (and would pull a large C++
 * dependency into the product for a file of a few entity kinds).
 *
 * Structure (the pattern OpenCASCADE, SolidWorks and FreeCAD use for assemblies):
 *   root PRODUCT / PRODUCT_DEFINITION with a SHAPE_REPRESENTATION holding the
 *   identity placement and one AXIS2_PLACEMENT_3D per component instance;
 *   per frame a PRODUCT named after the frame whose SHAPE_REPRESENTATION holds
 *   only its identity placement and is related (SHAPE_REPRESENTATION_RELATIONSHIP)
 *   to a GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION with the triad, so
 *   the geometry is not moved by placements mixed into its representation; the
 *   instance is a NEXT_ASSEMBLY_USAGE_OCCURRENCE whose
 *   CONTEXT_DEPENDENT_SHAPE_REPRESENTATION maps the component's identity placement
 *   onto the frame's placement (ITEM_DEFINED_TRANSFORMATION), so the component's
 *   placement is the frame: axis (z) = n, ref_direction (x) = t, hence y = b. */
#include "reports/export_util.h"

#include <string.h>

typedef struct step_writer {
  FILE *fp;
  int next_id; /* next free entity id */
} step_writer;

/* A Part 21 string: apostrophes doubled, backslashes doubled, bytes outside
 * printable ASCII replaced by '_' (frame names are ASCII by construction). */
static void step_string(FILE *fp, const char *s) {
  fputc('\'', fp);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '\'') fputs("''", fp);
    else if (c == '\\') fputs("\\\\", fp);
    else fputc(c >= 0x20 && c < 0x7f ? c : '_', fp);
  }
  fputc('\'', fp);
}

static int step_point(step_writer *w, const double p_mm[3]) {
  char a[64], b[64], c[64];
  int id = w->next_id++;
  fprintf(w->fp, "#%d=CARTESIAN_POINT('',(%s,%s,%s));\n", id, export_real(a, p_mm[0]), export_real(b, p_mm[1]),
          export_real(c, p_mm[2]));
  return id;
}

static int step_direction(step_writer *w, const double d[3]) {
  char a[64], b[64], c[64];
  int id = w->next_id++;
  fprintf(w->fp, "#%d=DIRECTION('',(%s,%s,%s));\n", id, export_real(a, d[0]), export_real(b, d[1]), export_real(c, d[2]));
  return id;
}

/* Shared entities every component refers to. */
typedef struct step_common {
  int product_context, pd_context, geom_context;
  int origin, dir_z, dir_x;   /* (0,0,0), +z, +x */
  int root_pd, root_sr;       /* root PRODUCT_DEFINITION and its SHAPE_REPRESENTATION */
} step_common;

/* A PRODUCT with its formation, definition and definition shape; returns the
 * PRODUCT_DEFINITION id and the PRODUCT_DEFINITION_SHAPE id in *pds. */
static int step_product(step_writer *w, const step_common *c, const char *name, int *pds) {
  FILE *fp = w->fp;
  int prod = w->next_id++;
  fprintf(fp, "#%d=PRODUCT(", prod);
  step_string(fp, name);
  fputc(',', fp);
  step_string(fp, name);
  fprintf(fp, ",'',(#%d));\n", c->product_context);
  fprintf(fp, "#%d=PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#%d));\n", w->next_id++, prod);
  int pdf = w->next_id++;
  fprintf(fp, "#%d=PRODUCT_DEFINITION_FORMATION('','',#%d);\n", pdf, prod);
  int pd = w->next_id++;
  fprintf(fp, "#%d=PRODUCT_DEFINITION('design','',#%d,#%d);\n", pd, pdf, c->pd_context);
  *pds = w->next_id++;
  fprintf(fp, "#%d=PRODUCT_DEFINITION_SHAPE('','',#%d);\n", *pds, pd);
  return pd;
}

/* One frame as a component of the root: returns the id of its placement in the
 * root's representation. origin in m, z and x unit axes. */
static int step_component(step_writer *w, const step_common *c, const char *name, const double origin[3],
                          const double z[3], const double x[3], double glyph_mm) {
  FILE *fp = w->fp;
  int pds;
  int pd = step_product(w, c, name, &pds);
  int ident = w->next_id++;
  fprintf(fp, "#%d=AXIS2_PLACEMENT_3D('',#%d,#%d,#%d);\n", ident, c->origin, c->dir_z, c->dir_x);
  int sr = w->next_id++;
  fprintf(fp, "#%d=SHAPE_REPRESENTATION(", sr);
  step_string(fp, name);
  fprintf(fp, ",(#%d),#%d);\n", ident, c->geom_context);
  fprintf(fp, "#%d=SHAPE_DEFINITION_REPRESENTATION(#%d,#%d);\n", w->next_id++, pds, sr);

  /* The triad: three polylines of glyph length along the component's x, y, z. */
  static const char *axis_name[3] = {"x=t", "y=b", "z=n"};
  const double zero[3] = {0, 0, 0};
  int o = step_point(w, zero), line[3];
  for (int k = 0; k < 3; k++) {
    double tip[3] = {0, 0, 0};
    tip[k] = glyph_mm;
    int p = step_point(w, tip);
    line[k] = w->next_id++;
    fprintf(fp, "#%d=POLYLINE('%s',(#%d,#%d));\n", line[k], axis_name[k], o, p);
  }
  int gcs = w->next_id++;
  fprintf(fp, "#%d=GEOMETRIC_CURVE_SET('triad',(#%d,#%d,#%d));\n", gcs, line[0], line[1], line[2]);
  int wire = w->next_id++;
  fprintf(fp, "#%d=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION(", wire);
  step_string(fp, name);
  fprintf(fp, ",(#%d),#%d);\n", gcs, c->geom_context);
  fprintf(fp, "#%d=SHAPE_REPRESENTATION_RELATIONSHIP('','',#%d,#%d);\n", w->next_id++, sr, wire);

  /* The instance in the root, placed at the frame. */
  int nauo = w->next_id++;
  fprintf(fp, "#%d=NEXT_ASSEMBLY_USAGE_OCCURRENCE(", nauo);
  step_string(fp, name);
  fputc(',', fp);
  step_string(fp, name);
  fprintf(fp, ",'',#%d,#%d,$);\n", c->root_pd, pd);
  int ipds = w->next_id++;
  fprintf(fp, "#%d=PRODUCT_DEFINITION_SHAPE(", ipds);
  step_string(fp, name);
  fprintf(fp, ",'',#%d);\n", nauo);
  double o_mm[3];
  hexi_v3_scale(o_mm, origin, EXPORT_MM_PER_M);
  int fo = step_point(w, o_mm), fz = step_direction(w, z), fx = step_direction(w, x);
  int place = w->next_id++;
  fprintf(fp, "#%d=AXIS2_PLACEMENT_3D(", place);
  step_string(fp, name);
  fprintf(fp, ",#%d,#%d,#%d);\n", fo, fz, fx);
  int idt = w->next_id++;
  fprintf(fp, "#%d=ITEM_DEFINED_TRANSFORMATION('','',#%d,#%d);\n", idt, ident, place);
  int rr = w->next_id++;
  fprintf(fp,
          "#%d=(REPRESENTATION_RELATIONSHIP('','',#%d,#%d)REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#%d)"
          "SHAPE_REPRESENTATION_RELATIONSHIP());\n",
          rr, sr, c->root_sr, idt);
  fprintf(fp, "#%d=CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#%d,#%d);\n", w->next_id++, rr, ipds);
  return place;
}

hexi_status report_frames_step(const hexi_frameset *set, const report_export_options *opt, const char *path,
                               hexi_error *err) {
  if (report_frames_check(set, path, err)) return err->status;
  export_settings es = export_settings_of(set, opt);
  int ncomp = set->nframe * (es.with_nodes ? 2 : 1);
  int *placement = malloc((size_t)ncomp * sizeof *placement);
  if (!placement) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for %d components", path, ncomp);
  hexi_outfile out;
  if (hexi_outfile_open(&out, path, err)) {
    free(placement);
    return err->status;
  }
  FILE *fp = out.fp;
  step_writer w = {fp, 1};
  struct tm tm = export_time();
  char stamp[32];
  strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &tm);

  fputs("ISO-10303-21;\nHEADER;\n", fp);
  fputs("FILE_DESCRIPTION(('hexi contact frames: one component per frame, placement axis = n (into the limb), "
        "ref_direction = t (along the limb)'),'2;1');\n",
        fp);
  fputs("FILE_NAME(", fp);
  step_string(fp, export_basename(path));
  fprintf(fp, ",'%s',('hexi'),(''),'hexi','hexi','');\n", stamp);
  fputs("FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n", fp);

  step_common c;
  int app = w.next_id++;
  fprintf(fp, "#%d=APPLICATION_CONTEXT('automotive design');\n", app);
  fprintf(fp, "#%d=APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#%d);\n",
          w.next_id++, app);
  c.product_context = w.next_id++;
  fprintf(fp, "#%d=PRODUCT_CONTEXT('',#%d,'mechanical');\n", c.product_context, app);
  c.pd_context = w.next_id++;
  fprintf(fp, "#%d=PRODUCT_DEFINITION_CONTEXT('part definition',#%d,'design');\n", c.pd_context, app);
  int mm = w.next_id++;
  fprintf(fp, "#%d=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n", mm);
  int rad = w.next_id++;
  fprintf(fp, "#%d=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));\n", rad);
  int sr_unit = w.next_id++;
  fprintf(fp, "#%d=(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT());\n", sr_unit);
  int unc = w.next_id++;
  fprintf(fp,
          "#%d=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-06),#%d,'distance_accuracy_value',"
          "'confusion accuracy');\n",
          unc, mm);
  c.geom_context = w.next_id++;
  fprintf(fp,
          "#%d=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#%d))"
          "GLOBAL_UNIT_ASSIGNED_CONTEXT((#%d,#%d,#%d))REPRESENTATION_CONTEXT('hexi','3D context, millimetres'));\n",
          c.geom_context, unc, mm, rad, sr_unit);
  const double zero[3] = {0, 0, 0}, ez[3] = {0, 0, 1}, ex[3] = {1, 0, 0};
  c.origin = step_point(&w, zero);
  c.dir_z = step_direction(&w, ez);
  c.dir_x = step_direction(&w, ex);

  int root_pds;
  c.root_pd = step_product(&w, &c, es.title, &root_pds);
  int root_ident = w.next_id++;
  fprintf(fp, "#%d=AXIS2_PLACEMENT_3D('',#%d,#%d,#%d);\n", root_ident, c.origin, c.dir_z, c.dir_x);
  c.root_sr = w.next_id++; /* written after the components, which it lists */
  fprintf(fp, "#%d=SHAPE_DEFINITION_REPRESENTATION(#%d,#%d);\n", w.next_id++, root_pds, c.root_sr);

  double glyph_mm = es.glyph * EXPORT_MM_PER_M;
  int k = 0;
  for (int i = 0; i < set->nframe; i++) {
    const hexi_frame *f = &set->frame[i];
    placement[k++] = step_component(&w, &c, f->name, f->o, f->n, f->t, glyph_mm);
  }
  if (es.with_nodes)
    for (int i = 0; i < set->nframe; i++) {
      const hexi_frame *f = &set->frame[i];
      char name[sizeof f->name + 2];
      snprintf(name, sizeof name, "%s_h", f->name);
      placement[k++] = step_component(&w, &c, name, f->h, f->n, f->t, glyph_mm);
    }

  fprintf(fp, "#%d=SHAPE_REPRESENTATION(", c.root_sr);
  step_string(fp, es.title);
  fprintf(fp, ",(#%d", root_ident);
  for (int j = 0; j < k; j++) fprintf(fp, ",%s#%d", (j % 10 == 9) ? "\n" : "", placement[j]);
  fprintf(fp, "),#%d);\n", c.geom_context);
  fputs("ENDSEC;\nEND-ISO-10303-21;\n", fp);
  free(placement);
  return hexi_outfile_commit(&out, err);
}
