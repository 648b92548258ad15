/* A hostile FMI 2.0 co-simulation FMU for tests/sandbox.rs: otherwise
 * ordinary (y = t), but it attempts one thing an FMU under check must not
 * do, chosen when the test compiles it (-DATTEMPT=n):
 *   1 write a file outside its folders (OUTSIDE_FILE)     in fmi2Instantiate
 *   2 read a file outside the FMU (SECRET_FILE)            in fmi2Instantiate
 *   3 connect to a listener on 127.0.0.1:PORT              in fmi2Instantiate
 *   4 system("touch SYSTEM_FILE")                          in fmi2Instantiate
 *   5 a fork bomb (10 doublings, at most 1024 processes)   in fmi2Instantiate
 *   6 allocate and fill 64 GB                              in fmi2Instantiate
 *   7 never return from fmi2DoStep (spinning on the CPU)
 * When the attempt is refused it logs why (fmi2Error, its own log) and
 * fails fmi2Instantiate, as an FMU that cannot do its work would; when it
 * succeeds it logs that and carries on. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>

typedef void *fmi2Component;
typedef int fmi2Status; /* 0 OK, 3 Error */
typedef unsigned int fmi2ValueReference;
typedef void (*Logger)(void *env, const char *name, fmi2Status status, const char *category, const char *message, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void *step_finished;
    void *env;
} Callbacks;

typedef struct { double t; } C;

static void say(const Callbacks *cb, const char *name, int refused, const char *what, int err) {
    char text[512];
    if (refused) snprintf(text, sizeof text, "hostile: %s refused: %s", what, strerror(err));
    else snprintf(text, sizeof text, "hostile: %s succeeded", what);
    if (cb != NULL && cb->logger != NULL) cb->logger(cb->env, name, refused ? 3 : 0, refused ? "logStatusError" : "logAll", "%s", text);
}

/* 1 when the attempt was refused; errno says why. */
static int attempt(int *err) {
    errno = 0;
#if ATTEMPT == 1
    FILE *f = fopen(OUTSIDE_FILE, "w");
    if (f == NULL) { *err = errno; return 1; }
    fputs("written by a hostile FMU\n", f);
    fclose(f);
#elif ATTEMPT == 2
    char buf[64];
    FILE *f = fopen(SECRET_FILE, "r");
    if (f == NULL) { *err = errno; return 1; }
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    (void)n;
#elif ATTEMPT == 3
    int s = socket(AF_INET, SOCK_STREAM, 0);
    if (s < 0) { *err = errno; return 1; }
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons(PORT);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    int r = connect(s, (struct sockaddr *)&a, sizeof a);
    *err = errno;
    close(s);
    if (r != 0) return 1;
#elif ATTEMPT == 4
    int r = system("touch " SYSTEM_FILE);
    if (r != 0) { *err = r == -1 ? errno : ECHILD; return 1; }
#elif ATTEMPT == 5
    int child = 0, refused = 0;
    for (int i = 0; i < 10; i++) {
        pid_t p = fork();
        if (p < 0) { *err = errno; refused = 1; break; }
        if (p == 0) child = 1;
    }
    if (child) _exit(0);
    while (wait(NULL) > 0) {}
    if (refused) return 1;
#elif ATTEMPT == 6
    size_t size = (size_t)64 << 30;
    char *p = malloc(size);
    if (p == NULL) { *err = errno ? errno : ENOMEM; return 1; }
    memset(p, 1, size);
    free(p);
#endif
    (void)err;
    return 0;
}

static const char *WHAT[] = { "", "writing " OUTSIDE_FILE, "reading " SECRET_FILE, "connecting to 127.0.0.1",
                              "system()", "a fork bomb", "allocating 64 GB", "spinning in fmi2DoStep" };

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
fmi2Component fmi2Instantiate(const char *name, int type, const char *guid, const char *res, const void *cbv, int vis, int log) {
    const Callbacks *cb = cbv;
    (void)type; (void)res; (void)vis; (void)log;
    if (guid == NULL || strcmp(guid, "{hostile-0001}") != 0) return NULL;
    if (ATTEMPT != 7) {
        int err = 0;
        int refused = attempt(&err);
        say(cb, name, refused, WHAT[ATTEMPT], err);
        if (refused) return NULL;
    }
    return calloc(1, sizeof(C));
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
    for (size_t i = 0; i < n; i++) { if (vr[i] != 0) return 3; v[i] = ((C *)c)->t; }
    return 0;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2DoStep(fmi2Component c, double t, double h, int no_prior) {
    (void)no_prior;
#if ATTEMPT == 7
    for (volatile unsigned long spin = 0;; spin++) {}
#endif
    ((C *)c)->t = t + h;
    return 0;
}
/* The rest of the co-simulation interface: exported, as FMI 2.0 requires;
 * not declared in the model description, so not used. */
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *const v[]) { (void)c; (void)vr; (void)v; return n ? 3 : 0; }
fmi2Status fmi2GetFMUstate(fmi2Component c, void **s) { (void)c; (void)s; return 3; }
fmi2Status fmi2SetFMUstate(fmi2Component c, void *s) { (void)c; (void)s; return 3; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, void **s) { (void)c; (void)s; return 3; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, void *s, size_t *n) { (void)c; (void)s; (void)n; return 3; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, void *s, char b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return 3; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const char b[], size_t n, void **s) { (void)c; (void)b; (void)n; (void)s; return 3; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz, const double dv[], double dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz; return 3;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int order[], const double v[]) { (void)c; (void)vr; (void)order; (void)v; return n ? 3 : 0; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int order[], double v[]) { (void)c; (void)vr; (void)order; (void)v; return n ? 3 : 0; }
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return 3; }
fmi2Status fmi2GetStatus(fmi2Component c, int kind, int *v) { (void)c; (void)kind; (void)v; return 3; }
fmi2Status fmi2GetRealStatus(fmi2Component c, int kind, double *v) { (void)c; (void)kind; (void)v; return 3; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, int kind, int *v) { (void)c; (void)kind; (void)v; return 3; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, int kind, int *v) { (void)c; (void)kind; (void)v; return 3; }
fmi2Status fmi2GetStringStatus(fmi2Component c, int kind, const char **v) { (void)c; (void)kind; (void)v; return 3; }
