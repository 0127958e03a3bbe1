/* Drives the packaged DoubleHelicalGear library under valgrind memcheck: per loop,
 * instantiate, initialize, 10,000 communication steps with inputs set and outputs read,
 * FMU state get / serialize / deserialize / set / free, a refused call that logs, reset,
 * terminate, free. A C host keeps the Rust test harness out of valgrind's report.
 *
 * usage: memcheck_driver <library.so> <GUID> <loops> <steps> <output value reference>...
 * exit status: 0 when every call answered as expected, 1 otherwise. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2FunctionTypes.h"

static unsigned long logged_errors;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String format, ...) {
    char message[1024];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    (void)env;
    (void)name;
    (void)category;
    if (status != fmi2OK) logged_errors++;
}

static void *library;
static void *symbol(const char *name) {
    void *f = dlsym(library, name);
    if (!f) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(2);
    }
    return f;
}

#define BIND(name) name##TYPE *name = (name##TYPE *)symbol(#name)
#define EXPECT(call, status)                                                   \
    do {                                                                       \
        fmi2Status s_ = (call);                                                \
        if (s_ != (status)) {                                                  \
            fprintf(stderr, "%s:%d: %s answered %d\n", __FILE__, __LINE__,     \
                    #call, (int)s_);                                           \
            return 1;                                                          \
        }                                                                      \
    } while (0)

/* The inputs' value references (modelDescription/variables.toml). */
enum { MOTOR_TORQUE = 1, LOAD_TORQUE = 2, MAX_OUTPUTS = 256 };

int main(int argc, char **argv) {
    if (argc < 6 || argc - 5 > MAX_OUTPUTS) {
        fprintf(stderr, "usage: %s <library.so> <GUID> <loops> <steps> <output vr>...\n",
                argv[0]);
        return 2;
    }
    long loops = atol(argv[3]), steps = atol(argv[4]);
    int n_outputs = argc - 5;
    library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    BIND(fmi2Instantiate);
    BIND(fmi2FreeInstance);
    BIND(fmi2SetupExperiment);
    BIND(fmi2EnterInitializationMode);
    BIND(fmi2ExitInitializationMode);
    BIND(fmi2DoStep);
    BIND(fmi2GetReal);
    BIND(fmi2SetReal);
    BIND(fmi2GetFMUstate);
    BIND(fmi2SetFMUstate);
    BIND(fmi2FreeFMUstate);
    BIND(fmi2SerializedFMUstateSize);
    BIND(fmi2SerializeFMUstate);
    BIND(fmi2DeSerializeFMUstate);
    BIND(fmi2Terminate);
    BIND(fmi2Reset);

    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2ValueReference outputs[MAX_OUTPUTS], inputs[2] = {MOTOR_TORQUE, LOAD_TORQUE};
    fmi2Real values[MAX_OUTPUTS];
    for (int k = 0; k < n_outputs; k++) outputs[k] = (fmi2ValueReference)atol(argv[5 + k]);
    const double h = 1e-4;

    for (long loop = 0; loop < loops; loop++) {
        fmi2Component c = fmi2Instantiate("memcheck", fmi2CoSimulation, argv[2],
                                          "file:///tmp/", &callbacks, fmi2False, fmi2False);
        if (!c) {
            fprintf(stderr, "instantiation refused\n");
            return 1;
        }
        EXPECT(fmi2SetupExperiment(c, fmi2False, 0, 0.0, fmi2False, 0), fmi2OK);
        EXPECT(fmi2EnterInitializationMode(c), fmi2OK);
        EXPECT(fmi2ExitInitializationMode(c), fmi2OK);
        fmi2FMUstate saved = NULL, copy = NULL;
        for (long i = 0; i < steps; i++) {
            double torques[2] = {300.0 + 10.0 * (i % 7), 900.0};
            EXPECT(fmi2SetReal(c, inputs, 2, torques), fmi2OK);
            EXPECT(fmi2DoStep(c, i * h, h, fmi2True), fmi2OK);
            EXPECT(fmi2GetReal(c, outputs, n_outputs, values), fmi2OK);
            if (i == steps / 2) EXPECT(fmi2GetFMUstate(c, &saved), fmi2OK);
        }
        size_t size = 0;
        EXPECT(fmi2SerializedFMUstateSize(c, saved, &size), fmi2OK);
        fmi2Byte *bytes = malloc(size);
        EXPECT(fmi2SerializeFMUstate(c, saved, bytes, size), fmi2OK);
        EXPECT(fmi2DeSerializeFMUstate(c, bytes, size, &copy), fmi2OK);
        /* A truncated buffer is refused, with a logged error. */
        EXPECT(fmi2DeSerializeFMUstate(c, bytes, size / 2, &copy), fmi2Error);
        free(bytes);
        EXPECT(fmi2SetFMUstate(c, copy), fmi2OK);
        EXPECT(fmi2DoStep(c, (steps / 2 + 1) * h, h, fmi2True), fmi2OK);
        EXPECT(fmi2GetFMUstate(c, &saved), fmi2OK); /* overwrites in place */
        EXPECT(fmi2FreeFMUstate(c, &saved), fmi2OK);
        EXPECT(fmi2FreeFMUstate(c, &copy), fmi2OK);
        double nan = 0.0 / 0.0;
        EXPECT(fmi2SetReal(c, inputs, 1, &nan), fmi2Error);
        EXPECT(fmi2Terminate(c), fmi2OK);
        EXPECT(fmi2Reset(c), fmi2OK);
        EXPECT(fmi2EnterInitializationMode(c), fmi2OK);
        EXPECT(fmi2ExitInitializationMode(c), fmi2OK);
        EXPECT(fmi2DoStep(c, 0.0, h, fmi2True), fmi2OK);
        EXPECT(fmi2Terminate(c), fmi2OK);
        fmi2FreeInstance(c);
    }
    dlclose(library);
    printf("{\"loops\": %ld, \"steps_per_loop\": %ld, \"logged_errors\": %lu}\n", loops, steps,
           logged_errors);
    return logged_errors == (unsigned long)(2 * loops) ? 0 : 1;
}
