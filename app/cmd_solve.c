/* hexi solve PROBLEM.json -o SOLUTION.json: one recruitment problem in, its solution out. */
#include "app/cli.h"
#include "solver/solver.h"

int cmd_solve(int argc, char **argv) {
  const char *method_text = "fast", *criterion_text = NULL, *out_path = NULL;
  int max_iter = solver_options_default().max_iter;
  const cli_opt opts[] = {
      {"solver", CLI_STRING, &method_text, 0, "fast|ipopt", NULL, "fast",
       "fast: dual Newton (polynomial) or GLPK LP (minmax); ipopt: the reference"},
      {"criterion", CLI_STRING, &criterion_text, 0, "poly:P|minmax", NULL, "the problem's, else poly:3",
       "recruitment criterion, 1 < P <= 5"},
      {"max-iter", CLI_INT, &max_iter, 0, "N", NULL, "200", "iteration limit of the fast path"},
      CLI_OPT_OUTPUT(&out_path, "SOLUTION.json", NULL, "where to write the solution (required)"),
      {0}};
  const char *pos[1];
  int npos;
  int rc = cli_parse("solve", "PROBLEM.json -o SOLUTION.json [options]",
                     "Solve one muscle recruitment problem (min criterion subject to C f = d, f >= 0 for unilateral\n"
                     "unknowns) given in JSON, and write the forces, activations, multipliers and KKT residuals.\n"
                     "Exit 0 when optimal; 1 when infeasible or not converged (the solution file says which, and\n"
                     "names the rows that cannot be balanced); 2 on bad input (nothing written).",
                     opts, argc, argv, pos, 1, 1, &npos);
  if (rc) return rc < 0 ? 0 : rc;
  hexi_error err;
  hexi_error_clear(&err);
  if (!out_path) {
    fprintf(stderr, "hexi solve: missing -o SOLUTION.json; see 'hexi solve --help'\n");
    return 2;
  }
  if (max_iter < 1) {
    fprintf(stderr, "hexi solve: --max-iter must be >= 1 (got %d); see 'hexi solve --help'\n", max_iter);
    return 2;
  }
  const char *outputs[] = {out_path}, *inputs[] = {pos[0]};
  if (hexi_output_paths_check(outputs, 1, inputs, 1, &err)) return cli_report("solve", &err);
  solver_options opt = solver_options_default();
  opt.max_iter = max_iter;
  solver_criterion crit;
  if (solver_method_parse(method_text, &opt.method, &err)) return cli_report("solve", &err);
  if (criterion_text && solver_criterion_parse(criterion_text, &crit, &err)) return cli_report("solve", &err);
  solver_problem *prob = NULL;
  if (solver_problem_read_json(pos[0], &prob, &err)) return cli_report("solve", &err);
  if (criterion_text) prob->criterion = crit;
  /* Ipopt's cost grows with the unknowns (2.5 s for the bundled seat's 8,360): say so before a long wait */
  if (opt.method == SOLVER_IPOPT && prob->n > CLI_IPOPT_WARN_UNKNOWNS)
    hexi_warn("%s: Ipopt on %d unknowns and %d equations can take many minutes (2.5 s for 8,360 unknowns measured, "
              "docs/performance.md); the fast path (--solver fast, the default) solves such problems in milliseconds",
              pos[0], prob->n, prob->m);
  solver_workspace *ws = solver_workspace_create(prob, &err);
  solver_result res;
  hexi_outfile out;
  int code = 0;
  /* the frame policy: the fast path, then the phase-1 LP or Ipopt when it does not finish */
  if (!ws || solver_solve_frame(prob, &opt, ws, &res, NULL, &err)) goto fail;
  if (hexi_outfile_open(&out, out_path, &err)) goto fail;
  if (solver_result_write_json(&res, out.fp, &err)) {
    hexi_outfile_abort(&out);
    char msg[sizeof err.msg];
    snprintf(msg, sizeof msg, "%s", err.msg);
    hexi_fail(&err, err.status, "%s: %s", out_path, msg);
    goto fail;
  }
  if (hexi_outfile_commit(&out, &err)) goto fail;
  if (res.status == SOLVER_OPTIMAL) {
    hexi_note("%s: optimal, objective %.10g, %d iterations (%s), %.3f ms; KKT primal %.2e stationarity %.2e "
              "complementarity %.2e",
              out_path, res.objective, res.iterations, solver_method_name(res.method), res.solve_ms, res.kkt_primal,
              res.kkt_stationarity, res.kkt_complementarity);
  } else if (res.status == SOLVER_INFEASIBLE) {
    fprintf(stderr, "hexi solve: infeasible: %d equation row(s) cannot be balanced by admissible forces:",
            res.ninfeasible_row);
    for (int k = 0; k < res.ninfeasible_row; k++) fprintf(stderr, " %d", res.infeasible_row[k]);
    fprintf(stderr, " (0-based); add residual actuators or check the loads; details in %s\n", out_path);
    code = 1;
  } else {
    fprintf(stderr, "hexi solve: %s after %d iterations; the solution in %s is not converged\n",
            solver_status_name(res.status), res.iterations, out_path);
    code = 1;
  }
  solver_workspace_destroy(ws);
  solver_problem_destroy(prob);
  return code;
fail:
  solver_workspace_destroy(ws);
  solver_problem_destroy(prob);
  return cli_report("solve", &err);
}
