/* Small dense linear algebra shared by the library (internal). */
#include <math.h>
#include <string.h>
#include "internal.h"

/* c = a·b for n×n row-major matrices (c must not alias a or b). */
static void matmul(int n, const double *a, const double *b, double *c)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int k = 0; k < n; k++) s += a[i * n + k] * b[k * n + j];
            c[i * n + j] = s;
        }
}

void rq_matrix_exp(int n, const double *m, double *e)
{
    double norm = 0.0; /* 1-norm */
    for (int j = 0; j < n; j++) {
        double col = 0.0;
        for (int i = 0; i < n; i++) col += fabs(m[i * n + j]);
        if (col > norm) norm = col;
    }
    /* scale to norm ≤ 1/2: 20 Taylor terms then reach the double round-off */
    int squarings = 0;
    double scale = 1.0;
    while (norm * scale > 0.5 && squarings < 60) {
        scale *= 0.5;
        squarings++;
    }
    double a[RQ_MATRIX_MAX * RQ_MATRIX_MAX], term[RQ_MATRIX_MAX * RQ_MATRIX_MAX], tmp[RQ_MATRIX_MAX * RQ_MATRIX_MAX];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            a[i * n + j] = m[i * n + j] * scale;
            term[i * n + j] = (i == j) ? 1.0 : 0.0;
            e[i * n + j] = term[i * n + j];
        }
    for (int k = 1; k <= 20; k++) {
        matmul(n, term, a, tmp);
        for (int i = 0; i < n * n; i++) {
            term[i] = tmp[i] / (double)k;
            e[i] += term[i];
        }
    }
    for (int s = 0; s < squarings; s++) {
        matmul(n, e, e, tmp);
        memcpy(e, tmp, (size_t)(n * n) * sizeof *e);
    }
}

int rq_text_equal_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        char ca = *a, cb = *b;
        if (ca >= 'A' && ca <= 'Z') ca = (char)(ca - 'A' + 'a');
        if (cb >= 'A' && cb <= 'Z') cb = (char)(cb - 'A' + 'a');
        if (ca != cb) return 0;
    }
    return *a == *b;
}

int rq_text_copy_span(char *dst, size_t n, const char *from, const char *to)
{
    size_t len = (size_t)(to - from);
    if (len >= n) return 0;
    memcpy(dst, from, len);
    dst[len] = '\0';
    return 1;
}
