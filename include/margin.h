/* SPDX-License-Identifier: MIT */
/* margin: the motorisation (torque) margin of the spring actuator over the
 * travel from the start angle to the latch, as two standards define it:
 *
 *   ECSS-E-ST-33-01C (6 March 2009), clause 4.7.5.3 and Table 4-2:
 *     Tmin = 2 (1.1 I + 1.2 S + 1.5 HM + f FR + f HY + f HA + 3 HD) + 1.25 TD + TL
 *     (f = 3 with the theoretical factors, 1.5 with the measured ones;
 *      4.7.5.3.1b, c), and the spring actuator's torque is multiplied by 0.8
 *     (4.7.5.3.2e), so   m_ECSS(th) = 0.8 k_s (th_pre - th) / Tmin - 1.
 *   NASA-STD-5017B (6 December 2022), equation 4-1 and Table 1:
 *     m_NASA(th) = T_avail / (FSf sum Tf + FSv sum Tv + FSa sum Ta) - 1
 *     with T_avail = k_s (th_pre - th) as it is, FSv = 3.00 (theory) or 2.50
 *     (test data: Table 1's development, qualification and acceptance rows).
 *
 * The margin is quasi-static, as both standards define it (ECSS 4.7.5.3.1f
 * leaves the kinetic energy of the moving parts out): the resistive torques
 * are the Coulomb ones -- hinge and gearhead friction, the motor's friction
 * referred to the output through the gear (n T_r / eta_b, the panel
 * back-driving the motor), all FR / "variable" -- and the harness torque
 * (HA / "variable": the constant part at the design's temperature, times
 * the cold factor, and the elastic part where it resists, ground.h).  The
 * margins are in-orbit quantities (ECSS 4.7.5.3.1b: "in-orbit worst-case
 * conditions", its note naming zero G): a ground test's gravity, air, rig
 * and gravity-loaded bearings are not in them.  Velocity-dependent torques (the damper's back-EMF
 * braking, viscous friction) are not resistive torques here, nor are
 * inertial terms (no customer-specified acceleration: I = TD = 0, Ta = 0);
 * TL = 0 (no deliverable output torque), S = HM = HY = HD = 0.  The margin is
 * computed at the output of the gear (NASA asks for both sides of a torque
 * multiplier; the motor side is not the actuator here).  Both margins must
 * be >= 0 (ECSS 4.7.5.3.2b, NASA eq. 4-1).  The source transcriptions and
 * what was not legible are in docs/datasheets.md, §2 and §3 (the ECSS
 * Tmin equation's coefficients on FR, HY, HA, HD were taken from Table 4-2).
 */
#ifndef DEPLOYSIM_MARGIN_H
#define DEPLOYSIM_MARGIN_H

#include "design.h"
#include "ground.h"

typedef enum margin_factors { MARGIN_THEORETICAL = 0, MARGIN_MEASURED } margin_factors;

/* "theoretical" / "measured", the values of margins.factors. */
const char *margin_factors_name(margin_factors f);

/* The JSON keys and the editions the factors come from. */
#define MARGIN_ECSS_KEY "ecss_e_st_33_01c"
#define MARGIN_NASA_KEY "nasa_std_5017b"
#define MARGIN_ECSS_CITE "ECSS-E-ST-33-01C (6 March 2009) 4.7.5.3, Table 4-2"
#define MARGIN_NASA_CITE "NASA-STD-5017B (6 December 2022) eq. 4-1, Table 1"

/* The torques that enter, output side, SI. */
typedef struct margin_inputs {
    double k_s, th_pre;           /* the spring actuator                      */
    double th0, th_latch;         /* the travel                               */
    double friction;              /* FR: hinge + gear + n T_r / eta_b, N m    */
    double harness;               /* HA: panel.harness_torque, N m, times the
                                     harness's cold factor (ground.h)        */
    double harness_k, harness_th; /* HA's elastic part: + harness_k (th -
                                     harness_th) where positive (resisting)  */
    margin_factors factors;
} margin_inputs;

/* One standard's result over the travel. */
typedef struct margin_value {
    double min;                   /* smallest margin; +inf with no resistance */
    double angle;                 /* rad where it occurs                      */
} margin_value;

typedef struct margin_report {
    int valid;                    /* 0: not computed (a result's default)     */
    margin_factors factors;
    margin_value ecss, nasa;
    double ecss_tmin;             /* N m, ECSS Tmin at ecss.angle             */
    double nasa_resist;           /* N m, NASA's factored resistive sum at
                                     nasa.angle                              */
} margin_report;

/* The inputs of design D (valid). */
void margin_inputs_from_design(const design *d, margin_inputs *in);

/* The two margins at angle TH (rad). */
void margin_at(const margin_inputs *in, double th, double *ecss, double *nasa);

/* The two margins at N >= 2 angles spaced evenly from th0 to th_latch (the
 * last exactly th_latch) into TH (rad), ECSS and NASA: the one sampling of
 * the curve, for the minimum and the plots. */
void margin_curve(const margin_inputs *in, size_t n, double *th, double *ecss, double *nasa);

/* Both margins' minimum over [th0, th_latch] and where it occurs. */
void margin_compute(const margin_inputs *in, margin_report *out);

/* The two together from a design. */
void margin_from_design(const design *d, margin_report *out);

/* The same with D's ground terms G given (ground_terms_from_design, which
 * succeeded; see model_params_from_design_ground). */
void margin_from_design_ground(const design *d, const ground_terms *g, margin_report *out);

/* A note naming the editions, clauses and factor set used and the
 * resistive torques that entered (every summary carries it). */
void margin_notes(const margin_report *m, const margin_inputs *in, diag_warnings *n);

/* margin_notes for design D. */
void margin_design_notes(const design *d, diag_warnings *n);

/* The standards' check for design D when requirements.motorisation_margin_min
 * is not given (a given one is judged as a requirement, study.h): a warning
 * for each margin below 0. */
void margin_design_warnings(const design *d, diag_warnings *w);

/* A warning when a margin is below REQUIRED (0 as the standards say). */
void margin_warnings(const margin_report *m, double required, diag_warnings *w);

#endif
