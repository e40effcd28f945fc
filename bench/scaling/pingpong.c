/* MPI ping-pong and allreduce latency on 2 ranks (issue 9, the scaling model's alpha, beta).
 *
 *   mpiexec -n 2 pingpong [SECONDS_PER_SIZE]        (default 0.1 s of ping-pong per size)
 *
 * Prints CSV on rank 0:
 *   pingpong,BYTES,REPS,HALF_RTT_MEDIAN_S,HALF_RTT_MIN_S      message sizes 8 B .. 4 MiB
 *   allreduce,DOUBLES,REPS,MEDIAN_S,MIN_S                     MPI_Allreduce(MPI_SUM) of 1, 4, 16 doubles
 *   allreduce_lor_int,1,REPS,MEDIAN_S,MIN_S                   the DEM step's rebuild vote (MPI_LOR of one int)
 * Each figure is measured in BATCHES batches of REPS round trips (or reductions); the batch means
 * are reduced to a median and a minimum (the minimum is the least disturbed by other work on a
 * shared machine). Half round trip = batch time / (2 REPS). REPS per size is set from the fastest of three
 * short trials so that one batch takes about SECONDS_PER_SIZE / BATCHES. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BATCHES 40

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* n round trips of `bytes` bytes between ranks 0 and 1; returns the elapsed time on rank 0 */
static double pingpong(char *buf, int bytes, int n, int rank)
{
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime();
  for (int i = 0; i < n; ++i) {
    if (rank == 0) {
      MPI_Send(buf, bytes, MPI_BYTE, 1, 1, MPI_COMM_WORLD);
      MPI_Recv(buf, bytes, MPI_BYTE, 1, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    } else {
      MPI_Recv(buf, bytes, MPI_BYTE, 0, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Send(buf, bytes, MPI_BYTE, 0, 2, MPI_COMM_WORLD);
    }
  }
  return MPI_Wtime() - t0;
}

/* n allreduces of `count` doubles (kind 0, MPI_SUM) or of one int (kind 1, MPI_LOR) */
static double allreduce(int kind, int count, int n)
{
  double in[16], out[16];
  int    vin = 0, vout;
  for (int k = 0; k < 16; ++k) in[k] = k;
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime();
  for (int i = 0; i < n; ++i) {
    if (kind == 0) MPI_Allreduce(in, out, count, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    else MPI_Allreduce(&vin, &vout, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  }
  return MPI_Wtime() - t0;
}

/* the same repetition count on both ranks: rank 0 decides */
static int agree(int n)
{
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return n;
}

static double min3(double a, double b, double c) { return a < b ? (a < c ? a : c) : (b < c ? b : c); }

static int reps_for(double trial_time, int trial_n, double batch_seconds)
{
  double per = trial_time / trial_n;
  int    n   = (int)(batch_seconds / (per > 1e-9 ? per : 1e-9));
  if (n < 10) n = 10;
  if (n > 200000) n = 200000;
  return n;
}

static void report(const char *what, long size, int reps, double *per_op)
{
  qsort(per_op, BATCHES, sizeof(double), cmp_double);
  printf("%s,%ld,%d,%.6e,%.6e\n", what, size, reps, per_op[BATCHES / 2], per_op[0]);
  fflush(stdout);
}

int main(int argc, char **argv)
{
  int rank, size;
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) {
    if (rank == 0) fprintf(stderr, "pingpong: run on exactly 2 ranks (got %d)\n", size);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  const double per_size = argc > 1 ? atof(argv[1]) : 0.1;
  const double batch    = per_size / BATCHES;
  const int    max_b    = 4 << 20;
  char        *buf      = malloc(max_b);
  memset(buf, 1, max_b);
  double t[BATCHES];

  if (rank == 0) printf("kind,size,reps,median_s,min_s\n");
  for (int b = 8; b <= max_b; b *= 2) {
    pingpong(buf, b, 10, rank); /* warm-up: connection set-up, page faults */
    const int n = agree(reps_for(min3(pingpong(buf, b, 20, rank), pingpong(buf, b, 20, rank), pingpong(buf, b, 20, rank)), 20, batch));
    for (int k = 0; k < BATCHES; ++k) t[k] = pingpong(buf, b, n, rank) / (2.0 * n);
    if (rank == 0) report("pingpong", b, n, t);
  }
  const int counts[3] = {1, 4, 16};
  for (int c = 0; c < 3; ++c) {
    allreduce(0, counts[c], 100);
    const int n = agree(reps_for(min3(allreduce(0, counts[c], 200), allreduce(0, counts[c], 200), allreduce(0, counts[c], 200)), 200, batch));
    for (int k = 0; k < BATCHES; ++k) t[k] = allreduce(0, counts[c], n) / n;
    if (rank == 0) report("allreduce", counts[c], n, t);
  }
  {
    allreduce(1, 1, 100);
    const int n = agree(reps_for(min3(allreduce(1, 1, 200), allreduce(1, 1, 200), allreduce(1, 1, 200)), 200, batch));
    for (int k = 0; k < BATCHES; ++k) t[k] = allreduce(1, 1, n) / n;
    if (rank == 0) report("allreduce_lor_int", 1, n, t);
  }
  free(buf);
  MPI_Finalize();
  return 0;
}
