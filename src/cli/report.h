/* railquake command-line tool: a report written once as Markdown and once
 * as a self-contained HTML page. Each call writes the same element to both,
 * so the two cannot drift apart; text is escaped for each (HTML entities,
 * '|' in Markdown table cells). Used by `railquake paper`. */
#ifndef RQ_CLI_REPORT_H
#define RQ_CLI_REPORT_H

#include <stdio.h>

typedef struct report {
    FILE *md, *html; /* both owned by the caller */
    int in_list;     /* a bullet list is open */
    size_t columns;  /* columns of the open table; 0: none */
} report;

/* The page head (HTML) and the title (both). */
void report_begin(report *r, FILE *md, FILE *html, const char *title);
/* Close what is open and end the page. */
void report_end(report *r);

void report_heading(report *r, int level, const char *text); /* level 2 or 3 */
/* A paragraph of plain text (printf format). */
void report_para(report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A paragraph in bold, marked as a notice. */
void report_notice(report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* One bullet of a list (opened by the first, closed by any other element). */
void report_item(report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A preformatted block (inputs, assumptions). */
void report_pre(report *r, const char *text);
/* A table: its header, then rows of `columns` cells each. */
void report_table(report *r, size_t columns, const char *const *header);
void report_row(report *r, const char *const *cells);
/* An image file beside the report (relative path) with a caption and a
 * link to its data file. */
void report_figure(report *r, const char *image, const char *data, const char *caption);

#endif
