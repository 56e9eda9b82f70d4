/* SPDX-License-Identifier: MIT */
/* settings: the one typed table of every design value (key, dimension,
 * default, valid range, help).  It is the single source for the loader, the
 * --set option, export, the sheet's rows and the man page's FILES section.
 *
 * Threads: the table is constant; the unit factors are built once
 * (pthread_once); settings_suggest's answer is per thread.
 */
#ifndef DEPLOYSIM_SETTINGS_H
#define DEPLOYSIM_SETTINGS_H

#include <stddef.h>
#include <stdio.h>
#include "units.h"

typedef enum settings_type {
    SET_REAL,    /* a double in SI, parsed with its dimension            */
    SET_TEXT,    /* free text (a part's name)                            */
    SET_CHOICE,  /* one word of a fixed list (simulation.model)          */
    SET_COUNT    /* a positive whole number (simulation.max_steps)       */
} settings_type;

/* Flags of a setting. */
enum {
    SETF_REQUIRED = 1u << 0, /* no default: a design must give it           */
    SETF_MIN_OPEN = 1u << 1, /* the range is (min, max], not [min, max]     */
    SETF_DEFAULT_FROM = 1u << 2, /* default is another setting's value      */
    SETF_OPTIONAL = 1u << 3, /* a datasheet figure: no default, NaN = not given */
    SETF_DERIVABLE = 1u << 4 /* derived from datasheet figures when not given */
};

#define SETTINGS_NONE (-1)

/* X(id, group, name, type, dim, default_si, min_si, max_si, flags, display_unit, help)
 * default_from: see settings_default_from().  Ranges are inclusive unless
 * SETF_MIN_OPEN.  "display_unit" is the unit the sheet shows and export
 * comments; values are always stored in SI. */
