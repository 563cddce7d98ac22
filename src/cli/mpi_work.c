/* Studies and charts across MPI ranks (mpi_work.h). Two lanes per thread
 * of every rank but 0: rank 0 sends an item index (tag ITEM), the rank sends
 * back the item's record (RECORD) or, if it could not compute it at all,
 * a message (FAIL); index UINT64_MAX releases the lane. Rank 0 hands out
 * items dynamically (a chart point costs 1 to 20 analyses, so a static
 * split would leave ranks idle). MPI is initialised THREAD_SERIALIZED and
 * every call is made under one lock; waits poll with short sleeps rather
 * than blocking, since MPI's blocking calls spin and would take a core
 * from the threads computing on a machine with as many cores as ranks. */
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "mpi_work.h"

int cli_mpi_begin(const char *plan_hash, int threads_given, int *threads, cli_item_fn compute, void *user,
                  size_t record_size, rq_remote *remote, int *status)
{
    if (cli_mpi_ranks() > 1 && !threads_given) *threads = cli_mpi_default_threads();
    if ((*status = cli_mpi_gate(0, plan_hash, *threads)) != 0) return 0;
    if (cli_mpi_rank() > 0) {
        *status = cli_mpi_serve(compute, user, record_size, *threads);
        return 0;
    }
    *remote = cli_mpi_lanes(record_size);
    return 1;
}

static size_t remote_items(void);

/* The ranks mpirun started, from its environment (Open MPI, then PMI and
 * PMIx launchers); 0 when not started by one. */
static int launched_ranks(void)
{
    const char *names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const char *v = getenv(names[i]);
        if (v && atoi(v) > 0) return atoi(v);
    }
    return 0;
}

void cli_mpi_describe(int threads, const char *what, char *buf, size_t size)
{
    if (cli_mpi_ranks() > 1)
        snprintf(buf, size, "%d ranks x %d thread%s, %zu %s on the other ranks", cli_mpi_ranks(), threads,
                 threads == 1 ? "" : "s", remote_items(), what);
    else
        snprintf(buf, size, "%d thread%s", threads, threads == 1 ? "" : "s");
}

#ifdef RQ_HAVE_MPI
#include <mpi.h>

#define TAG_ITEM(slot) (3 * (slot) + 1)
#define TAG_RECORD(slot) (3 * (slot) + 2)
#define TAG_FAIL(slot) (3 * (slot) + 3)
#define RELEASE UINT64_MAX
#define MAX_SLOTS 4096 /* threads per rank at most (as --threads): tags stay below MPI's guaranteed 32767 */
/* Two lanes per thread of a rank, taking turns to compute: the next item
 * is already there when one is finished, so neither rank 0's store (a
 * synced commit) nor the polling's latency leaves the thread idle. */
#define LANES_PER_THREAD 2

typedef struct lane {
    int rank, slot;
} lane;

/* The CLI's MPI session (the library holds no state; this process does). */
static struct {
    int active;    /* MPI initialised here */
    int rank, size, local_size;
    int gate_done; /* the gate was held (once: every rank takes part in it once) */
    int gated;     /* and passed: rank 0 runs, the others serve */
    int released;  /* rank 0 told every lane to stop */
    lane *lanes;
    int nlanes;
    size_t record_size;
    size_t remote_items; /* records received by rank 0's lanes */
    int stderr_fd; /* ranks but 0: the real stderr, for their own failures */
    pthread_mutex_t lock;
} mpi = {0, 0, 1, 1, 0, 0, 0, NULL, 0, 0, 0, -1, PTHREAD_MUTEX_INITIALIZER};

static void nap(long *ns)
{
    struct timespec t = {0, *ns};
    nanosleep(&t, NULL);
    if (*ns < 250000) *ns *= 2; /* 10 µs up to 0.25 ms: little latency, little CPU */
}

/* Wait for a message from src with one of two tags and receive it into buf
 * (at most size bytes). Returns which tag (0, 1), or -1 if it is longer. */
