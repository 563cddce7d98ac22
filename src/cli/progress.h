/* railquake command-line tool: the one-line progress display of long work
 * on stderr (sweep, chart, paper): redrawn at most every 0.2 s, only on a
 * terminal and not with --quiet, cleared before the results print. */
#ifndef RQ_CLI_PROGRESS_H
#define RQ_CLI_PROGRESS_H

#include <stddef.h>

typedef struct cli_progress {
    int show;    /* stderr is a terminal and not --quiet */
    double last; /* elapsed at the last line, s */
    int drawn;   /* a line is on the screen */
} cli_progress;

void cli_progress_init(cli_progress *p, int quiet);
/* Start a line if one is due (the first, the final, or 0.2 s after the
 * last): "\rLABEL: DONE/TOTAL UNIT (R resumed)"; 0 if none is due, and
 * then nothing is to be printed. The caller may add ", ..." parts. */
int cli_progress_begin(cli_progress *p, double elapsed, int final, const char *label, size_t done, size_t total,
                       const char *unit, size_t resumed);
/* End the line: with rate_unit, ", R UNIT/s, T left" from the items run
 * now (done − resumed) over elapsed; without, ", E s". */
void cli_progress_end(cli_progress *p, double elapsed, size_t done, size_t total, size_t resumed,
                      const char *rate_unit);
void cli_progress_clear(cli_progress *p);

#endif
