/* A PD station keeper as a native FMI 2.0 co-simulation FMU, compiled by the FMI tests
 * (tests/fmi/native.py) against the FMI 2.0 headers fmpy ships (fmpy/c-code).
 *
 * Observer: dead reckoning on the DVL's bottom velocity (rotated by its mounting yaw and the
 * IMU heading), corrected by gated HiPAP fixes (lever arm removed). Control: PD per axis in
 * BODY, tau = -Kp e - Kd nu; allocation f = A tau (A, the pseudo-inverse of the thruster
 * configuration, is a parameter set from the test case); thrust f = c |c| T_max inverted to c.
 * Parameter crash_at: at t >= crash_at the FMU dereferences NULL (SIGSEGV), as a native
 * FMU with a bug would, to show that the bench survives it (process: own). */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define N_THRUSTERS 5
#define N_DOF 4 /* X, Y, Z, N */

/* value references: the order of modelDescription.xml (tests/fmi/native.py) */
enum {
    IN_HIPAP_N, IN_HIPAP_E, IN_IMU_HEADING, IN_IMU_R, IN_DEPTH, IN_DVL_U, IN_DVL_V, IN_DVL_W,
    IN_SP_N, IN_SP_E, IN_SP_D, IN_SP_PSI,
    P_KP_XY, P_KD_XY, P_KP_Z, P_KD_Z, P_KP_PSI, P_KD_PSI, P_ARM_X, P_ARM_Y, P_ARM_Z_DEPTH,
    P_DVL_YAW, P_GAIN, P_GATE, P_CRASH_AT,
    P_ALLOC, /* N_THRUSTERS * N_DOF, row-major */
    P_FWD = P_ALLOC + N_THRUSTERS * N_DOF,
    P_REV = P_FWD + N_THRUSTERS,
    OUT_THRUSTER = P_REV + N_THRUSTERS,
    OUT_EST_N = OUT_THRUSTER + N_THRUSTERS, OUT_EST_E, OUT_EST_D, OUT_EST_PSI,
    N_REALS
};
enum { IN_MODE, N_INTEGERS };
enum { IN_HIPAP_NEW, IN_HIPAP_VALID, IN_DVL_VALID, IN_IMU_VALID, IN_DEPTH_NEW, N_BOOLEANS };

typedef struct {
    fmi2Real r[N_REALS];
    fmi2Integer i[N_INTEGERS];
    fmi2Boolean b[N_BOOLEANS];
    double x[3], nu[4], psi;
    int have_fix, have_depth, rejected;
} Keeper;

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions* cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)guid; (void)resources; (void)cb; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    Keeper* k = calloc(1, sizeof(Keeper));
    if (!k) return NULL;
    double start[] = {60.0, 340.0, 120.0, 600.0, 20.0, 60.0, -0.65, 0.0, 0.2, 0.0, 0.25, 2.5, 1e300};
    memcpy(&k->r[P_KP_XY], start, sizeof start);
    for (int j = 0; j < N_THRUSTERS; j++) k->r[P_FWD + j] = k->r[P_REV + j] = 1.0;
    return k;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean sd, fmi2Real stop) {
    (void)c; (void)td; (void)tol; (void)t0; (void)sd; (void)stop;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Keeper* k = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= N_REALS) return fmi2Error; v[j] = k->r[vr[j]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Keeper* k = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= N_REALS) return fmi2Error; k->r[vr[j]] = v[j]; }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Keeper* k = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= N_INTEGERS) return fmi2Error; v[j] = k->i[vr[j]]; }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Keeper* k = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= N_INTEGERS) return fmi2Error; k->i[vr[j]] = v[j]; }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Keeper* k = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= N_BOOLEANS) return fmi2Error; v[j] = k->b[vr[j]]; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Keeper* k = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= N_BOOLEANS) return fmi2Error; k->b[vr[j]] = v[j]; }
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n ? fmi2Error : fmi2OK;
}