#define SETTINGS_TABLE(X) \
    X(MOTOR_NAME,        "motor", "name", SET_TEXT, DIM_NONE, 0, 0, 0, 0, "", \
      "the motor's name as the vendor prints it") \
    X(MOTOR_SOURCE,      "motor", "source", SET_TEXT, DIM_NONE, 0, 0, 0, 0, "", \
      "the datasheet the values come from (series, edition or date)") \
    X(MOTOR_R,           "motor", "terminal_resistance", SET_REAL, DIM_RESISTANCE, 0, 0, 1e6, SETF_REQUIRED | SETF_MIN_OPEN | SETF_DERIVABLE, "ohm", \
      "terminal resistance R of the winding") \
    X(MOTOR_L,           "motor", "inductance", SET_REAL, DIM_INDUCTANCE, 0, 0, 10, 0, "uH", \
      "rotor (terminal) inductance L; 0 allows only the reduced model") \
    X(MOTOR_KE,          "motor", "back_emf_constant", SET_REAL, DIM_BACK_EMF, 0, 0, 100, SETF_REQUIRED | SETF_MIN_OPEN | SETF_DERIVABLE, "mV/rpm", \
      "back-EMF constant k_e (datasheets print mV/rpm; a speed constant in rpm/V is inverted)") \
    X(MOTOR_KT,          "motor", "torque_constant", SET_REAL, DIM_TORQUE_CONST, 0, 0, 100, SETF_REQUIRED | SETF_MIN_OPEN | SETF_DERIVABLE, "mNm/A", \
      "torque constant k_t; equals k_e in SI") \
    X(MOTOR_J,           "motor", "rotor_inertia", SET_REAL, DIM_INERTIA, 0, 0, 1, 0, "gcm^2", \
      "rotor inertia J_rotor, motor side") \
    X(MOTOR_F,           "motor", "viscous_friction", SET_REAL, DIM_VISCOUS, 0, 0, 1, SETF_DERIVABLE, "N m s/rad", \
      "viscous friction F_rotor, motor side") \
    X(MOTOR_TF,          "motor", "friction_torque", SET_REAL, DIM_TORQUE, 0, 0, 10, 0, "mNm", \
      "constant (Coulomb) friction torque M_R, motor side") \
    X(MOTOR_VN,          "motor", "nominal_voltage", SET_REAL, DIM_VOLTAGE, 0, 0, 1e4, SETF_OPTIONAL | SETF_MIN_OPEN, "V", \
      "datasheet: nominal voltage U_N") \
    X(MOTOR_N0,          "motor", "no_load_speed", SET_REAL, DIM_SPEED, 0, 0, 1e5, SETF_OPTIONAL | SETF_MIN_OPEN, "rpm", \
      "datasheet: no-load speed n_0 at the nominal voltage") \
    X(MOTOR_I0,          "motor", "no_load_current", SET_REAL, DIM_CURRENT, 0, 0, 1e3, SETF_OPTIONAL, "mA", \
      "datasheet: no-load current I_0") \
    X(MOTOR_TS,          "motor", "stall_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e4, SETF_OPTIONAL | SETF_MIN_OPEN, "mNm", \
      "datasheet: stall torque M_H at the nominal voltage") \
    X(MOTOR_IS,          "motor", "stall_current", SET_REAL, DIM_CURRENT, 0, 0, 1e5, SETF_OPTIONAL | SETF_MIN_OPEN, "A", \
      "datasheet: stall current at the nominal voltage") \
    X(MOTOR_TREF,        "motor", "reference_temperature", SET_REAL, DIM_TEMPERATURE, 293.15, 0, 1000, SETF_MIN_OPEN, "K", \
      "temperature at which R, k_e and k_t are given (FAULHABER sheets: 22 C, maxon: 25 C)") \
    X(MOTOR_ALPHA,       "motor", "winding_tempco", SET_REAL, DIM_TEMPCO, 0.00393, -0.1, 0.1, 0, "1/K", \
      "temperature coefficient alpha of R: R(T) = R (1 + alpha (T - T_ref)); copper 0.00393 /K") \
    X(MOTOR_BETA,        "motor", "magnet_tempco", SET_REAL, DIM_TEMPCO, 0, -0.1, 0.1, 0, "1/K", \
      "temperature coefficient beta of k_e and k_t: k(T) = k (1 + beta (T - T_ref))") \
    X(MOTOR_MASS,        "motor", "mass", SET_REAL, DIM_MASS, 0, 0, 1e3, SETF_OPTIONAL | SETF_MIN_OPEN, "g", \
      "datasheet: the motor's mass (the hardware trade, --select, adds it to the gearhead's; not used by the model)") \
    X(MOTOR_TAU_M,       "motor", "mechanical_time_constant", SET_REAL, DIM_TIME, 0, 0, 1e3, SETF_OPTIONAL | SETF_MIN_OPEN, "ms", \
      "datasheet: mechanical time constant tau_m (checked against R J / (k_e k_t))") \
    X(GEAR_NAME,         "gearbox", "name", SET_TEXT, DIM_NONE, 0, 0, 0, 0, "", \
      "the gearhead's name as the vendor prints it") \
    X(GEAR_SOURCE,       "gearbox", "source", SET_TEXT, DIM_NONE, 0, 0, 0, 0, "", \
      "the datasheet the values come from") \
    X(GEAR_N,            "gearbox", "ratio", SET_REAL, DIM_NONE, 0, 0, 1e5, SETF_REQUIRED | SETF_MIN_OPEN, "", \
      "reduction ratio n (motor turns per output turn)") \
    X(GEAR_ETA,          "gearbox", "efficiency", SET_REAL, DIM_NONE, 1, 0, 1, SETF_MIN_OPEN, "", \
      "forward efficiency eta_f (motor driving the output)") \
    X(GEAR_ETA_B,        "gearbox", "backdrive_efficiency", SET_REAL, DIM_NONE, 1, 0, 1, SETF_MIN_OPEN | SETF_DEFAULT_FROM, "", \
      "back-driving efficiency eta_b (output driving the motor); default: efficiency") \
    X(GEAR_J,            "gearbox", "inertia", SET_REAL, DIM_INERTIA, 0, 0, 1e3, 0, "kg m^2", \
      "gearhead inertia J_gear, output side") \
    X(GEAR_F,            "gearbox", "viscous_friction", SET_REAL, DIM_VISCOUS, 0, 0, 1e3, 0, "N m s/rad", \
      "gearhead viscous friction F_gear, output side") \
    X(GEAR_TF,           "gearbox", "friction_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e3, 0, "N m", \
      "gearhead constant friction torque, output side") \
    X(GEAR_RATED_T,      "gearbox", "rated_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e6, SETF_OPTIONAL | SETF_MIN_OPEN, "N m", \
      "datasheet: the gearhead's rated (continuous) output torque; a run whose gear_peak_torque_nm exceeds it is warned about") \
    X(GEAR_PEAK_T,       "gearbox", "peak_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e6, SETF_OPTIONAL | SETF_MIN_OPEN, "N m", \
      "datasheet: the gearhead's peak (intermittent) output torque; a run whose gear_peak_torque_nm exceeds it is warned about") \
    X(GEAR_MASS,         "gearbox", "mass", SET_REAL, DIM_MASS, 0, 0, 1e3, SETF_OPTIONAL | SETF_MIN_OPEN, "g", \
      "datasheet: the gearhead's mass without the motor (the hardware trade, --select; not used by the model)") \
    X(GEAR_BACKLASH,     "gearbox", "backlash", SET_REAL, DIM_ANGLE, 0, 0, 6.283185307179586, SETF_OPTIONAL | SETF_MIN_OPEN, "deg", \
      "datasheet: the gearhead's backlash at no load (reported by --select; not used by the model)") \
    X(PANEL_NAME,        "panel", "name", SET_TEXT, DIM_NONE, 0, 0, 0, 0, "", \
      "the panel's name") \
    X(PANEL_SOURCE,      "panel", "source", SET_TEXT, DIM_NONE, 0, 0, 0, 0, "", \
      "where the panel's values come from") \
    X(PANEL_MASS,        "panel", "mass", SET_REAL, DIM_MASS, 0, 0, 1e4, 0, "kg", \
      "panel mass m: gravity's torque m g r sin(tilt) sin(theta - down_angle) and the hinge bearings' load (0: no gravity effects)") \
    X(PANEL_J,           "panel", "inertia", SET_REAL, DIM_INERTIA, 0, 0, 1e6, SETF_REQUIRED | SETF_MIN_OPEN, "kg m^2", \
      "panel inertia J_panel about the hinge axis") \
    X(PANEL_F,           "panel", "hinge_friction", SET_REAL, DIM_VISCOUS, 0, 0, 1e3, 0, "N m s/rad", \
      "viscous hinge friction F_hinge") \
    X(PANEL_TF,          "panel", "hinge_friction_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e3, 0, "N m", \
      "constant hinge friction torque") \
    X(PANEL_HARNESS,     "panel", "harness_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e3, 0, "N m", \
      "constant resistive torque of the cable harness across the hinge (ECSS Table 4-2: HA)") \
    X(PANEL_CG,          "panel", "cg_distance", SET_REAL, DIM_LENGTH, 0, 0, 100, 0, "m", \
      "distance r of the panel's centre of mass from the hinge axis") \
    X(PANEL_WIDTH,       "panel", "width", SET_REAL, DIM_LENGTH, 0, 0, 100, 0, "m", \
      "plate width b along the hinge line (air drag)") \
    X(PANEL_LENGTH,      "panel", "length", SET_REAL, DIM_LENGTH, 0, 0, 100, 0, "m", \
      "plate length L from the hinge line to the tip (air drag rho C_d b L^4 w|w| / 8)") \
    X(PANEL_CD,          "panel", "drag_coefficient", SET_REAL, DIM_NONE, 1.28, 0, 10, 0, "", \
      "drag coefficient C_d of the plate; 1.28: flat plate normal to the flow (NASA Glenn, Shape Effects on Drag)") \
    X(PANEL_BEARING_MU,  "panel", "hinge_bearing_friction", SET_REAL, DIM_NONE, 0, 0, 2, 0, "", \
      "friction coefficient mu of the hinge bearings: torque mu r_pin m g (|cos tilt| (1 + 2 r / span) + sin tilt)") \
    X(PANEL_PIN_R,       "panel", "hinge_pin_radius", SET_REAL, DIM_LENGTH, 0, 0, 1, 0, "mm", \
      "radius r_pin of the hinge pin (bearing friction arm)") \
    X(PANEL_SPAN,        "panel", "hinge_span", SET_REAL, DIM_LENGTH, 0, 0, 100, 0, "m", \
      "distance between the two hinge bearings (they carry the gravity moment as a couple)") \
    X(PANEL_HARNESS_K,   "panel", "harness_stiffness", SET_REAL, DIM_STIFFNESS, 0, 0, 1e6, 0, "N m/rad", \
      "elastic part of the harness: torque -k_h (theta - harness_neutral_angle)") \
    X(PANEL_HARNESS_TH,  "panel", "harness_neutral_angle", SET_REAL, DIM_ANGLE, 0, -6.283185307179586, 6.283185307179586, 0, "deg", \
      "angle at which the harness's elastic torque is zero") \
    X(PANEL_HARNESS_COLD, "panel", "harness_cold_factor", SET_REAL, DIM_NONE, 1, 1, 1000, 0, "", \
      "harness torque and stiffness at harness_cold_temperature over their values at harness_reference_temperature (linear in T, 1 above the reference)") \
    X(PANEL_HARNESS_TCOLD, "panel", "harness_cold_temperature", SET_REAL, DIM_TEMPERATURE, 233.15, 0, 1000, SETF_MIN_OPEN, "K", \
      "temperature at which the harness stiffens by harness_cold_factor") \
    X(PANEL_HARNESS_TREF, "panel", "harness_reference_temperature", SET_REAL, DIM_TEMPERATURE, 293.15, 0, 1000, SETF_MIN_OPEN, "K", \
      "temperature at which harness_torque and harness_stiffness are given") \
    X(SPRING_K,          "spring", "stiffness", SET_REAL, DIM_STIFFNESS, 0, 0, 1e6, SETF_REQUIRED | SETF_MIN_OPEN, "N m/rad", \
      "torsional stiffness k_s of all springs together") \
    X(SPRING_PRE,        "spring", "preload_angle", SET_REAL, DIM_ANGLE, 0, -62.83185307179586, 62.83185307179586, SETF_REQUIRED, "deg", \
      "angle theta_pre at which the spring torque is zero") \
    X(DEPLOY_START,      "deployment", "start_angle", SET_REAL, DIM_ANGLE, 0, -6.283185307179586, 6.283185307179586, 0, "deg", \
      "stowed angle the panel starts from, at rest") \
    X(DEPLOY_LATCH,      "deployment", "latch_angle", SET_REAL, DIM_ANGLE, 1.5707963267948966, -6.283185307179586, 6.283185307179586, 0, "deg", \
      "angle at which the panel latches") \
    X(LATCH_K,           "latch", "stiffness", SET_REAL, DIM_STIFFNESS, 0, 0, 1e9, 0, "N m/rad", \
      "contact stiffness of the end stop at deployment.latch_angle (MSL ElastoBacklash law); 0 = rigid: the run ends at the latch angle") \
    X(LATCH_D,           "latch", "damping", SET_REAL, DIM_VISCOUS, 0, 0, 1e6, 0, "N m s/rad", \
      "contact damping of the end stop and the pawl") \
    X(LATCH_FREE_PLAY,   "latch", "free_play", SET_REAL, DIM_ANGLE, 0, 0, 0.5235987755982988, 0, "deg", \
      "how far the panel may fall back from the stop before the pawl (a one-way stop at latch_angle - free_play) holds it") \
    X(LATCH_IMPACT_FRAC, "latch", "impact_threshold", SET_REAL, DIM_NONE, 0.01, 0, 1, 0, "", \
      "latch_impacts counts a contact (stop or pawl) begun at a closing speed of at least this fraction of the latch speed (the first contact's); 0 counts every contact") \
    X(LATCH_CAM_T,       "latch", "engage_torque", SET_REAL, DIM_TORQUE, 0, 0, 1e3, 0, "N m", \
      "the pawl's cam: a torque resisting the motion over the engagement travel, until the panel reaches the stop") \
    X(LATCH_CAM_TRAVEL,  "latch", "engage_travel", SET_REAL, DIM_ANGLE, 0, 0, 1.5707963267948966, 0, "deg", \
      "the cam acts over [latch_angle - engage_travel, latch_angle]") \
    X(CIRCUIT_REXT,      "circuit", "external_resistance", SET_REAL, DIM_RESISTANCE, 0, 0, 1e9, 0, "ohm", \
      "external resistor R_ext across the motor terminals") \
    X(CIRCUIT_TCR,       "circuit", "resistor_tempco", SET_REAL, DIM_TEMPCO, 0, -0.1, 0.1, 0, "ppm/K", \
      "temperature coefficient of R_ext (\"50 ppm/K\"), about circuit.reference_temperature") \
    X(CIRCUIT_TREF,      "circuit", "reference_temperature", SET_REAL, DIM_TEMPERATURE, 293.15, 0, 1000, SETF_MIN_OPEN, "K", \
      "temperature at which R_ext is given") \
    X(ENV_T,             "environment", "temperature", SET_REAL, DIM_TEMPERATURE, 293.15, 0, 1000, SETF_MIN_OPEN, "K", \
      "temperature of the mechanism during the deployment (\"-40 C\", \"233.15 K\")") \
    X(ENV_G,             "environment", "gravity", SET_REAL, DIM_ACCELERATION, 0, 0, 100, 0, "m/s^2", \
      "gravitational acceleration g: 0 in orbit, 9.81 m/s^2 for a ground test") \
    X(ENV_TILT,          "environment", "hinge_tilt", SET_REAL, DIM_ANGLE, 0, 0, 3.141592653589793, 0, "deg", \
      "angle of the hinge axis from the vertical: 0 = vertical (gravity loads the bearings only), 90 deg = horizontal") \
    X(ENV_DOWN,          "environment", "down_angle", SET_REAL, DIM_ANGLE, 0, -6.283185307179586, 6.283185307179586, 0, "deg", \
      "panel angle theta at which its centre of mass hangs lowest (gravity's torque is zero there)") \
    X(ENV_RHO,           "environment", "air_density", SET_REAL, DIM_DENSITY, 0, 0, 2000, 0, "kg/m^3", \
      "density rho of the air around the panel: 0 in orbit, about 1.2 kg/m^3 in a lab at sea level") \
    X(OFFL_MASS,         "offloader", "mass", SET_REAL, DIM_MASS, 0, 0, 1e4, 0, "kg", \
      "mass of the offload trolley moving with the panel (inertia m r^2)") \
    X(OFFL_R,            "offloader", "radius", SET_REAL, DIM_LENGTH, 0, 0, 100, 0, "m", \
      "radius from the hinge axis at which the trolley is attached") \
    X(OFFL_F,            "offloader", "friction", SET_REAL, DIM_FORCE, 0, 0, 1e6, 0, "N", \
      "Coulomb friction force of the trolley on its track (torque F r)") \
    X(REQ_TIME_MIN,      "requirements", "deploy_time_min", SET_REAL, DIM_TIME, 0, 0, 1e6, SETF_OPTIONAL, "s", \
      "requirement: deployment takes at least this long (not given: no requirement)") \
    X(REQ_TIME_MAX,      "requirements", "deploy_time_max", SET_REAL, DIM_TIME, 0, 0, 1e6, SETF_OPTIONAL, "s", \
      "requirement: the panel latches within this time") \
    X(REQ_LATCH_SPEED,   "requirements", "latch_speed_max", SET_REAL, DIM_SPEED, 0, 0, 1e6, SETF_OPTIONAL, "deg/s", \
      "requirement: highest angular speed at the latch") \
    X(REQ_LATCH_ENERGY,  "requirements", "latch_energy_max", SET_REAL, DIM_ENERGY, 0, 0, 1e6, SETF_OPTIONAL, "mJ", \
      "requirement: highest kinetic energy at the latch (latch_kinetic_energy_j)") \
    X(REQ_LATCH_SPEED_MIN, "requirements", "latch_speed_min", SET_REAL, DIM_SPEED, 0, 0, 1e6, SETF_OPTIONAL, "deg/s", \
      "requirement: lowest angular speed at the latch (the pawl's capture side)") \
    X(REQ_LATCH_ENERGY_MIN, "requirements", "latch_energy_min", SET_REAL, DIM_ENERGY, 0, 0, 1e6, SETF_OPTIONAL, "mJ", \
      "requirement: lowest kinetic energy at the latch (latch_kinetic_energy_j; the capture side)") \
    X(REQ_LATCH_TORQUE,  "requirements", "latch_torque_max", SET_REAL, DIM_TORQUE, 0, 0, 1e6, SETF_OPTIONAL, "N m", \
      "requirement: highest contact torque at the latch (latch_peak_torque_nm; needs latch.stiffness > 0)") \
    X(REQ_GEAR_TORQUE,   "requirements", "gear_torque_max", SET_REAL, DIM_TORQUE, 0, 0, 1e6, SETF_OPTIONAL, "N m", \
      "requirement: highest torque through the gearhead's output (gear_peak_torque_nm; needs latch.stiffness > 0)") \
    X(REQ_LATCH_REBOUND, "requirements", "latch_rebound_max", SET_REAL, DIM_ANGLE, 0, 0, 6.283185307179586, SETF_OPTIONAL, "deg", \
      "requirement: largest fall-back from the stop after the first contact (latch_rebound_deg; needs latch.stiffness > 0)") \
    X(REQ_PEAK_CURRENT,  "requirements", "peak_current_max", SET_REAL, DIM_CURRENT, 0, 0, 1e5, SETF_OPTIONAL, "A", \
      "requirement: highest motor current magnitude during the deployment") \
    X(REQ_PEAK_SPEED,    "requirements", "peak_speed_max", SET_REAL, DIM_SPEED, 0, 0, 1e6, SETF_OPTIONAL, "deg/s", \
      "requirement: highest angular speed during the deployment") \
    X(REQ_MOTOR_MARGIN,  "requirements", "motorisation_margin_min", SET_REAL, DIM_NONE, 0, -1, 1e3, SETF_OPTIONAL, "", \
      "requirement: smallest motorisation margin (ECSS-E-ST-33-01C 4.7.5.3 and NASA-STD-5017B eq. 4-1, the smaller); not given: 0 as the standards say, checked as a warning") \
    X(SIM_MODEL,         "simulation", "model", SET_CHOICE, DIM_NONE, 0, 0, 0, 0, "", \
      "auto, full (with L) or reduced (L -> 0)") \
    X(SIM_SOLVER,        "simulation", "solver", SET_CHOICE, DIM_NONE, 0, 0, 0, 0, "", \
      "auto, exact (closed form between events), dp45 (explicit, the paper's RK45) or rodas4 (stiff)") \
    X(SIM_RTOL,          "simulation", "rtol", SET_REAL, DIM_NONE, 1e-8, 1e-14, 1e-2, 0, "", \
      "relative tolerance of the solver") \
    X(SIM_ATOL,          "simulation", "atol", SET_REAL, DIM_NONE, 1e-10, 1e-16, 1, SETF_MIN_OPEN, "", \
      "absolute tolerance of the solver (rad, rad/s, A)") \
    X(SIM_MAX_TIME,      "simulation", "max_time", SET_REAL, DIM_TIME, 600, 0, 1e6, SETF_MIN_OPEN, "s", \
      "simulated time after which a panel that has not latched is reported") \
    X(SIM_MAX_STEPS,     "simulation", "max_steps", SET_COUNT, DIM_NONE, 5e6, 1, 1e8, 0, "", \
      "hard limit on solver steps per run; reaching it is an error") \
    X(MARGIN_FACTORS,    "margins", "factors", SET_CHOICE, DIM_NONE, 0, 0, 0, 0, "", \
      "motorisation factor set: theoretical (analysis) or measured (resistive torques measured at worst case)")

