/* SPDX-License-Identifier: MIT */
/* model_params: the model's types (the kind, the solver, the parameters of
 * one run, its result, the sampler and the stop hook) and the parameters
 * from a design: units to SI, derived values, the "auto" rules.  The
 * bottom of the model's rooms (model.h has the equations and the run).
 * Every function here is reentrant. */
#ifndef DEPLOYSIM_MODEL_PARAMS_H
#define DEPLOYSIM_MODEL_PARAMS_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "ground.h"

typedef enum model_kind { MODEL_AUTO = 0, MODEL_FULL, MODEL_REDUCED } model_kind;

const char *model_kind_name(model_kind k);
int model_kind_parse(const char *s, model_kind *k);

/* The method of a run (simulation.solver, --solver).  "exact": the closed
 * form between events (include/lti.h; the model is linear and time-
 * invariant within each mode), for every design without air drag or
 * gravity on a tilted hinge; "rodas4" (stiff, analytic Jacobian) and
 * "dp45" (the paper's RK45) integrate step by step.  "auto": see
 * model_params_pick_solver. */
typedef enum model_solver { SOLVER_AUTO = 0, SOLVER_DP45, SOLVER_RODAS4, SOLVER_EXACT } model_solver;

const char *model_solver_name(model_solver s);   /* "auto", "dp45", "rodas4", "exact" */
int model_solver_parse(const char *s, model_solver *out);

typedef enum model_outcome {
    OUTCOME_LATCHED = 0,  /* "latched": reached the latch angle              */
    OUTCOME_NOT_STARTED,  /* "not_started": the spring torque at the start
                             does not leave the friction and gear band     */
    OUTCOME_TIMEOUT,      /* "timeout": simulation.max_time reached while
                             still moving (or held by a decaying current)  */
    OUTCOME_RESTS,        /* "rests": comes to rest short of the latch,
                             never having turned back                      */
    OUTCOME_TURNED_BACK_RESTS,      /* "turned_back_rests": turned back
                             (max_angle), then came to rest                */
    OUTCOME_TURNED_BACK_OSCILLATES  /* "turned_back_oscillates": reversed at
                             least twice and still moving at max_time      */
} model_outcome;

/* The outcome's word: the one source for the summary, JSON/CSV and screen. */
const char *model_outcome_name(model_outcome o);

/* "At rest" without sticking: a run ends at rest when its energy about the
 * rest angle th_eq = th_pre - s (T_out + f n T_r) / k_s of the current
 * motion (w = 0, i = 0, the Coulomb torques at their kinetic values),
 *   V = 1/2 J w^2 + 1/2 k_s (th - th_eq)^2 + 1/2 g (k_t/k_e) L i^2,
 * falls below 1/2 k_s MODEL_REST_BAND^2: V never grows, so from then on
 * |th - th_eq| <= MODEL_REST_BAND.  Without motor Coulomb friction th_eq is
 * the same in both gear modes and J = J_out + n^2 J_r, g = 1 (the whole
 * system's energy); with it the approach can end only back-driving, and
 * J = J_out + n^2 J_r / eta_b, g = 1/eta_b (the back-driven mode's).  This
 * is how an overdamped approach, which never reaches w = 0, ends; the time
 * it does so does not depend on the solver's tolerance.  With gravity or a
 * harness (ground.h) U(th) - U(th_eq) takes their potentials, th_eq is a
 * root of the whole static torque (the one nearest where the motion
 * starts), and the band is on the local stiffness: V below 1/2 k_b
 * MODEL_REST_BAND^2, k_b = k_s + k_h + G cos(th_eq - th_down) - |G|
 * MODEL_REST_BAND (the potential's least curvature within the band; no
 * band where k_b <= 0), and with gravity |th - th_eq| < MODEL_REST_BAND as
 * well (it may have other wells).  A motion (a segment between events, or
 * the run's start) that begins inside the band has come to rest there. */
#define MODEL_REST_BAND (1e-3 * 3.14159265358979323846 / 180.0) /* rad: 0.001 deg */

