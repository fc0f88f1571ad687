/* study_private.h — what study.c and variant.c share inside the study module. */
#ifndef HEXI_STUDY_PRIVATE_H
#define HEXI_STUDY_PRIVATE_H

#include "study/study.h"

enum { STUDY_LINK_WELD = 0, STUDY_LINK_DUMMY_JOINT = 1 };

/* One free column of a dummy-segment or ideal-assistance link: a weld direction (a unit force
 * along ground axis dir at body_a's origin, or a unit moment) or reaction dir of human joint
 * `joint` (its basis wrench, parent on child, at its child-frame origin), on body_a and the
 * opposite on body_b. */
typedef struct study_link {
  int type, body_a, body_b, joint, dir;
  char name[128];
} study_link;

typedef struct study_links {
  int n, cap;
  study_link *link;            /* (n) */
  body_extra_column *extra;    /* (n), names pointing into link */
} study_links;

/* The links of the study's variant (none unless dummy segments or ideal assistance), and the
 * exoskeleton joints they switch off (no_reaction, njoint, set to 1). HEXI_EINPUT naming the
 * segment when one is tied to no human body or two segments' bodies are not joined by one
 * moving joint. */
hexi_status study_links_build(study *s, const cadin_study *sp, study_links *links, int *no_reaction, hexi_error *err);
void study_links_free(study_links *links);
/* Fill the links' columns (extra columns first_extra ..) for the frame, after body_eq_fill. */
void study_links_fill(const study_link *link, int n, body_eq *eq, const body_kin *kin, const body_dyn *dyn,
                      int first_extra);

#endif