typedef enum settings_id {
#define SETTINGS_ENUM(id, g, n, t, d, def, lo, hi, f, u, h) S_##id,
    SETTINGS_TABLE(SETTINGS_ENUM)
#undef SETTINGS_ENUM
    S_COUNT
} settings_id;

typedef struct settings_info {
    const char *group;        /* libconfig group: "motor"                     */
    const char *name;         /* key inside the group: "terminal_resistance"  */
    settings_type type;
    units_dim dim;
    double def;               /* default in SI (unused if SETF_REQUIRED)      */
    double min, max;          /* valid range in SI                            */
    unsigned flags;
    const char *display_unit; /* unit shown on screen and in export comments  */
    const char *help;         /* one line                                     */
} settings_info;

/* The table, indexed by settings_id. */
extern const settings_info settings_table[S_COUNT];

/* ---- companion tables: the facts about a key besides its row, keyed by
 * its id (a new key adds rows here as it needs them; the rows of
 * SETTINGS_TABLE keep their format) ---------------------------------------- */

/* The groups, in file order (files, export and the sheet list them so). */
#define SETTINGS_GROUPS(G) \
    G(motor) G(gearbox) G(panel) G(spring) G(deployment) G(latch) G(circuit) G(environment) G(offloader) \
    G(requirements) G(simulation) G(margins)

