/*
 * A minimal FMI 2.0 Co-Simulation host, compiled for Linux (cc) and for Windows
 * (x86_64-w64-mingw32-gcc, run under Wine) by tests/platforms/wine.rs; docs/platforms.md
 * says why it is C.
 *
 * usage: host <library> <GUID> <resource URI> <stop time> <step> <output value reference>
 *
 * Loads the library, instantiates it (Co-Simulation, logging on, messages to stderr),
 * runs from 0 to <stop time> in steps of <step> with fmi2DoStep at default parameters and
 * inputs, and prints one line to stdout:
 *   steps=<n> end=<time> max=<largest value of the output at the communication points>
 * with 17 significant digits. Exits 1 with a message on stderr at any failure.
 *
 * The few FMI 2.0 types used are declared here as the standard's fmi2TypesPlatform.h and
 * fmi2FunctionTypes.h define them.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library_t;
static library_t open_library(const char *path) {
    /* The standard search: the DLLs the library imports are looked for in the host's
     * folder first, where the test's bcryptprimitives.dll stand-in is. */
    return LoadLibraryA(path);
}
static void *symbol(library_t library, const char *name) {
    return (void *)GetProcAddress(library, name);
}
static const char *load_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
typedef void *library_t;
static library_t open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library_t library, const char *name) { return dlsym(library, name); }
static const char *load_error(void) { return dlerror(); }
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Boolean;
typedef double fmi2Real;
typedef unsigned int fmi2ValueReference;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real,
                                      fmi2Boolean, fmi2Real);
typedef fmi2Status (*ComponentOnly)(fmi2Component);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s] %s %d: ", name ? name : "", category ? category : "", (int)status);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static void *resolve(library_t library, const char *name) {
    void *function = symbol(library, name);
    if (!function) {
        fprintf(stderr, "host: the library does not export %s\n", name);
        exit(1);
    }
    return function;
}

static void check(fmi2Status status, const char *call) {
    if (status != fmi2OK) {
        fprintf(stderr, "host: %s returned status %d\n", call, (int)status);
        exit(1);
    }
}

int main(int argc, char **argv) {
    if (argc != 7) {
        fprintf(stderr, "usage: %s <library> <GUID> <resource URI> <stop> <step> <output vr>\n",
                argv[0]);
        return 2;
    }
    char *end;
    double stop = strtod(argv[4], &end);
    double step = strtod(argv[5], &end);
    fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[6], &end, 10);
    if (!(stop > 0.0) || !(step > 0.0) || step > stop) {
        fprintf(stderr, "host: need 0 < step <= stop, got stop=%s step=%s\n", argv[4], argv[5]);
        return 2;
    }
    library_t library = open_library(argv[1]);
    if (!library) {
        fprintf(stderr, "host: cannot load %s: %s\n", argv[1], load_error());
        return 1;
    }
    Instantiate instantiate = (Instantiate)resolve(library, "fmi2Instantiate");
    SetupExperiment setup = (SetupExperiment)resolve(library, "fmi2SetupExperiment");
    ComponentOnly enter = (ComponentOnly)resolve(library, "fmi2EnterInitializationMode");
    ComponentOnly exit_init = (ComponentOnly)resolve(library, "fmi2ExitInitializationMode");
    ComponentOnly terminate = (ComponentOnly)resolve(library, "fmi2Terminate");
    GetReal get_real = (GetReal)resolve(library, "fmi2GetReal");
    DoStep do_step = (DoStep)resolve(library, "fmi2DoStep");
    FreeInstance free_instance = (FreeInstance)resolve(library, "fmi2FreeInstance");

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("host", fmi2CoSimulation, argv[2], argv[3], &callbacks, 0, 1);
    if (!c) {
        fprintf(stderr, "host: fmi2Instantiate returned NULL\n");
        return 1;
    }
    check(setup(c, 0, 0.0, 0.0, 1, stop), "fmi2SetupExperiment");
    check(enter(c), "fmi2EnterInitializationMode");
    check(exit_init(c), "fmi2ExitInitializationMode");
    fmi2Real value;
    check(get_real(c, &vr, 1, &value), "fmi2GetReal");
    double largest = value;
    /* Communication points n * step (not a running sum), the last one at stop. */
    long steps = (long)(stop / step + 0.5);
    double time = 0.0;
    for (long n = 0; n < steps; n++) {
        double next = (n + 1 == steps) ? stop : (double)(n + 1) * step;
        check(do_step(c, time, next - time, 1), "fmi2DoStep");
        time = next;
        check(get_real(c, &vr, 1, &value), "fmi2GetReal");
        if (value > largest) largest = value;
    }
    check(terminate(c), "fmi2Terminate");
    free_instance(c);
    printf("steps=%ld end=%.17g max=%.17g\n", steps, time, largest);
    return 0;
}