static int recv_polled(int src, int tag0, int tag1, void *buf, size_t size, size_t *got)
{
    long ns = 10000;
    for (;;) {
        pthread_mutex_lock(&mpi.lock);
        for (int t = 0; t < 2; t++) {
            int flag = 0, count = 0;
            MPI_Status st;
            MPI_Iprobe(src, t ? tag1 : tag0, MPI_COMM_WORLD, &flag, &st);
            if (!flag) continue;
            MPI_Get_count(&st, MPI_BYTE, &count);
            if (count < 0 || (size_t)count > size) {
                pthread_mutex_unlock(&mpi.lock);
                return -1;
            }
            MPI_Recv(buf, count, MPI_BYTE, src, t ? tag1 : tag0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            pthread_mutex_unlock(&mpi.lock);
            if (got) *got = (size_t)count;
            return t;
        }
        pthread_mutex_unlock(&mpi.lock);
        nap(&ns);
    }
}

static void send_polled(const void *buf, size_t size, int dest, int tag)
{
    MPI_Request rq;
    int done = 0;
    long ns = 10000;
    pthread_mutex_lock(&mpi.lock);
    MPI_Isend(buf, (int)size, MPI_BYTE, dest, tag, MPI_COMM_WORLD, &rq);
    MPI_Test(&rq, &done, MPI_STATUS_IGNORE);
    pthread_mutex_unlock(&mpi.lock);
    while (!done) {
        nap(&ns);
        pthread_mutex_lock(&mpi.lock);
        MPI_Test(&rq, &done, MPI_STATUS_IGNORE);
        pthread_mutex_unlock(&mpi.lock);
    }
}

int cli_mpi_start(int *argc, char ***argv)
{
    /* Only under mpirun with several ranks: a plain run stays MPI-free. */
    if (launched_ranks() < 2) return 0;
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "railquake: MPI_Init failed\n");
        return 1;
    }
    mpi.active = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi.size);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &mpi.local_size);
    MPI_Comm_free(&local);
    if (provided < MPI_THREAD_SERIALIZED) {
        if (mpi.rank == 0) fprintf(stderr, "railquake: this MPI cannot be used from threads (MPI_THREAD_SERIALIZED)\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (mpi.rank > 0) {
        fflush(stdout);
        fflush(stderr);
        mpi.stderr_fd = dup(STDERR_FILENO);
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0) {
            dup2(null, STDOUT_FILENO);
            dup2(null, STDERR_FILENO);
            close(null);
        }
    }
    return 0;
}

void cli_mpi_finish(void)
{
    if (!mpi.active) return;
    free(mpi.lanes);
    mpi.lanes = NULL;
    if (mpi.stderr_fd >= 0) close(mpi.stderr_fd);
    mpi.stderr_fd = -1;
    MPI_Finalize();
    mpi.active = 0;
}

int cli_mpi_ranks(void) { return mpi.active ? mpi.size : 1; }
static size_t remote_items(void) { return mpi.remote_items; }
int cli_mpi_rank(void) { return mpi.active ? mpi.rank : 0; }

int cli_mpi_default_threads(void)
{
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int n = (int)((cores > 0 ? cores : 1) / (mpi.local_size > 0 ? mpi.local_size : 1));
    if (n > rq_study_max_threads()) n = rq_study_max_threads();
    return n < 1 ? 1 : n > MAX_SLOTS ? MAX_SLOTS : n;
}

typedef struct gate_msg {
    int status, lanes;
    char hash[65];
} gate_msg;