/* The words of each SET_CHOICE key, the default first: C(id, words...).  A
 * word's index is its enum value: model_kind, model_solver (model.h) and
 * margin_factors (margin.h) list their values in these orders. */
#define SETTINGS_CHOICES(C) \
    C(SIM_MODEL, "auto", "full", "reduced") \
    C(SIM_SOLVER, "auto", "dp45", "rodas4", "exact") \
    C(MARGIN_FACTORS, "theoretical", "measured")

/* Each SETF_DEFAULT_FROM key and the key whose value is its default:
 * D(id, from). */
#define SETTINGS_DEFAULT_FROM(D) \
    D(GEAR_ETA_B, GEAR_ETA)

/* The group names, in file order, NULL-terminated. */
extern const char *const settings_groups[];

/* The choices of a SET_CHOICE setting, NULL-terminated, the default first
 * (SETTINGS_CHOICES); NULL for any other setting. */
const char *const *settings_choices(int id);

/* The index of WORD among ID's choices (its enum value), or -1. */
int settings_choice_index(int id, const char *word);

/* Look up "group.name"; SETTINGS_NONE if unknown. */
int settings_find(const char *group, const char *name);
int settings_find_dotted(const char *dotted);

/* SI per display unit of ID (units_parse of "1 <display_unit>", computed
 * once for the table); 1 without a display unit. */
double settings_display_factor(settings_id id);

/* For SETF_DEFAULT_FROM: the setting whose value is the default. */
settings_id settings_default_from(settings_id id);

/* The known key closest to GROUP.NAME (edit distance), for "did you mean",
 * as "group.name" in a static buffer; NULL when nothing is close.  With
 * GROUP NULL, NAME is matched against every dotted key and group name. */
const char *settings_suggest(const char *group, const char *name);

/* Write the man page's FILES table (roff) for every setting to OUT. */
void settings_write_man(FILE *out);
#endif
