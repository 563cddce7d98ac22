/* railquake command-line tool: writing a design chart (the table, the CSV
 * of its rows, its points, JSON, the gnuplot chart). Shared by `railquake
 * chart` and `railquake results`, so the two write the same thing for the
 * same chart. */
#ifndef RQ_CLI_OUTPUT_CHART_H
#define RQ_CLI_OUTPUT_CHART_H

#include <stdio.h>
#include "output.h"
#include "railquake.h"

/* The units of the table, CSV and chart. */
typedef struct chart_units {
    int si;
    double w, l;         /* N per weight unit, m per length unit */
    const char *wu, *lu; /* "kip", "ft" */
} chart_units;

/* "kips-ft" or "si" into u: 1; anything else: 0. */
int chart_units_parse(const char *text, chart_units *u);

/* The code assumptions of row `row` as lines starting with prefix. */
void chart_describe_codes(FILE *f, const rq_design *d, size_t row, const char *prefix);
/* One line per spacing × period × gap: '#' lines (suite, plan, records,
 * code assumptions), a header of "name [unit]" columns, the statistics,
 * each record's weight, the code weights and their ratios. */
void chart_write_csv(FILE *f, const rq_design *d, const chart_units *u);
/* The readable table of the rows. */
void chart_write_table(FILE *f, const rq_design *d, const chart_units *u);
/* One line per finished point: its indices, record, grid values, weight,
 * stress (MPa), analyses, converged, status, reason, finished_at. */
void chart_write_points_csv(FILE *f, const rq_design *d, const chart_units *u);
/* The chart, its rows and its finished points as JSON, SI units. */
void chart_write_json(FILE *f, const rq_design *d);
/* The chart, one panel per gap, drawn with gnuplot into o's temporary file. */
rq_status chart_write_plot(out_file *o, const rq_design *d, const chart_units *u, rq_error *err);

#endif