int cli_mpi_gate(int status, const char *plan_hash, int threads)
{
    if (!mpi.active || mpi.gate_done) return status;
    mpi.gate_done = 1;
    gate_msg mine, *all = calloc((size_t)mpi.size, sizeof *all);
    memset(&mine, 0, sizeof mine);
    mine.status = status;
    mine.lanes = LANES_PER_THREAD * (threads > 0 ? threads : 1);
    snprintf(mine.hash, sizeof mine.hash, "%s", plan_hash ? plan_hash : "");
    if (!all) MPI_Abort(MPI_COMM_WORLD, 1); /* nothing sensible is left */
    MPI_Allgather(&mine, (int)sizeof mine, MPI_BYTE, all, (int)sizeof mine, MPI_BYTE, MPI_COMM_WORLD);
    int agreed = 0, who = -1;
    for (int r = 0; r < mpi.size && !agreed; r++)
        if (all[r].status) agreed = all[r].status, who = r;
    if (agreed && who > 0 && mpi.rank == 0)
        fprintf(stderr, "railquake: rank %d of %d stopped before the run (exit %d); run the same command without "
                        "mpirun to see why\n", who, mpi.size, agreed);
    for (int r = 1; r < mpi.size && !agreed; r++) {
        if (strcmp(all[r].hash, all[0].hash) != 0) {
            agreed = 2;
            if (mpi.rank == 0)
                fprintf(stderr, "railquake: rank %d built another plan (%.12s, rank 0 %.12s): every rank must "
                                "read the same inputs\n", r, all[r].hash, all[0].hash);
        }
    }
    if (!agreed) {
        mpi.gated = 1;
        int n = 0;
        for (int r = 1; r < mpi.size; r++) n += all[r].lanes;
        mpi.lanes = calloc((size_t)(n ? n : 1), sizeof *mpi.lanes);
        if (!mpi.lanes) MPI_Abort(MPI_COMM_WORLD, 1);
        for (int r = 1; r < mpi.size; r++)
            for (int k = 0; k < all[r].lanes; k++) mpi.lanes[mpi.nlanes++] = (lane){r, k};
    }
    free(all);
    return agreed;
}

/* Rank 0's side of a lane (rq_remote_fn). */
static int lane_run(void *user, int l, size_t item, void *record, size_t size, rq_error *err)
{
    (void)user;
    const lane *ln = &mpi.lanes[l];
    uint64_t msg = (uint64_t)item;
    send_polled(&msg, sizeof msg, ln->rank, TAG_ITEM(ln->slot));
    size_t got = 0;
    int t = recv_polled(ln->rank, TAG_RECORD(ln->slot), TAG_FAIL(ln->slot), record, size, &got);
    if (t == 0 && got == size) {
        pthread_mutex_lock(&mpi.lock);
        mpi.remote_items++;
        pthread_mutex_unlock(&mpi.lock);
        return 0;
    }
    if (t == 1) {
        char *text = record;
        text[got < size ? got : size - 1] = '\0';
        rq_error_set(err, RQ_ERR_IO, "rank %d: %s", ln->rank, text);
    } else {
        rq_error_set(err, RQ_ERR_IO, "rank %d: a record of the wrong size (another build?)", ln->rank);
    }
    return 1;
}

rq_remote cli_mpi_lanes(size_t record_size)
{
    rq_remote r = {0, NULL, NULL};
    if (!mpi.active || !mpi.gated || mpi.rank != 0 || record_size > INT_MAX) return r;
    mpi.record_size = record_size;
    r.lanes = mpi.nlanes;
    r.run = lane_run;
    return r;
}

typedef struct slot_arg {
    int slot;
    cli_item_fn compute;
    void *user;
    rq_motion_cache *cache;
    size_t size;
    pthread_mutex_t *turn; /* shared by the lanes of one thread: one computes at a time */
    int failed;
    pthread_t thread;
} slot_arg;

static void *slot_main(void *p)
{
    slot_arg *a = p;
    void *record = malloc(a->size);
    for (;;) {
        uint64_t item = RELEASE;
        if (recv_polled(0, TAG_ITEM(a->slot), TAG_ITEM(a->slot), &item, sizeof item, NULL) < 0 || item == RELEASE)
            break;
        rq_error e = {RQ_OK, ""};
        rq_status st = RQ_ERR_NOMEM;
        if (!record) {
            rq_error_set(&e, RQ_ERR_NOMEM, "out of memory");
        } else {
            pthread_mutex_lock(a->turn);
            st = a->compute(a->user, a->cache, (size_t)item, record, a->size, &e);
            pthread_mutex_unlock(a->turn);
        }
        if (st == RQ_OK) {
            send_polled(record, a->size, 0, TAG_RECORD(a->slot));
            continue;
        }
        send_polled(e.message, strlen(e.message) + 1, 0, TAG_FAIL(a->slot));
        a->failed = 1;
    }
    free(record);
    return NULL;
}

