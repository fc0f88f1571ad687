/* bench_internal.h — helpers shared by the benchmarks (private to bench/). */
#ifndef HEXI_BENCH_INTERNAL_H
#define HEXI_BENCH_INTERNAL_H

/* Median of x[0..n) (n >= 1); sorts x in place. */
double bench_median(double *x, int n);

#endif