/* Lock-up.  With latch.stiffness k > 0 the stop at th_latch is compliant
 * and the run goes on through the impacts.  The contact law is Modelica
 * Standard Library's Rotational.Components.ElastoBacklash (its
 * documentation: no torque pulling the bodies together, no jump of the
 * torque at first contact): with penetration x and its rate x',
 *   tau_c = k x, tau_d = d x',
 *   tau = 0 if x <= 0 or tau_c + tau_d <= 0, else tau_c + min(tau_c, tau_d),
 * so the damping part never exceeds the elastic part.  The stop acts with
 * x = th - th_latch; the pawl is a one-way stop at th_latch - free_play
 * that engages once the panel has passed it (DeployStructLib's
 * RotationalLock), with the same law and x = th_latch - free_play - th.
 * Contact starts, ends and the law's switches are events.  The cam
 * (latch.engage_torque over latch.engage_travel) acts like Coulomb
 * friction, opposing the motion, from th_latch - travel until the panel
 * first reaches the stop (then the pawl has dropped); it also acts with a
 * rigid latch.  The run ends when it has settled, or it sticks for good,
 * or at simulation.max_time.  Settled: the energy about its rest against
 * the stop or pawl, V = 1/2 J w^2 + U(th) - U(th_eq) (+ the inductance's
 * as above), with U the spring's, harness's, gravity's, contact's and
 * Coulomb potential and th_eq its minimum (U' = 0; with gravity the root
 * nearest where the motion starts), falls below 1/2 k_b MODEL_LATCH_BAND^2,
 * so that |th - th_eq| stays below the band.  The band's stiffness k_b =
 * k_s + k_h + G cos(th_eq - th_down) - |G| MODEL_LATCH_BAND is U's least
 * curvature within the band without the contact (k_s without harness and
 * gravity: the energy of a 0.01 deg offset on the spring); where gravity
 * makes it <= 0 the k of a contact holding across the whole band is added
 * (<= 0 still: no band).  With gravity |th - th_eq| < MODEL_LATCH_BAND as
 * well.  As before contact, a segment that starts inside the band has
 * settled at its start. */
#define MODEL_LATCH_BAND (1e-2 * 3.14159265358979323846 / 180.0) /* rad: 0.01 deg */

/* Every quantity the equations use, in SI, output side unless named _r. */
typedef struct model_params {
    double n, eta_f, eta_b;       /* ratio, forward / back-drive efficiency  */
    double R, R_ext, R_tot, L;    /* ohm, ohm, ohm, H (R, R_ext at the
                                     environment's temperature)              */
    double R_ext_label;           /* R_ext as given, the run's r_ext (0: R_ext)*/
    double R_ext_factor;          /* R_ext(T) / R_ext: 1 + tcr (T - T_ref,ext) */
    double k_e, k_t;              /* V s/rad, N m/A                           */
    double J_out, J_r;            /* J_panel + J_gear; rotor inertia         */
    double F_out, F_r;            /* F_hinge + F_gear; rotor viscous         */
    double T_out, T_r;            /* output-side (hinge, gear, harness) and
                                     motor Coulomb torques                   */
    double k_s, th_pre, th0, th_latch;
    double rtol, atol, max_time;
    size_t max_steps;
    model_kind requested;         /* from simulation.model                   */
    model_kind used;              /* FULL or REDUCED after "auto"            */
    model_solver solver_requested;/* from simulation.solver                  */
    model_solver solver;          /* DP45, RODAS4 or EXACT after "auto"
                                     (model_run takes AUTO as
                                     model_params_pick_solver)               */
    int fell_back;                /* set by model_params_fall_back            */
    int ground_path;              /* 1: the ground terms' code path even when
                                     every ground term is 0 (a test's lever:
                                     test_ground compares it with the plain
                                     path); 0 from model_params_from_design */
    /* The latch (see "Lock-up" below): latch.*, SI */
    double latch_k, latch_d;      /* contact stiffness, damping               */
    double latch_free_play;       /* rad: the pawl at th_latch - free_play    */
    double latch_impact_frac;     /* an impact: a contact begun at a closing
                                     speed >= this x the latch speed         */
    double latch_cam_T, latch_cam_travel; /* the pawl's cam: N m over rad     */
    double gear_rated_T, gear_peak_T; /* gearbox ratings, N m; NaN: not given */
    int latch_path;               /* 1: the latch code runs (a compliant stop
                                     or a cam); model_params_from_design sets
                                     it, a test may force it on a rigid latch
                                     to show it changes nothing               */
    /* The ground test's torques (include/ground.h), all 0 in orbit; the
       bearings' friction, the rig's friction (T_rig) and the harness's
       constant part (cold factor applied) are in T_out, the rig's inertia in
       J_out.  Output side:  + k_s (th_pre - th) - k_h (th - th_h)
       - G sin(th - th_down) - k_air w|w|. */
    double G, th_down;            /* gravity's amplitude m g r sin(tilt), N m */
    double k_air;                 /* air drag rho C_d b L^4 / 8, N m s^2/rad^2*/
    double k_h, th_h;             /* the harness's elastic part               */
    double T_rig;                 /* the offload rig's Coulomb torque, N m    */
} model_params;