/* A failure that leaves a rank unable to answer its lanes: rank 0 would
 * wait for ever, so the last resort, after saying why. */
static void give_up(const char *what)
{
    char line[256];
    int n = snprintf(line, sizeof line, "railquake: rank %d: %s\n", mpi.rank, what);
    if (mpi.stderr_fd >= 0 && n > 0 && write(mpi.stderr_fd, line, (size_t)n) < 0) n = 0;
    MPI_Abort(MPI_COMM_WORLD, 1);
}

int cli_mpi_serve(cli_item_fn compute, void *user, size_t record_size, int threads)
{
    if (!mpi.active || !mpi.gated || mpi.rank == 0) return 1;
    if (threads < 1) threads = 1;
    /* Rank 0 decides when to stop (mpirun sends SIGTERM to every rank):
     * the item in hand is finished and sent. */
    void (*old_int)(int) = signal(SIGINT, SIG_IGN);
    void (*old_term)(int) = signal(SIGTERM, SIG_IGN);
    int nslots = LANES_PER_THREAD * threads;
    rq_motion_cache *cache = rq_motion_cache_create();
    slot_arg *a = calloc((size_t)nslots, sizeof *a);
    pthread_mutex_t *turns = calloc((size_t)threads, sizeof *turns);
    if (!cache || !a || !turns) give_up("out of memory");
    for (int t = 0; t < threads; t++)
        if (pthread_mutex_init(&turns[t], NULL) != 0) give_up("cannot create a lock");
    for (int k = 0; k < nslots; k++) {
        a[k] = (slot_arg){k, compute, user, cache, record_size, &turns[k / LANES_PER_THREAD], 0, 0};
        if (pthread_create(&a[k].thread, NULL, slot_main, &a[k]) != 0) give_up("cannot start a thread");
    }
    int status = 0;
    for (int k = 0; k < nslots; k++) {
        pthread_join(a[k].thread, NULL);
        if (a[k].failed) status = 1;
    }
    for (int t = 0; t < threads; t++) pthread_mutex_destroy(&turns[t]);
    free(turns);
    free(a);
    rq_motion_cache_free(cache);
    signal(SIGINT, old_int);
    signal(SIGTERM, old_term);
    return status;
}

int cli_mpi_end(int status)
{
    if (!mpi.active) return status;
    if (!mpi.gate_done) return cli_mpi_gate(status, NULL, 1);
    if (!mpi.gated) return status; /* the gate failed: every rank has its status */
    if (mpi.rank == 0 && !mpi.released) {
        uint64_t msg = RELEASE;
        for (int l = 0; l < mpi.nlanes; l++) send_polled(&msg, sizeof msg, mpi.lanes[l].rank, TAG_ITEM(mpi.lanes[l].slot));
        mpi.released = 1;
    }
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return status;
}

#else /* built without MPI: one process */

int cli_mpi_start(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    /* Every rank would run the whole study into the same files. */
    if (launched_ranks() < 2) return 0;
    const char *rank = getenv("OMPI_COMM_WORLD_RANK");
    if (!rank || atoi(rank) == 0)
        fprintf(stderr, "railquake: started by mpirun with %d ranks, but built without MPI (install libopenmpi-dev "
                        "and build again, or run without mpirun)\n", launched_ranks());
    return 2;
}
void cli_mpi_finish(void) {}
int cli_mpi_ranks(void) { return 1; }
static size_t remote_items(void) { return 0; }
int cli_mpi_rank(void) { return 0; }
int cli_mpi_default_threads(void) { return rq_study_max_threads(); }
int cli_mpi_gate(int status, const char *plan_hash, int threads)
{
    (void)plan_hash;
    (void)threads;
    return status;
}
rq_remote cli_mpi_lanes(size_t record_size)
{
    (void)record_size;
    rq_remote r = {0, NULL, NULL};
    return r;
}
int cli_mpi_serve(cli_item_fn compute, void *user, size_t record_size, int threads)
{
    (void)compute;
    (void)user;
    (void)record_size;
    (void)threads;
    return 1;
}
int cli_mpi_end(int status) { return status; }

#endif
