/* railquake command-line tool: writing a design chart (the table, CSV and
 * gnuplot chart of rq_design's rows). Shared by `railquake chart` and
 * `railquake paper` (Figs. 5-6), so the two write the same rows. */
#ifndef RQ_CLI_OUTPUT_CHART_H
#define RQ_CLI_OUTPUT_CHART_H

#include <stdio.h>
#include "output.h"
#include "railquake.h"

#define KIP_N 4448.2216 /* N per kip */
#define FT_M 0.3048     /* m per ft */

/* Display units of weights and lengths. */
typedef struct chart_units {
    int si;
    double w, l;          /* N per weight unit, m per length unit */
    const char *wu, *lu;  /* "kip", "ft" or "kN", "m" */
} chart_units;

/* si = 0: kips and feet; 1: kN and metres. */
void chart_units_set(chart_units *u, int si);

/* The rows of every gap, or of the gap with this index. */
#define CHART_ALL_GAPS ((size_t)-1)

/* The code assumptions of row `row` (ASME, then EN 81) as lines starting with prefix. */
void chart_describe_codes(FILE *f, const rq_design *d, size_t row, const char *prefix);
/* "unconservative by 35 %", "conservative by 12 %" or "-" (ratio = code / dynamic). */
void chart_ratio_text(double ratio, char *buf, size_t size);
/* '#' lines (records, assumptions), a header of "name [unit]" columns and
 * one row per spacing x period (x gap). */
void chart_write_csv(FILE *f, const rq_design *d, const chart_units *u, const rq_config *cfg, const char *suite,
                     size_t gap);
/* The readable table of every row. */
void chart_write_table(FILE *f, const rq_design *d, const chart_units *u);
/* Weight against spacing, one curve per period, the ASME curve solid and
 * the EN 81 ones dashed, a panel per gap (or the one gap), the ASME
 * assumptions as the caption; title NULL: the default. */
rq_status chart_plot(out_file *o, const rq_design *d, const chart_units *u, size_t gap, const char *title,
                     rq_error *err);

#endif
