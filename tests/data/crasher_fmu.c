/* A minimal FMI 2.0 co-simulation FMU for tests/master_faults.rs: output
 * y = t; from t >= `at` (vr 1, s) fmi2DoStep misbehaves as `mode` (vr 2)
 * says: 1 abort(), 2 write through a NULL pointer (SIGSEGV), 3 sleep `sleep`
 * (vr 3) seconds per step (slow, for Ctrl-C; a signal cuts the sleep short),
 * 4 never return from t >= at (a hang; signals do not end it), 0 nothing. Built by the test
 * with the system C compiler; only the calls the master makes are real. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef int fmi2Status; /* 0 OK, 3 Error */
typedef unsigned int fmi2ValueReference;

typedef struct { double t, at, sleep; int mode; } C;

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
fmi2Component fmi2Instantiate(const char *name, int type, const char *guid, const char *res, const void *cb, int vis, int log) {
    (void)name; (void)type; (void)res; (void)cb; (void)vis; (void)log;
    if (guid == NULL || strcmp(guid, "{crasher-0001}") != 0) return NULL;
    C *c = calloc(1, sizeof(C));
    c->at = 0.2; c->mode = 1; c->sleep = 0.002;
    return c;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetDebugLogging(fmi2Component c, int on, size_t n, const char *const cats[]) { (void)c; (void)on; (void)n; (void)cats; return 0; }
fmi2Status fmi2SetupExperiment(fmi2Component c, int tol_def, double tol, double start, int stop_def, double stop) {
    (void)tol_def; (void)tol; (void)stop_def; (void)stop; ((C *)c)->t = start; return 0;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double v[]) {
    C *s = c;
    for (size_t i = 0; i < n; i++) v[i] = vr[i] == 0 ? s->t : vr[i] == 1 ? s->at : vr[i] == 3 ? s->sleep : 0.0;
    return 0;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double v[]) {
    C *s = c;
    for (size_t i = 0; i < n; i++) { if (vr[i] == 1) s->at = v[i]; else if (vr[i] == 3) s->sleep = v[i]; else return 3; }
    return 0;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) {
    for (size_t i = 0; i < n; i++) v[i] = vr[i] == 2 ? ((C *)c)->mode : 0;
    return 0;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) {
    for (size_t i = 0; i < n; i++) { if (vr[i] == 2) ((C *)c)->mode = v[i]; else return 3; }
    return 0;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) { (void)c; (void)vr; (void)n; (void)v; return n ? 3 : 0; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2DoStep(fmi2Component c, double t, double h, int no_prior) {
    C *s = c;
    (void)no_prior;
    if (t >= s->at - 1e-9) {
        if (s->mode == 1) abort();
        if (s->mode == 2) { volatile int *p = NULL; *p = 1; }
        if (s->mode == 4) {
            struct timespec ts = { 1, 0 };
            for (;;) nanosleep(&ts, NULL);
        }
    }
    if (s->mode == 3 && s->sleep > 0) {
        struct timespec ts = { (time_t)s->sleep, (long)((s->sleep - (double)(time_t)s->sleep) * 1e9) };
        nanosleep(&ts, NULL);
    }
    s->t = t + h;
    return 0;
}
