/* hexi model-info MODEL: what hexi reads from an OpenSim model — bodies, joints,
 * coordinates, muscles, with counts and the total mass (docs/model.md); with --height
 * and --mass, the model scaled to that subject by the length–mass–fat law (docs/scaling.md). */
#include "app/cli.h"
#include "body/body.h"
#include "reports/reports.h"

#include <stdlib.h>
#include <string.h>

int cmd_model_info(int argc, char **argv) {
  int json = 0, seen_height = 0, seen_mass = 0, seen_fat = 0, seen_sex = 0, seen_ref_height = 0, seen_ref_fat = 0;
  body_subject subject = {0, 0, NAN, BODY_MALE};
  body_scale_reference ref = body_scale_reference_default();
  const char *sex = "male";
  const cli_opt opts[] = {
      CLI_OPT_JSON(&json, "print one JSON object instead of text"),
      {"height", CLI_DOUBLE, &subject.height_m, 0, "M", "m", "no scaling",
       "scale the model to a subject of this stature (needs --mass)", &seen_height},
      {"mass", CLI_DOUBLE, &subject.mass_kg, 0, "KG", "kg", "no scaling", "the subject's body mass (needs --height)",
       &seen_mass},
      {"fat", CLI_DOUBLE, &subject.fat_fraction, 0, "FRACTION", NULL, "from BMI (Frankenfield et al. 2001)",
       "the subject's body fat fraction, in [0, 0.7)", &seen_fat},
      {"sex", CLI_STRING, &sex, 0, "male|female", NULL, "male", "chooses the Frankenfield equation for the fat",
       &seen_sex},
      {"ref-height", CLI_DOUBLE, &ref.height_m, 0, "M", "m", "1.8 (gait2392)", "stature the unscaled model stands for",
       &seen_ref_height},
      {"ref-fat", CLI_DOUBLE, &ref.fat_fraction, 0, "FRACTION", NULL, "from the reference BMI, male",
       "body fat fraction the unscaled model stands for", &seen_ref_fat},
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("model-info", "[MODEL.osim] [options]",
                     "Describe an OpenSim 4 model as hexi reads it: bodies with mass properties, joints, coordinates "
                     "with ranges, muscles with their parameters and path, counts and total mass; lengths at the "
                     "default pose. Without MODEL, the bundled gait2392 model. With --height and --mass, the model "
                     "scaled to that subject by the length-mass-fat law first. See docs/model.md, docs/scaling.md.",
                     opts, argc, argv, pos, 0, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  int scale = seen_height || seen_mass;
  if (seen_height != seen_mass || (!scale && (seen_fat || seen_sex || seen_ref_height || seen_ref_fat))) {
    fprintf(stderr, "hexi model-info: scaling needs both --height and --mass (--fat, --sex, --ref-height and "
                    "--ref-fat only go with them)\n");
    return HEXI_EINPUT;
  }
  if (!strcmp(sex, "female")) {
    subject.sex = BODY_FEMALE;
  } else if (strcmp(sex, "male")) {
    fprintf(stderr, "hexi model-info: --sex must be male or female, not '%s'\n", sex);
    return HEXI_EINPUT;
  }
  char default_path[4096];
  if (npos == 0) pos[0] = cli_default_model(default_path, sizeof default_path);
  hexi_error err;
  hexi_error_clear(&err);
  body_model *model = NULL;
  body_kin *kin = NULL;
  body_scale_report scaling;
  body_model_recipe recipe = {pos[0], scale ? &subject : NULL, &ref, NULL, NULL};
  body_model_built built = {0, 0, &scaling};
  if (!body_model_build(&recipe, &model, &built, &err) && !(kin = body_kin_create(model)))
    hexi_fail(&err, HEXI_ECOMPUTE, "out of memory");
  if (!err.status && !body_kinematics_default(model, kin, &err))
    report_model_info(stdout, pos[0], model, kin, built.nskipped, &subject, built.scaled ? &scaling : NULL, json, &err);
  if (err.status) rc = cli_report("model-info", &err);
  body_kin_destroy(kin);
  body_model_destroy(model);
  return rc;
}
