/* Two threads calling the same BLAS's dgemm at once, each on its own matrices: how many
   products differ from the one computed before the threads started? A BLAS that two threads
   may call at once gives 0 (sspq_workbench/blas_threads.py, docs/benchmarks/convert.md,
   "Fourth round").

     cc -O2 -o /tmp/blas_thread_race bench/blas_thread_race.c -lblas -lpthread
     /tmp/blas_thread_race 24 2000000                   # the system's libblas.so.3
     LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/blas /tmp/blas_thread_race 24 2000000

   Arguments: the matrix size n and the products per thread. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern void dgemm_(const char*, const char*, const int*, const int*, const int*, const double*,
                   const double*, const int*, const double*, const int*, const double*, double*,
                   const int*);

static int n = 24;
static long calls = 2000000;

typedef struct {
  double *a, *b, *c, *expected;
  long wrong;
} Job;

static void multiply(const Job* job, double* out) {
  const double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &n, &n, &n, &one, job->a, &n, job->b, &n, &zero, out, &n);
}

static void* run(void* arg) {
  Job* job = arg;
  for (long k = 0; k < calls; ++k) {
    multiply(job, job->c);
    if (memcmp(job->c, job->expected, sizeof(double) * n * n) != 0) job->wrong++;
  }
  return NULL;
}

int main(int argc, char** argv) {
  if (argc > 1) n = atoi(argv[1]);
  if (argc > 2) calls = atol(argv[2]);
  Job jobs[2];
  srand(1);
  for (int t = 0; t < 2; ++t) {
    double** arrays[] = {&jobs[t].a, &jobs[t].b, &jobs[t].c, &jobs[t].expected};
    for (int k = 0; k < 4; ++k) *arrays[k] = malloc(sizeof(double) * n * n);
    for (int i = 0; i < n * n; ++i) {
      jobs[t].a[i] = rand() / (double)RAND_MAX - 0.5;
      jobs[t].b[i] = rand() / (double)RAND_MAX - 0.5;
    }
    multiply(&jobs[t], jobs[t].expected);
    jobs[t].wrong = 0;
  }
  pthread_t threads[2];
  for (int t = 0; t < 2; ++t) pthread_create(&threads[t], NULL, run, &jobs[t]);
  for (int t = 0; t < 2; ++t) pthread_join(threads[t], NULL);
  printf("n=%d, %ld products per thread: wrong %ld and %ld\n", n, calls, jobs[0].wrong,
         jobs[1].wrong);
  return 0;
}
