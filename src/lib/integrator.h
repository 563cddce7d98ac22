/* Internal: the integrators. Each drives the model from t = 0 (at rest)
 * to the end of the motion, locating every switch of the right-hand side,
 * and reports each accepted point to an observer. Integrators are
 * interchangeable behind this one function type. */
#ifndef RQ_INTEGRATOR_H
#define RQ_INTEGRATOR_H

#include "model.h"

/* Dense output over the last accepted step: the state at t in [t0, t1]. */
typedef void (*rq_interpolant)(void *ictx, double t, double *y);

typedef struct rq_observer {
    /* Every accepted step [t0, t1], integrated under mode, with its dense
     * output (peaks between step ends are found on it). */
    rq_status (*step)(void *ctx, double t0, double t1, const rq_mode *mode, rq_interpolant interp, void *ictx);
    /* t = 0 and every record sample, once each, in order (histories). */
    rq_status (*sample)(void *ctx, double t, const double *y, const rq_mode *mode);
    void *ctx;
} rq_observer;

typedef struct rq_integrator_options {
    double rtol, atol;
    long max_steps, max_events;
    const double *y0; /* initial state (NULL: at rest) */
} rq_integrator_options;

typedef rq_status (*rq_integrate_fn)(const rq_model *m, const rq_integrator_options *opt,
                                     const rq_observer *obs, rq_stats *stats, rq_error *err);

rq_status rq_integrate_arkode(const rq_model *m, const rq_integrator_options *opt,
                              const rq_observer *obs, rq_stats *stats, rq_error *err);

/* Our own Dormand–Prince 5(4) driver, same semantics (integrator_rk.c). */
rq_status rq_integrate_rk(const rq_model *m, const rq_integrator_options *opt,
                          const rq_observer *obs, rq_stats *stats, rq_error *err);
/* The same with a fixed step h (clipped at segment ends and switches, no
 * error control): for the order test only. */
rq_status rq_integrate_rk_fixed(const rq_model *m, const rq_integrator_options *opt, double h,
                                const rq_observer *obs, rq_stats *stats, rq_error *err);


#endif
