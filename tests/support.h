/* support.h — helpers shared by the tests: scratch paths, running the hexi
 * executable, reading files. Include after <cmocka.h>'s prerequisites. */
#ifndef HEXI_TEST_SUPPORT_H
#define HEXI_TEST_SUPPORT_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "core/core.h"
#include "solver/solver.h"

/* Bundled files the tests read (data/ ships them with their licences). */
#define GAIT2392 HEXI_DATA_DIR "/models/gait2392_thelen2003muscle.osim"
#define KNEE_EXO HEXI_DATA_DIR "/examples/exo/knee_exo.yaml"
#define SQUAT HEXI_DATA_DIR "/examples/motion/squat.mot"
#define SQUAT_LOADS HEXI_DATA_DIR "/examples/motion/squat_external_loads.xml"
#define STUDIES HEXI_DATA_DIR "/examples/studies"
#define PIN_SLIDER HEXI_DATA_DIR "/../tests/data/pin_slider.osim"

struct body_model;
struct cadin_study;
struct body_kin;
struct body_dyn;
struct body_load;
struct body_eq;

/* Path of a scratch file in the build tree, unique per test executable:
 * HEXI_TEST_TMP/<prog>-<name>. Returns a static buffer (one of 8 rotating). */
const char *test_tmp(const char *name);
/* Run "HEXI_EXE args" through the shell, stdout and stderr to out_path (may be NULL: discarded).
 * Returns the exit code. */
int test_run_hexi(const char *args, const char *out_path);
/* The same with stdout to out_path and stderr to err_path (either may be NULL: discarded),
 * for commands whose stdout is machine-readable (--json). */
int test_run_hexi_split(const char *args, const char *out_path, const char *err_path);
/* Read a whole file into a NUL-terminated malloc'd buffer; NULL if unreadable. */
char *test_read_file(const char *path, size_t *len);
int test_file_exists(const char *path);
/* An OpenSim model compiled from path, or from text (named path in messages) when text is
 * not NULL; fails the test on any error. Free with body_model_destroy. */
struct body_model *test_load_model(const char *path, const char *text);
/* The study text written to the scratch file name and read (cadin_study_read); fails the test on
 * any error. Free with cadin_study_free. */
struct cadin_study *test_read_study(const char *name, const char *text);
/* Write text to path (replacing it); fails the test when it cannot. */
void test_write_text(const char *path, const char *text);
/* Value in the first data row of a CSV file under column name (text columns skipped);
 * NAN when the column is absent; fails the test when the file cannot be read. */
double test_csv_first(const char *path, const char *name);
/* Inverse dynamics by the recursion over the joint tree (an independent check of the
 * equations' net forces): tau (ncoord), the force each joint's parent exerts on its child
 * (njoint x 3) and its moment about the child-frame origin (njoint x 3), ground axes; dyn's
 * net body loads are filled on the way. kin and dyn hold the frame's kinematics and
 * dynamics. */
void test_tree_inverse_dynamics(const struct body_model *m, const struct body_kin *k, struct body_dyn *d, int nload,
                                const struct body_load *load, double *tau, double *joint_force, double *joint_moment);
/* Solve the recruitment of filled equations eq with the fast path and the frame policy's
 * fallback (solver_solve_frame; polynomial p = 3); the
 * solver problem and workspace are made on first use (*prob, *ws NULL) and reused; fails the
 * test unless optimal. The result's arrays belong to *ws. */
solver_result test_solve_eq(const struct body_eq *eq, solver_problem **prob, solver_workspace **ws);
/* Angle between two vectors, rad. */
double test_angle(const double a[3], const double b[3]);

/* Fail unless |a - b| <= tol, printing both in full precision (cmocka's
 * assert_float_equal compares floats, too coarse for tolerances below 1e-7). */
void test_assert_close(double a, double b, double tol, const char *expr, const char *file, int line);
#define assert_close(a, b, tol) test_assert_close((a), (b), (tol), #a, __FILE__, __LINE__)

#endif