/* Derived quantities, the sheet's formula rows (back-driving, f = 1/eta_b). */
typedef struct model_derived {
    double R, k_t;                /* R and k_t at environment.temperature     */
    double R_tot;                 /* R + R_ext                                */
    double J_tot;                 /* J_out + n^2 J_r / eta_b                  */
    double F_tot;                 /* F_out + n^2 F_r / eta_b                  */
    double c_motor;               /* n^2 k_t k_e / (eta_b R_tot), N m s/rad   */
    double c_tot;                 /* F_tot + c_motor                          */
    double tau_e;                 /* L / R_tot                                */
    double tau_mech_fast;         /* 1/max|lambda| of J s^2 + c s + k_s       */
    double tau_mech_slow;         /* 1/min|lambda|                            */
    double zeta;                  /* c_tot / (2 sqrt(k_s J_tot))              */
} model_derived;

/* Fill P from design D with external resistance R_EXT (use
 * design_get(d, S_CIRCUIT_REXT) for the design's own) and KIND (MODEL_AUTO
 * to follow simulation.model).  The "auto" rule: REDUCED when L = 0 or
 * L/R_tot < rtol * tau_mech_fast (the reduction's error, O(L/R_tot /
 * tau_mech_fast) relative, is then below the solver's tolerance), else
 * FULL.  The solver follows simulation.solver; "auto" is RODAS4 for the
 * full model and DP45 for the reduced.  D must be valid. */
ds_status model_params_from_design(const design *d, double r_ext, model_kind kind,
                                   model_params *p, diag *e);

/* The same with D's ground terms G given (ground_terms_from_design, which
 * succeeded): a caller that needs them for the margins too (a judged run
 * of a design it has just changed, as a Monte Carlo sample) derives them
 * once.  The same bits. */
ds_status model_params_from_design_ground(const design *d, const ground_terms *g, double r_ext, model_kind kind,
                                          model_params *p, diag *e);

/* P as model_params_from_design gives it at R_EXT, from BASE, which it gave
 * for the same design, kind and temperature at another R_ext: only what
 * R_ext changes is derived again (R_ext at the temperature, R_tot, the
 * "auto" model, the solver), so that a family of runs at many R_ext reads
 * the design once.  The same bits as model_params_from_design, and its
 * messages for an R_ext it refuses. */
ds_status model_params_at_rext(const model_params *base, double r_ext, model_params *p, diag *e);

/* 1 when P's model is linear and time-invariant within each mode (no air
 * drag, no gravity on a tilted hinge): the exact solver takes it. */
int model_params_linear(const model_params *p);

/* Pick the solver "auto" means for P (P->solver_requested AUTO): exact
 * when the model is linear between events (model_params_linear), else
 * Rodas4 for the full model and DP45 for the reduced; or the requested
 * one. */
void model_params_pick_solver(model_params *p);

/* Under "auto" (P->requested MODEL_AUTO), a full-model run the solver could
 * not finish is run again with the reduced model: switch P to it (and the
 * solver "auto" picks) and return 1; 0 when P was not picked by "auto".
 * No design that the reduced model can run then fails under "auto". */
int model_params_fall_back(model_params *p);

void model_derive(const model_params *p, model_derived *out);

