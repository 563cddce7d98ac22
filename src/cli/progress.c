/* The progress line of long work (progress.h). */
#include "progress.h"
#include <math.h>
#include <stdio.h>
#include <unistd.h>

void cli_progress_init(cli_progress *p, int quiet)
{
    p->show = isatty(STDERR_FILENO) && !quiet;
    p->last = 0.0;
    p->drawn = 0;
}

int cli_progress_begin(cli_progress *p, double elapsed, int final, const char *label, size_t done, size_t total,
                       const char *unit, size_t resumed)
{
    if (!p->show || (!final && p->drawn && elapsed - p->last < 0.2)) return 0;
    p->last = elapsed;
    fprintf(stderr, "\r%s: %zu/%zu %s", label, done, total, unit);
    if (resumed) fprintf(stderr, " (%zu resumed)", resumed);
    return 1;
}

static void format_duration(double s, char *buf, size_t size)
{
    if (!isfinite(s)) snprintf(buf, size, "?");
    else if (s < 90) snprintf(buf, size, "%.0f s", s);
    else if (s < 5400) snprintf(buf, size, "%.0f min", s / 60);
    else snprintf(buf, size, "%.1f h", s / 3600);
}

void cli_progress_end(cli_progress *p, double elapsed, size_t done, size_t total, size_t resumed,
                      const char *rate_unit)
{
    if (rate_unit) {
        double rate = elapsed > 0 ? (double)(done - resumed) / elapsed : 0.0;
        char left[32] = "?";
        if (rate > 0) format_duration((double)(total - done) / rate, left, sizeof left);
        fprintf(stderr, ", %.3g %s/s, %s left", rate, rate_unit, left);
    } else {
        fprintf(stderr, ", %.0f s", elapsed);
    }
    fputs("\033[K", stderr);
    fflush(stderr);
    p->drawn = 1;
}

void cli_progress_clear(cli_progress *p)
{
    if (p->show && p->drawn) {
        fputs("\r\033[K", stderr);
        fflush(stderr);
        p->drawn = 0;
    }
}