static double wrap(double a) { return fmod(fmod(a + M_PI, 2 * M_PI) + 2 * M_PI, 2 * M_PI) - M_PI; }

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior) {
    (void)no_set_prior;
    Keeper* k = c;
    double* r = k->r;
    if (t >= r[P_CRASH_AT]) {
        volatile int* nowhere = NULL;
        *nowhere = 1; /* SIGSEGV: the bench must survive it */
    }
    /* observer */
    if (k->b[IN_IMU_VALID]) { k->psi = r[IN_IMU_HEADING]; k->nu[3] = r[IN_IMU_R]; }
    if (k->b[IN_DVL_VALID]) {
        double cy = cos(r[P_DVL_YAW]), sy = sin(r[P_DVL_YAW]);
        k->nu[0] = cy * r[IN_DVL_U] - sy * r[IN_DVL_V];
        k->nu[1] = sy * r[IN_DVL_U] + cy * r[IN_DVL_V];
        k->nu[2] = r[IN_DVL_W];
    }
    double cp = cos(k->psi), sp = sin(k->psi);
    k->x[0] += h * (cp * k->nu[0] - sp * k->nu[1]);
    k->x[1] += h * (sp * k->nu[0] + cp * k->nu[1]);
    k->x[2] += h * k->nu[2];
    if (k->b[IN_HIPAP_NEW] && k->b[IN_HIPAP_VALID]) {
        double zn = r[IN_HIPAP_N] - (cp * r[P_ARM_X] - sp * r[P_ARM_Y]);
        double ze = r[IN_HIPAP_E] - (sp * r[P_ARM_X] + cp * r[P_ARM_Y]);
        double dn = zn - k->x[0], de = ze - k->x[1];
        if (!k->have_fix || k->rejected >= 5) {
            k->x[0] = zn; k->x[1] = ze; k->have_fix = 1; k->rejected = 0;
        } else if (hypot(dn, de) < r[P_GATE]) {
            k->x[0] += r[P_GAIN] * dn; k->x[1] += r[P_GAIN] * de; k->rejected = 0;
        } else {
            k->rejected++;
        }
    }
    if (k->b[IN_DEPTH_NEW]) {
        double z = r[IN_DEPTH] - r[P_ARM_Z_DEPTH];
        k->x[2] = k->have_depth ? k->x[2] + 0.3 * (z - k->x[2]) : z;
        k->have_depth = 1;
    }
    /* control */
    double tau[N_DOF] = {0, 0, 0, 0};
    if (k->i[IN_MODE] == 1 && k->have_fix && k->have_depth) {
        double sp_n = isnan(r[IN_SP_N]) ? k->x[0] : r[IN_SP_N];
        double sp_e = isnan(r[IN_SP_E]) ? k->x[1] : r[IN_SP_E];
        double sp_d = isnan(r[IN_SP_D]) ? k->x[2] : r[IN_SP_D];
        double sp_psi = isnan(r[IN_SP_PSI]) ? k->psi : r[IN_SP_PSI];
        double en = k->x[0] - sp_n, ee = k->x[1] - sp_e;
        double ex = cp * en + sp * ee, ey = -sp * en + cp * ee;
        /* the position error saturated at 2 m: a 10 m step is made at a bounded speed */
        ex = fmax(-2.0, fmin(2.0, ex));
        ey = fmax(-2.0, fmin(2.0, ey));
        tau[0] = -r[P_KP_XY] * ex - r[P_KD_XY] * k->nu[0];
        tau[1] = -r[P_KP_XY] * ey - r[P_KD_XY] * k->nu[1];
        tau[2] = -r[P_KP_Z] * (k->x[2] - sp_d) - r[P_KD_Z] * k->nu[2];
        tau[3] = -r[P_KP_PSI] * wrap(k->psi - sp_psi) - r[P_KD_PSI] * k->nu[3];
    }
    for (int j = 0; j < N_THRUSTERS; j++) {
        double f = 0;
        for (int d = 0; d < N_DOF; d++) f += r[P_ALLOC + j * N_DOF + d] * tau[d];
        double cmd = f >= 0 ? sqrt(f / r[P_FWD + j]) : -sqrt(-f / r[P_REV + j]);
        r[OUT_THRUSTER + j] = fmax(-1.0, fmin(1.0, cmd));
    }
    r[OUT_EST_N] = k->x[0]; r[OUT_EST_E] = k->x[1]; r[OUT_EST_D] = k->x[2]; r[OUT_EST_PSI] = k->psi;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* n) {
    (void)c; (void)s; (void)n;
    return fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)c; (void)s; (void)b; (void)n;
    return fmi2Error;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate* s) {
    (void)c; (void)b; (void)n; (void)s;
    return fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dv[], fmi2Real dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)v;
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)v;
    return fmi2Error;
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* v) {
    (void)c; (void)s; (void)v;
    return fmi2Discard;
}