typedef struct model_result {
    double r_ext;
    model_kind used;
    model_solver solver;          /* DP45, RODAS4 or EXACT: the one that ran
                                     (EXACT falls back to RODAS4 for a run with
                                     a mode its closed form does not take)    */
    int fell_back;                /* 1: "auto"'s full model failed, this is
                                     the reduced model's result (P's flag)    */
    model_outcome outcome;
    int deployed;                 /* outcome == OUTCOME_LATCHED               */
    double deploy_time;           /* s; NaN unless deployed                   */
    double latch_speed;           /* rad/s at the latch; NaN unless deployed  */
    double peak_speed;            /* rad/s, magnitude (either direction)      */
    double peak_current;          /* A, magnitude (the trajectory's current is
                                     negative while braking a deployment)     */
    double final_time, final_angle, final_speed, final_current;
    double max_angle;             /* rad: the largest angle reached           */
    double rest_angle;            /* rad: where it rests (the angle it stuck
                                     at, or th_eq of the final approach); NaN
                                     unless the outcome rests                 */
    double rest_time;             /* s: when it sticks for good, or enters the
                                     rest band for good (MODEL_REST_BAND); NaN
                                     unless the outcome rests                 */
    double latch_ke;              /* J: panel + gear + rotor kinetic energy at
                                     the latch, 1/2 (J_out + n^2 J_r) w^2, the
                                     rotor at full weight (0 unless deployed) */
    double latch_ke_panel;        /* J: panel and gear side only, 1/2 J_out w^2:
                                     what the latch itself must absorb        */
    /* Energy ledger over the run, J.  spring = released spring energy; the
       balance  spring = kinetic + magnetic + winding + external + viscous +
       coulomb + gear  holds when k_e = k_t in SI.                           */
    double e_spring, e_kinetic, e_magnetic, e_winding, e_external,
           e_viscous, e_coulomb, e_gear;
    /* ... + air + gravity + rig + harness: the ground test's entries, 0 in
       orbit.  air = work of the air drag; gravity = the rise in gravity's
       potential -G cos(th - th_down) (negative when the panel falls); rig =
       the offload trolley's friction work (its kinetic energy is in kinetic,
       its inertia in J_out); harness = elastic energy stored in the harness
       (its constant part's work is in coulomb). */
    double e_air, e_gravity, e_rig, e_harness;
    double e_latch_elastic;       /* J: stored in the stop and pawl at the end */
    double e_latch_damping;       /* J: dissipated by the contact law         */
    double e_latch_cam;           /* J: the cam's work                        */
    double energy_imbalance;      /* (spring - sum of the rest) / spring,
                                     the latch's and the ground's entries included       */
    /* Lock-up (latch.stiffness > 0; latch_compliant 0 and these NaN/0 when
       the latch is rigid). */
    int latch_compliant;
    double latch_peak_torque;     /* N m: largest contact torque (stop, pawl) */
    double gear_peak_torque;      /* N m: largest |torque| through the gear's
                                     output, f n tau_m, over the whole run    */
    double latch_rebound;         /* rad: largest th_latch - th after the
                                     first contact (>= 0)                     */
    size_t latch_impacts;         /* contacts begun, stop and pawl            */
    double latch_settle_time;     /* s: when it settled (NaN: not by max_time)*/
    double gear_rated_T, gear_peak_T; /* the design's ratings (NaN: none)     */
    size_t steps, rejected, rhs_evals, mode_switches;
    size_t reversals;             /* changes of direction of motion           */
    size_t sticks;                /* times it stuck at w = 0                   */
    int turned_back;              /* 1 if it ever moved backwards (w < 0)     */
} model_result;

/* One line for a run, with the outcome's word first ("rests at 65.40844 deg
 * after 196.02 s", ...); and a short one for the screen ("rests at 65.41 deg",
 * "turned_back_rests at 180 deg", "latched"). */
void model_outcome_describe(const model_result *r, char *buf, size_t len);
void model_outcome_short(const model_result *r, char *buf, size_t len);

/* Called with samples (t, theta, omega, current) on a uniform grid of step
 * DT from t = 0 (DT <= 0: at every accepted step), and at the final time.
 * Returns 0, MODEL_SAMPLE_COARSER to have the grid's step doubled from here
 * on (a bounded trace thins itself), or anything else to abort. */
typedef int (*model_sample_fn)(double t, double theta, double omega, double current,
                               void *user);
#define MODEL_SAMPLE_COARSER 2

/* The stop hook of a thread (model_stop_set in model.h). */
typedef int (*model_stop_fn)(double t, void *user);
typedef struct model_stop {
    model_stop_fn fn;
    void *user;
} model_stop;

#endif
