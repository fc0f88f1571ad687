/* step_read.h — OpenCASCADE readers for the tests (C interface over
 * the .cpp files in tests/occt; no C++ type or exception crosses it). Lengths in metres:
 * the readers convert from the file's own unit. */
#ifndef HEXI_TEST_OCCT_STEP_READ_H
#define HEXI_TEST_OCCT_STEP_READ_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One component of a STEP assembly as XCAF sees it. */
typedef struct occt_component {
  char name[128];     /* name of the referred shape (the component's PRODUCT) */
  char instance[128]; /* name of the instance (the NEXT_ASSEMBLY_USAGE_OCCURRENCE) */
  double loc[3][4];   /* location in the parent: rotation (3x3, columns = local axes) | translation (m) */
  int nedges;         /* edges of the component's own shape (the drawn triad) */
} occt_component;

/* Read path with STEPCAFControl_Reader into an XCAF document and list the
 * components of its (single) free assembly shape, in file order. *comp is
 * malloc'd (caller frees). root_name (may be NULL, >= 128 bytes) gets the
 * assembly's name. Returns 0, or -1 with a message in msg. */
int occt_step_components(const char *path, occt_component **comp, int *ncomp, char *root_name, char *msg,
                         size_t msg_size);

/* One entity of an IGES file as OpenCASCADE's IGES model holds it. */
typedef struct occt_iges_entity {
  int type, form;    /* entity type number (110, 116, 406 ...) and form */
  char label[9];     /* directory-entry label (8 characters, trimmed) */
  int subscript;     /* directory-entry subscript */
  char name[128];    /* name from a 406 form 15 property, "" when none */
  double p[6];       /* 116: x, y, z; 110: start x, y, z, end x, y, z; in metres */
} occt_iges_entity;

/* Read path with IGESControl_Reader (strict load, failing on syntax errors) and
 * list its point (116) and line (110) entities in file order. unit_flag gets the
 * global section's unit flag (2 = mm). *ent is malloc'd. Returns 0, or -1 with a
 * message in msg. */
int occt_iges_entities(const char *path, occt_iges_entity **ent, int *nent, int *unit_flag, char *msg,
                       size_t msg_size);

#ifdef __cplusplus
}
#endif
#endif
