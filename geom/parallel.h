/* parallel.h — private to geom: run a loop over [0, n) on a few threads.
 * Each thread gets one contiguous block, so results written by index are the
 * same for any thread count. */
#ifndef HEXI_GEOM_PARALLEL_H
#define HEXI_GEOM_PARALLEL_H

/* Work on items [begin, end) as worker number worker (0 .. nthread-1). */
typedef void (*geom_block_fn)(void *ctx, int begin, int end, int worker);

/* Split [0, n) into nthread contiguous blocks (fewer when n is small) and run fn
 * on each, block 0 on the calling thread; returns when all are done. When a
 * thread cannot be started its block runs on the calling thread. */
void geom_parallel_for(int n, int nthread, geom_block_fn fn, void *ctx);

/* Block bounds used by geom_parallel_for for a worker (for sizing per-worker output). */
void geom_parallel_block(int n, int nthread, int worker, int *begin, int *end);

#endif
