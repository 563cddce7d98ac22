/* railquake — items of a study or chart computed elsewhere.
 *
 * rq_study_run and rq_design_run run their pending items (cases, chart
 * points) on threads here and, when given an rq_remote, on `lanes` more
 * that compute items somewhere else: another process, another machine
 * with the same build (the command-line tool's MPI ranks). The library
 * knows nothing of how: a lane is a function that sends item i away and
 * returns when the item's record is back. Items are handed out as lanes
 * and threads become free (a dynamic schedule: a chart point costs 1 to
 * 20 analyses), and every record, local or remote, is stored by the same
 * code one at a time: the database and results are those of a run here.
 *
 * A record is the bytes rq_study_item_compute (rq_design_item_compute)
 * writes for an item, rq_study_item_size (rq_design_item_size) of them:
 * the item's index, its result and its status and message (a failed
 * analysis or an input error is in the record, and stored or reported by
 * the run as it would be for an item computed here). Records are raw
 * memory: both ends must be the same build on the same architecture.
 */
#ifndef RAILQUAKE_REMOTE_H
#define RAILQUAKE_REMOTE_H

#include <stddef.h>
#include "railquake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Compute `item` on lane `lane` (0 .. lanes − 1) elsewhere and copy its
 * record (`size` bytes) into `record`. Called from a thread of the lane's
 * own, one call per lane at a time, lanes concurrently. Return 0 when the
 * record is in place; nonzero (with err filled) stops the run with that
 * error: running items finish, the rest are left for a later run. */
typedef int (*rq_remote_fn)(void *user, int lane, size_t item, void *record, size_t size, rq_error *err);

typedef struct rq_remote {
    int lanes;        /* items computed elsewhere at once; 0: none */
    rq_remote_fn run; /* NULL: none */
    void *user;       /* given to run */
} rq_remote;

#ifdef __cplusplus
}
#endif
#endif
