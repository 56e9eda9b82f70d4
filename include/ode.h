/* ode: an adaptive explicit Runge-Kutta solver in the layers of GSL's odeiv2:
 *
 *   system   (ode_system)  right-hand side callback, dimension, parameters
 *   stepper  (ode_dp45_*)  Dormand-Prince 5(4) step with FSAL and a 4th-order
 *                          continuous extension (dense output)
 *   control  (ode_control) mixed rtol/atol error norm and PI step-size law
 *   driver   (ode_solve)   step limits, event location, error codes
 *
 * It knows nothing about panels or motors.
 */
#ifndef DEPLOYSIM_ODE_H
#define DEPLOYSIM_ODE_H

#include <stddef.h>

#define ODE_MAX_DIM 16

/* dy/dt = f(t, y).  Returns 0, or non-zero to abort the solve. */
typedef int (*ode_rhs_fn)(double t, const double *y, double *dydt, void *params);

typedef struct ode_system {
    ode_rhs_fn rhs;
    size_t dim;      /* number of states, <= ODE_MAX_DIM                       */
    size_t err_dim;  /* the first err_dim states enter the error norm; the rest
                        are quadratures (integrated, not step-controlling);
                        0 means all                                           */
    void *params;    /* handed to rhs and the event functions                 */
} ode_system;

typedef enum ode_status {
    ODE_OK = 0,           /* reached t_end                                    */
    ODE_STOPPED = 1,      /* a terminal event stopped the solve               */
    ODE_ERR_MAX_STEPS,    /* the hard step limit was reached                  */
    ODE_ERR_STEP_SIZE,    /* the step size fell below what t can resolve      */
    ODE_ERR_NONFINITE,    /* the state or its derivative became NaN/Inf       */
    ODE_ERR_CALLBACK,     /* rhs or a callback returned an error              */
    ODE_ERR_BADARG        /* invalid dimension, tolerances or interval        */
} ode_status;

const char *ode_status_text(ode_status s);

/* ---- stepper: Dormand-Prince 5(4) ---------------------------------------- */

/* One DP5(4) step from (t, y) with step h.  K is workspace for 7 stages of
 * dim doubles each (k[0] must already hold f(t, y): FSAL); on return
 * y_new holds the 5th-order solution, y_err the embedded error estimate and
 * k[6] = f(t+h, y_new), which is the next step's k[0].  Returns 0, or the
 * rhs's non-zero code. */
int ode_dp45_step(const ode_system *sys, double t, const double *y, double h,
                  double k[7][ODE_MAX_DIM], double *y_new, double *y_err);

/* Dense output over an accepted step [t0, t0+h]. */
typedef struct ode_dense {
    size_t dim;
    double t0, h;             /* the polynomial spans [t0, t0 + h]            */
    double t1;                /* valid up to t1 <= t0 + h (a step cut short
                                 by an event ends at the event)              */
    double r[5][ODE_MAX_DIM]; /* Hairer's rcont1..rcont5                      */
} ode_dense;

/* Build the dense output of the step just taken by ode_dp45_step. */
void ode_dense_build(ode_dense *d, size_t dim, double t0, double h,
                     const double *y0, const double *y1, double k[7][ODE_MAX_DIM]);

/* y(t) for t in [t0, t0+h] (4th order). */
void ode_dense_eval(const ode_dense *d, double t, double *y);

/* dy/dt of the interpolant at t; equals f(t0, y0) and f(t0+h, y1) at the ends. */
void ode_dense_deriv(const ode_dense *d, double t, double *dy);

/* One component of y(t), and of dy/dt (cheaper than a whole state). */
double ode_dense_eval1(const ode_dense *d, size_t i, double t);
double ode_dense_deriv1(const ode_dense *d, size_t i, double t);

/* ---- control ------------------------------------------------------------- */

typedef struct ode_control {
    double rtol, atol;
    double safety;      /* 0.9                                             */
    double fac_min;     /* 0.2: largest shrink per step                   */
    double fac_max;     /* 10: largest growth per step                     */
    double beta;        /* PI memory exponent, 0.04 (Hairer's DOPRI5)      */
    double err_old;     /* previous accepted error norm (PI memory)        */
    double log_err_old; /* its logarithm                                   */
} ode_control;

void ode_control_init(ode_control *c, double rtol, double atol);

/* The error norm  sqrt( 1/N sum_i (err_i / (atol + rtol max(|y_i|,|ynew_i|)))^2 )
 * over the first n components. */
double ode_error_norm(const ode_control *c, size_t n, const double *y,
                      const double *y_new, const double *y_err);

/* Step-size factor for the next step after a step with error norm ERR:
 *   accepted (err <= 1): fac = safety * err^-(1/5 - 0.75 beta) * err_old^beta
 *   rejected (err > 1):  fac = safety * err^-(1/5 - 0.75 beta), at most 1
 * clipped to [fac_min, fac_max].  Updates err_old when accepted. */
double ode_control_factor(ode_control *c, double err, int accepted);

/* ---- driver -------------------------------------------------------------- */

/* An event is a zero crossing of g(t, y).  DIRECTION: +1 only rising
 * (g goes from < 0 to >= 0), -1 only falling, 0 both. */
typedef double (*ode_event_fn)(double t, const double *y, void *params);

typedef enum ode_event_action {
    ODE_EVENT_CONTINUE = 0, /* record and go on                              */
    ODE_EVENT_STOP = 1,     /* end the solve at the event                    */
    ODE_EVENT_RESTART = 2   /* the handler changed the system's parameters or
                               state: restart the integration at the event
                               (new FSAL stage, no error memory)             */
} ode_event_action;

typedef struct ode_event {
    ode_event_fn g;
    int direction;
} ode_event;

/* Called at a located event with the state there (y may be modified when
 * returning ODE_EVENT_RESTART).  Returns an ode_event_action, or a negative
 * value to abort with ODE_ERR_CALLBACK. */
typedef int (*ode_event_handler)(int index, double t, double *y, void *user);

/* Called after each accepted step (and the final, truncated one) with the
 * step's dense output.  Returns 0, or non-zero to abort (ODE_ERR_CALLBACK). */
typedef int (*ode_step_callback)(const ode_dense *d, void *user);

typedef struct ode_options {
    double rtol, atol;
    double h0;          /* first step; 0: chosen automatically (Hairer)    */
    double hmax;        /* step cap; 0: none                               */
    size_t max_steps;   /* hard limit on attempted steps                   */
    double event_tol;   /* events located to this in t (1e-12)             */
} ode_options;

void ode_options_default(ode_options *o);

typedef struct ode_stats {
    size_t steps;       /* accepted steps                                  */
    size_t rejected;    /* rejected steps                                  */
    size_t rhs_evals;   /* right-hand-side evaluations                     */
    size_t events;      /* events located                                  */
    double t;           /* where the solve ended                           */
    int stop_event;     /* index of the event that stopped it, or -1       */
} ode_stats;

/* Integrate SYS from (t0, y) towards t_end (> t0).  On return y holds the
 * state at stats->t.  EVENTS may be NULL with nevents 0; HANDLER, STEP_CB may
 * be NULL.  USER is handed to both callbacks. */
ode_status ode_solve(const ode_system *sys, double t0, double *y, double t_end,
                     const ode_options *opt, const ode_event *events, size_t nevents,
                     ode_event_handler handler, ode_step_callback step_cb, void *user,
                     ode_stats *stats);

#endif
