/* A fixed split of a loop over pthreads (no pool: sampling runs are short and
 * few, and starting two threads costs microseconds). */
#include "geom/parallel.h"

#include <pthread.h>

#include "geom/geom.h"

typedef struct block_job {
  geom_block_fn fn;
  void *ctx;
  int begin, end, worker;
} block_job;

static void *run_block(void *arg) {
  block_job *job = arg;
  job->fn(job->ctx, job->begin, job->end, job->worker);
  return NULL;
}

void geom_parallel_block(int n, int nthread, int worker, int *begin, int *end) {
  *begin = (int)((long long)n * worker / nthread);
  *end = (int)((long long)n * (worker + 1) / nthread);
}

void geom_parallel_for(int n, int nthread, geom_block_fn fn, void *ctx) {
  if (nthread < 1) nthread = 1;
  if (nthread > GEOM_MAX_THREADS) nthread = GEOM_MAX_THREADS;
  if (nthread > n) nthread = n > 0 ? n : 1;
  block_job jobs[GEOM_MAX_THREADS];
  pthread_t tid[GEOM_MAX_THREADS];
  int started[GEOM_MAX_THREADS] = {0};
  for (int w = 0; w < nthread; w++) {
    jobs[w].fn = fn;
    jobs[w].ctx = ctx;
    jobs[w].worker = w;
    geom_parallel_block(n, nthread, w, &jobs[w].begin, &jobs[w].end);
  }
  for (int w = 1; w < nthread; w++) started[w] = pthread_create(&tid[w], NULL, run_block, &jobs[w]) == 0;
  run_block(&jobs[0]);
  for (int w = 1; w < nthread; w++) {
    if (started[w])
      pthread_join(tid[w], NULL);
    else
      run_block(&jobs[w]);
  }
}
