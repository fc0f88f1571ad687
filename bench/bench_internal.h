/* bench_internal.h — helpers shared by the benchmarks (private to bench/). */
#ifndef HEXI_BENCH_INTERNAL_H
#define HEXI_BENCH_INTERNAL_H

/* Median of x[0..n) (n >= 1); sorts x in place. */
double bench_median(double *x, int n);
/* The q-quantile (0 <= q <= 1) of x[0..n) sorted ascending (n >= 1), linear between order
 * statistics: bench_quantile(x, n, 0.5) is the median. */
double bench_quantile(const double *sorted, int n, double q);

#endif
