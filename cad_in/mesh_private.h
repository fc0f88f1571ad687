/* mesh_private.h — pieces of the mesh importer shared by the files of cad_in/
 * (private to the module; the public API is cad_in.h). */
#ifndef HEXI_CAD_IN_MESH_PRIVATE_H
#define HEXI_CAD_IN_MESH_PRIVATE_H

#include "cad_in/cad_in.h"
#include "core/core.h"

#include <stdint.h>

/* ---------------------------------------------------------------- reading */

/* cadin_mesh_load_report in this process: assimp runs here. Used by the child process
 * that cadin_mesh_load_report forks (mesh_child.c), and directly when
 * HEXI_MESH_IN_PROCESS=1. Checks the file (cadin_check_mesh_file) first. */
hexi_status cadin_mesh_load_in_process(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh,
                                       cadin_mesh_report *report, hexi_error *err);
/* The checks made before assimp opens a file: exists, not a directory, readable, a
 * known format by extension, not empty. */
hexi_status cadin_check_mesh_file(const char *path, hexi_error *err);

/* ---------------------------------------------------------------- welding */

/* Welds vertices by exact position: two corners become one vertex when their
 * coordinates are bit for bit equal (after -0 is made +0). CAD STL writers repeat
 * each shared corner with identical digits (ASCII) or identical floats (binary),
 * so exact equality welds them whatever the facet normals say, and never merges
 * two distinct points however close. An open-addressing hash table over the
 * coordinate bits; written here because assimp's JoinIdenticalVertices compares
 * normals too, and no installed library offers a plain positional weld for C. */
typedef struct cadin_welder {
  size_t mask;  /* table size - 1 (table size a power of two >= 2 x capacity) */
  int *slot;    /* vertex id per table slot, -1 when empty (mask + 1) */
  double *vert; /* welded vertex positions, caller-owned (capacity x 3) */
  int capacity; /* room in vert, vertices */
  int nvert;    /* vertices so far */
} cadin_welder;

/* Prepare a welder writing into vert (room for capacity vertices).
 * Returns HEXI_ECOMPUTE (and fills err) when out of memory. */
hexi_status cadin_welder_init(cadin_welder *w, double *vert, int capacity, hexi_error *err);
/* Id of the vertex at p, adding it when new. The caller guarantees room (at most
 * capacity distinct points) and finite coordinates. */
int cadin_welder_add(cadin_welder *w, const double p[3]);
/* Free the table (not vert). Accepts a zeroed or freed welder. */
void cadin_welder_free(cadin_welder *w);

/* Triangles with numerically zero area: |(b - a) x (c - a)| at most this times the
 * longest edge squared (twice the area over the longest edge squared, i.e. the
 * height-to-length ratio of the triangle). 1e-12 catches exact collinear corners
 * and double rounding of them, but keeps the long thin slivers (aspect 1e4 and
 * more) that CAD tessellators legitimately produce. */
#define CADIN_DEGENERATE_REL 1e-12

/* Remove triangles whose welded corners repeat a vertex (counted in *nrepeated)
 * or whose area is numerically zero (counted in *nzero), then remove vertices no
 * triangle uses. Keeps the order of what remains. HEXI_ECOMPUTE when out of memory. */
hexi_status cadin_mesh_drop_degenerate(hexi_mesh *mesh, int *nrepeated, int *nzero, hexi_error *err);

/* ---------------------------------------------------------------- units in files */

/* COLLADA <asset><unit meter="..." name="..."/>: metres per file unit in *meter
 * (1 when the element is absent, as the COLLADA spec says) and a short unit name
 * ("m", "mm", "cm", "in", or the file's name attribute). Streams the XML and stops
 * at the first <unit>, so large files cost little. */
hexi_status cadin_collada_unit(const char *path, double *meter, char *name, size_t name_size, hexi_error *err);

/* What hexi needs from a 3MF package that assimp 5.2 ignores: the unit attribute
 * of <model> (default millimeter) and the name attribute of each <object>. */
typedef struct cadin_3mf_info {
  double unit_scale;   /* metres per model unit */
  char unit[16];       /* "um", "mm", "cm", "in", "ft" or "m" */
  int nobject;         /* objects with a name attribute */
  int *object_id;      /* their id attribute (nobject) */
  char **object_name;  /* their name attribute (nobject) */
} cadin_3mf_info;

/* Read the 3D model part of a 3MF package (the target of the 3dmodel
 * relationship in _rels/.rels, else 3D/3dmodel.model in any letter case). */
hexi_status cadin_3mf_read(const char *path, cadin_3mf_info *info, hexi_error *err);
/* Free what cadin_3mf_read allocated. Accepts a zeroed info. */
void cadin_3mf_free(cadin_3mf_info *info);

#endif
