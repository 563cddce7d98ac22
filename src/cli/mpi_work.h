/* Studies and charts across MPI ranks (issue 3, "Beyond one machine").
 *
 * Started by mpirun with more than one rank, every rank parses the same
 * command and builds the same plan; rank 0 alone opens the database, runs
 * the study and writes the outputs, and gives the library one remote lane
 * (railquake/remote.h) per thread of every other rank. A lane sends an
 * item's index to its rank and waits for the item's record (the library's
 * own bytes, rq_study_item_compute / rq_design_item_compute), so rank 0
 * hands out items one at a time as lanes and its own threads become free,
 * and stores every record with the code of a single-process run: the
 * database and outputs are those of one process, bit for bit.
 *
 * Without MPI (built without it, or not started by mpirun) every function
 * here is the single-process case: one rank, nothing to agree on. */
#ifndef RQ_CLI_MPI_WORK_H
#define RQ_CLI_MPI_WORK_H

#include <stddef.h>
#include "railquake.h"

/* In main, around a command that can run across ranks: start MPI if
 * mpirun started this process with several ranks, and finish it. Ranks
 * other than 0 have their standard output and error sent to /dev/null
 * (rank 0 speaks for the run; a rank's own failure is reported by rank 0).
 * Built without MPI, started by mpirun with several ranks: exit 2, since
 * every rank would run the whole study into the same files. */
int cli_mpi_start(int *argc, char ***argv); /* 0, or the status to exit with */
void cli_mpi_finish(void);

int cli_mpi_ranks(void); /* 1 without MPI */
int cli_mpi_rank(void);  /* 0 without MPI */
/* Threads per rank when --threads is not given under MPI: the cores of
 * this machine shared by its ranks (at least 1, at most what OpenMP would
 * use in this process: mpirun binds each of 2 ranks to a core). */
int cli_mpi_default_threads(void);

/* Every rank once, after its setup: status 0 if it is ready to run the
 * plan with this hash on `threads` threads. Returns 0 when every rank is
 * ready with the same plan (then rank 0 runs with cli_mpi_lanes and the
 * others call cli_mpi_serve), else the status to exit with (the first
 * failing rank's; rank 0 names a rank that failed alone, or a plan that
 * differs). */
int cli_mpi_gate(int status, const char *plan_hash, int threads);

/* Rank 0 after the gate: a lane per thread of every other rank. */
rq_remote cli_mpi_lanes(size_t record_size);

/* Compute item's record (rq_study_item_compute, rq_design_item_compute). */
typedef rq_status (*cli_item_fn)(void *user, rq_motion_cache *cache, size_t item, void *record, size_t size,
                                 rq_error *err);
/* Ranks but 0 after the gate: compute the items rank 0 sends on `threads`
 * threads until it has none left. Returns 0, or 1 on a failure here. */
int cli_mpi_serve(cli_item_fn compute, void *user, size_t record_size, int threads);

/* The above in the order sweep and chart use them, every rank just
 * before its run: the default threads (unless given), the gate, and then
 * on ranks but 0 serving items. Returns 1 when this process runs the
 * study (rank 0, or without MPI) with *remote set; 0 when it is done, with
 * *status what to exit with. */
int cli_mpi_begin(const char *plan_hash, int threads_given, int *threads, cli_item_fn compute, void *user,
                  size_t record_size, rq_remote *remote, int *status);

/* How the run was spread, for rank 0's summary: "2 threads", or under MPI
 * "2 ranks x 1 thread, 97 cases on the other ranks" (what = "cases"). */
void cli_mpi_describe(int threads, const char *what, char *buf, size_t size);

/* Every rank at the end of the command, whatever happened: the status to
 * exit with. Before the gate, it is the gate (with status); after it, rank
 * 0 releases the other ranks and every rank exits with rank 0's status. */
int cli_mpi_end(int status);

#endif
