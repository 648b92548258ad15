/* An independent FMI 2.0 co-simulation driver, for comparing one FMU's
 * binaries across platforms: the same source is built natively for linux64
 * and with a mingw-w64 C compiler for win64 (run under Wine).
 *
 * It uses nothing of mgfmu: the fmi2 types are written out below from
 * fmi2TypesPlatform.h / fmi2FunctionTypes.h, the binary is loaded with
 * dlopen or LoadLibrary, every function is looked up by name.
 *
 *   fmi2_driver BINARY GUID RESOURCE_URI STEPS STEP_SIZE EVERY [SETTINGS...]
 *
 * SETTINGS, applied after fmi2Instantiate and before initialization:
 *   rVR=VALUE   fmi2SetReal     iVR=VALUE   fmi2SetInteger
 * then outputs to read:
 *   +rVR        a Real          +bVR        a Boolean
 * Every EVERY steps (and after step 0, i.e. after initialization) one line:
 *   STEP T BITS...
 * with each Real as the 16 hex digits of its IEEE 754 bits and each Boolean
 * as 0 or 1, so that a comparison is bit for bit. Exit 0 on success, 2 on
 * usage errors, 3 when a call fails (named on stderr).
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
static const char *load_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "LoadLibrary error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
static const char *load_error(void) { return dlerror(); }
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                     fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*Plain)(fmi2Component);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*RealValues)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetReals)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef fmi2Status (*SetIntegers)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Integer *);
typedef fmi2Status (*BooleanValues)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Boolean *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    if (status == fmi2OK) return;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %s %d] ", instance ? instance : "?", category ? category : "?", (int)status);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void *need(void *lib, const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        fprintf(stderr, "the binary does not export %s\n", name);
        exit(3);
    }
    return f;
}

static void ok(fmi2Status status, const char *call) {
    if (status > fmi2Warning) {
        fprintf(stderr, "%s returned status %d\n", call, (int)status);
        exit(3);
    }
}

enum { MAX_VARS = 4096 };
static fmi2ValueReference real_out[MAX_VARS], bool_out[MAX_VARS];
static size_t n_real_out, n_bool_out;
static fmi2Real real_values[MAX_VARS];
static fmi2Boolean bool_values[MAX_VARS];

static void print_row(fmi2Component c, RealValues get_real, BooleanValues get_boolean, long step, double t) {
    if (n_real_out) ok(get_real(c, real_out, n_real_out, real_values), "fmi2GetReal");
    if (n_bool_out) ok(get_boolean(c, bool_out, n_bool_out, bool_values), "fmi2GetBoolean");
    printf("%ld %.17g", step, t);
    for (size_t k = 0; k < n_real_out; k++) {
        uint64_t bits;
        memcpy(&bits, &real_values[k], sizeof bits);
        printf(" %016llx", (unsigned long long)bits);
    }
    for (size_t k = 0; k < n_bool_out; k++) printf(" %d", bool_values[k] ? 1 : 0);
    printf("\n");
}

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: %s BINARY GUID RESOURCE_URI STEPS STEP_SIZE EVERY [rVR=X|iVR=N|+rVR|+bVR]...\n",
                argv[0]);
        return 2;
    }
    const char *binary = argv[1], *guid = argv[2], *resources = argv[3];
    long steps = strtol(argv[4], NULL, 10), every = strtol(argv[6], NULL, 10);
    double h = strtod(argv[5], NULL);
    if (steps < 0 || every <= 0 || !(h > 0)) {
        fprintf(stderr, "STEPS >= 0, STEP_SIZE > 0 and EVERY > 0, please\n");
        return 2;
    }
    void *lib = open_library(binary);
    if (!lib) {
        fprintf(stderr, "cannot load %s: %s\n", binary, load_error());
        return 3;
    }
    Instantiate instantiate = (Instantiate)need(lib, "fmi2Instantiate");
    SetupExperiment setup = (SetupExperiment)need(lib, "fmi2SetupExperiment");
    Plain enter_init = (Plain)need(lib, "fmi2EnterInitializationMode");
    Plain exit_init = (Plain)need(lib, "fmi2ExitInitializationMode");
    Plain terminate = (Plain)need(lib, "fmi2Terminate");
    FreeInstance free_instance = (FreeInstance)need(lib, "fmi2FreeInstance");
    SetReals set_real = (SetReals)need(lib, "fmi2SetReal");
    SetIntegers set_integer = (SetIntegers)need(lib, "fmi2SetInteger");
    RealValues get_real = (RealValues)need(lib, "fmi2GetReal");
    BooleanValues get_boolean = (BooleanValues)need(lib, "fmi2GetBoolean");
    DoStep do_step = (DoStep)need(lib, "fmi2DoStep");

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("driver", fmi2CoSimulation, guid, resources, &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 3;
    }
    for (int a = 7; a < argc; a++) {
        const char *arg = argv[a];
        char *end;
        if (arg[0] == '+') {
            unsigned long vr = strtoul(arg + 2, &end, 10);
            if (arg[1] == 'r' && n_real_out < MAX_VARS) real_out[n_real_out++] = (fmi2ValueReference)vr;
            else if (arg[1] == 'b' && n_bool_out < MAX_VARS) bool_out[n_bool_out++] = (fmi2ValueReference)vr;
            else goto bad;
            if (*end) goto bad;
            continue;
        }
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(arg + 1, &end, 10);
        if (*end != '=') goto bad;
        if (arg[0] == 'r') {
            fmi2Real x = strtod(end + 1, NULL);
            ok(set_real(c, &vr, 1, &x), "fmi2SetReal");
        } else if (arg[0] == 'i') {
            fmi2Integer n = (fmi2Integer)strtol(end + 1, NULL, 10);
            ok(set_integer(c, &vr, 1, &n), "fmi2SetInteger");
        } else {
            goto bad;
        }
        continue;
    bad:
        fprintf(stderr, "bad argument `%s`\n", arg);
        return 2;
    }
    ok(setup(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    ok(enter_init(c), "fmi2EnterInitializationMode");
    ok(exit_init(c), "fmi2ExitInitializationMode");
    print_row(c, get_real, get_boolean, 0, 0.0);
    for (long k = 0; k < steps; k++) {
        /* The communication point as an importer computes it: k * h, not a
           running sum, so both platforms pass the same doubles. */
        double t = (double)k * h;
        ok(do_step(c, t, h, 1), "fmi2DoStep");
        if ((k + 1) % every == 0) print_row(c, get_real, get_boolean, k + 1, (double)(k + 1) * h);
    }
    ok(terminate(c), "fmi2Terminate");
    free_instance(c);
    return 0;
}
