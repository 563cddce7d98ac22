/* railquake command-line tool: the commands. Each returns the process exit
 * status: 0 success, 2 bad input, 1 failed analysis. */
#ifndef RQ_CLI_H
#define RQ_CLI_H

int cmd_run(int argc, char **argv);      /* railquake run [INPUT.ini] [--set k=v]... */
int cmd_params(int argc, char **argv);   /* railquake params */
int cmd_spectrum(int argc, char **argv); /* railquake spectrum RECORD */
int cmd_sweep(int argc, char **argv);    /* railquake sweep [INPUT.ini] --vary k=SPEC... */
int cmd_results(int argc, char **argv);  /* railquake results DB */
int cmd_chart(int argc, char **argv);    /* railquake chart [INPUT.ini] --suite FILE --spacing SPEC... */
int cmd_paper(int argc, char **argv);    /* railquake paper --out DIR [--records DIR] */

#endif
