/*
 * A minimal FMI 2.0 / FMI 3.0 Co-Simulation host, compiled for Linux x86_64 (cc), for
 * Windows (x86_64-w64-mingw32-gcc, run under Wine) and for Linux aarch64
 * (aarch64-linux-gnu-gcc, run under qemu-aarch64) by tests/platforms/hosts.rs;
 * docs/platforms.md says why it is C.
 *
 * usage: host <2|3> <library> <GUID or instantiationToken> <resources> <stop> <step> <vr>
 *             [speed=<rad/s>] [friction=<frictionLaw>] [save=<file>@<n>] [load=<file>@<n>]
 *
 * <resources> is the resource URI (FMI 2.0) or the resource folder (FMI 3.0). Loads the
 * library, instantiates it (Co-Simulation, logging on, messages to stderr), sets the
 * parameter `speed` (value reference 1008) and the Enumeration `frictionLaw` (1106) if
 * given, runs from 0 to <stop> in steps of
 * <step> at default parameters and inputs and prints one line to stdout:
 *   steps=<n> end=<time> max=<largest value> bits=<its 64 bits in hex> hash=<h> tail=<t>
 * max with 17 significant digits; hash: FNV-1a over the bits of the output at every
 * communication point (so two runs with one hash gave the same bits at every point);
 * tail: the same over the points after step <n> of save= or load=.
 * FMI 2.0 only: save=<file>@<n> writes the serialized FMU state after step n to <file>;
 * load=<file>@<n> deserializes <file> after initialization, sets it and goes on from
 * step n. Exits 1 with a message on stderr at any failure.
 *
 * The few FMI types used are declared here as the standard's headers define them.
 */
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* FMI 2.0 */
typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef const char *fmi2String;
typedef int fmi2Boolean;
typedef char fmi2Byte;
typedef unsigned int fmi2ValueReference;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef struct {
    void (*logger)(void *, fmi2String, int, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef fmi2Component (*Instantiate2)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                      const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef int (*SetupExperiment2)(fmi2Component, fmi2Boolean, double, double, fmi2Boolean,
                                double);
typedef int (*ComponentOnly)(void *);
typedef int (*Values2)(fmi2Component, const fmi2ValueReference *, size_t, double *);
typedef int (*Integers2)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
typedef int (*DoStep2)(fmi2Component, double, double, fmi2Boolean);
typedef int (*StateOf2)(fmi2Component, fmi2FMUstate *);
typedef int (*SetState2)(fmi2Component, fmi2FMUstate);
typedef int (*StateSize2)(fmi2Component, fmi2FMUstate, size_t *);
typedef int (*Serialize2)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
typedef int (*Deserialize2)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
typedef void (*FreeInstance)(void *);

/* FMI 3.0 */
typedef void (*LogMessage3)(void *, int, const char *, const char *);
typedef void *(*Instantiate3)(const char *, const char *, const char *, bool, bool, bool, bool,
                              const uint32_t *, size_t, void *, LogMessage3, void *);
typedef int (*EnterInit3)(void *, bool, double, double, bool, double);
typedef int (*GetFloat64_3)(void *, const uint32_t *, size_t, double *, size_t);
typedef int (*DoStep3)(void *, double, double, bool, bool *, bool *, bool *, double *);

static void logger2(void *env, fmi2String name, int status, fmi2String category,
                    fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s] %s %d: ", name ? name : "", category ? category : "", status);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static void logger3(void *env, int status, const char *category, const char *message) {
    (void)env;
    fprintf(stderr, "[host] %s %d: %s\n", category ? category : "", status, message);
}

static library_t library;

static void *resolve(const char *name) {
    void *function = symbol(library, name);
    if (!function) {
        fprintf(stderr, "host: the library does not export %s\n", name);
        exit(1);
    }
    return function;
}

static void check(int status, const char *call) {
    if (status != 0) {
        fprintf(stderr, "host: %s returned status %d\n", call, status);
        exit(1);
    }
}

/* FNV-1a, 64 bits, over the 8 bytes of a value's bits (least significant first). */
static uint64_t fnv(uint64_t hash, double value) {
    uint64_t bits;
    memcpy(&bits, &value, sizeof bits);
    for (int i = 0; i < 8; i++) {
        hash ^= (bits >> (8 * i)) & 0xff;
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

/* "<file>@<n>" into its parts. */
static long file_and_step(char *arg, const char **file) {
    char *at = strrchr(arg, '@');
    if (!at) {
        fprintf(stderr, "host: %s: need <file>@<step>\n", arg);
        exit(2);
    }
    *at = '\0';
    *file = arg;
    return strtol(at + 1, NULL, 10);
}

static void save_state(void *c, const char *file) {
    fmi2FMUstate state = NULL;
    size_t size = 0;
    check(((StateOf2)resolve("fmi2GetFMUstate"))(c, &state), "fmi2GetFMUstate");
    check(((StateSize2)resolve("fmi2SerializedFMUstateSize"))(c, state, &size),
          "fmi2SerializedFMUstateSize");
    fmi2Byte *bytes = malloc(size);
    check(((Serialize2)resolve("fmi2SerializeFMUstate"))(c, state, bytes, size),
          "fmi2SerializeFMUstate");
    FILE *out = fopen(file, "wb");
    if (!out || fwrite(bytes, 1, size, out) != size || fclose(out) != 0) {
        fprintf(stderr, "host: cannot write %s\n", file);
        exit(1);
    }
    free(bytes);
    check(((StateOf2)resolve("fmi2FreeFMUstate"))(c, &state), "fmi2FreeFMUstate");
}

static void load_state(void *c, const char *file) {
    FILE *in = fopen(file, "rb");
    static fmi2Byte bytes[1 << 16];
    size_t size = in ? fread(bytes, 1, sizeof bytes, in) : 0;
    if (!in || size == 0 || size == sizeof bytes) {
        fprintf(stderr, "host: cannot read %s\n", file);
        exit(1);
    }
    fclose(in);
    fmi2FMUstate state = NULL;
    check(((Deserialize2)resolve("fmi2DeSerializeFMUstate"))(c, bytes, size, &state),
          "fmi2DeSerializeFMUstate");
    check(((SetState2)resolve("fmi2SetFMUstate"))(c, state), "fmi2SetFMUstate");
}

int main(int argc, char **argv) {
    if (argc < 8) {
        fprintf(stderr, "usage: %s <2|3> <library> <token> <resources> <stop> <step> <vr> "
                        "[speed=<rad/s>] [friction=<frictionLaw>] [save=<file>@<n>] "
                        "[load=<file>@<n>]\n", argv[0]);
        return 2;
    }
    int version = atoi(argv[1]);
    double stop = strtod(argv[5], NULL), step = strtod(argv[6], NULL), speed = 0.0;
    uint32_t vr = (uint32_t)strtoul(argv[7], NULL, 10);
    const char *save = NULL, *load = NULL;
    int friction = 0;
    long save_at = -1, load_at = 0;
    for (int i = 8; i < argc; i++) {
        if (!strncmp(argv[i], "speed=", 6)) speed = strtod(argv[i] + 6, NULL);
        else if (!strncmp(argv[i], "friction=", 9)) friction = atoi(argv[i] + 9);
        else if (!strncmp(argv[i], "save=", 5)) save_at = file_and_step(argv[i] + 5, &save);
        else if (!strncmp(argv[i], "load=", 5)) load_at = file_and_step(argv[i] + 5, &load);
        else {
            fprintf(stderr, "host: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    if ((version != 2 && version != 3) || !(stop > 0.0) || !(step > 0.0) || step > stop ||
        (version == 3 && (save || load || speed != 0.0 || friction != 0))) {
        fprintf(stderr, "host: need FMI 2 or 3 (states and speed: FMI 2 only), "
                        "0 < step <= stop\n");
        return 2;
    }
    library = open_library(argv[2]);
    if (!library) {
        fprintf(stderr, "host: cannot load %s: %s\n", argv[2], load_error());
        return 1;
    }
    void *c;
    double value;
    if (version == 2) {
        fmi2CallbackFunctions callbacks = {logger2, calloc, free, NULL, NULL};
        c = ((Instantiate2)resolve("fmi2Instantiate"))("host", fmi2CoSimulation, argv[3],
                                                       argv[4], &callbacks, 0, 1);
        if (!c) {
            fprintf(stderr, "host: fmi2Instantiate returned NULL\n");
            return 1;
        }
        if (speed != 0.0) {
            const fmi2ValueReference speed_vr = 1008;
            check(((Values2)resolve("fmi2SetReal"))(c, &speed_vr, 1, &speed), "fmi2SetReal");
        }
        if (friction != 0) {
            const fmi2ValueReference friction_vr = 1106;
            check(((Integers2)resolve("fmi2SetInteger"))(c, &friction_vr, 1, &friction),
                  "fmi2SetInteger");
        }
        check(((SetupExperiment2)resolve("fmi2SetupExperiment"))(c, 0, 0.0, 0.0, 1, stop),
              "fmi2SetupExperiment");
        check(((ComponentOnly)resolve("fmi2EnterInitializationMode"))(c),
              "fmi2EnterInitializationMode");
        check(((ComponentOnly)resolve("fmi2ExitInitializationMode"))(c),
              "fmi2ExitInitializationMode");
        if (load) load_state(c, load);
        check(((Values2)resolve("fmi2GetReal"))(c, &vr, 1, &value), "fmi2GetReal");
    } else {
        c = ((Instantiate3)resolve("fmi3InstantiateCoSimulation"))(
            "host", argv[3], argv[4], false, true, false, false, NULL, 0, NULL, logger3, NULL);
        if (!c) {
            fprintf(stderr, "host: fmi3InstantiateCoSimulation returned NULL\n");
            return 1;
        }
        check(((EnterInit3)resolve("fmi3EnterInitializationMode"))(c, false, 0.0, 0.0, true,
                                                                   stop),
              "fmi3EnterInitializationMode");
        check(((ComponentOnly)resolve("fmi3ExitInitializationMode"))(c),
              "fmi3ExitInitializationMode");
        check(((GetFloat64_3)resolve("fmi3GetFloat64"))(c, &vr, 1, &value, 1), "fmi3GetFloat64");
    }
    double largest = value;
    uint64_t hash = fnv(0xcbf29ce484222325ULL, value), tail = 0xcbf29ce484222325ULL;
    /* Communication points n * step (not a running sum), the last one at stop. */
    long steps = (long)(stop / step + 0.5);
    double time = (double)load_at * step;
    for (long n = load_at; n < steps; n++) {
        double next = (n + 1 == steps) ? stop : (double)(n + 1) * step;
        if (version == 2) {
            check(((DoStep2)resolve("fmi2DoStep"))(c, time, next - time, 1), "fmi2DoStep");
            check(((Values2)resolve("fmi2GetReal"))(c, &vr, 1, &value), "fmi2GetReal");
        } else {
            bool event = false, terminate = false, early = false;
            double last = 0.0;
            check(((DoStep3)resolve("fmi3DoStep"))(c, time, next - time, true, &event,
                                                   &terminate, &early, &last),
                  "fmi3DoStep");
            check(((GetFloat64_3)resolve("fmi3GetFloat64"))(c, &vr, 1, &value, 1),
                  "fmi3GetFloat64");
        }
        time = next;
        if (value > largest) largest = value;
        hash = fnv(hash, value);
        if (n + 1 > save_at && n + 1 > load_at && (save || load)) tail = fnv(tail, value);
        if (save && n + 1 == save_at) save_state(c, save);
    }
    check(((ComponentOnly)resolve(version == 2 ? "fmi2Terminate" : "fmi3Terminate"))(c),
          "Terminate");
    ((FreeInstance)resolve(version == 2 ? "fmi2FreeInstance" : "fmi3FreeInstance"))(c);
    uint64_t bits;
    memcpy(&bits, &largest, sizeof bits);
    printf("steps=%ld end=%.17g max=%.17g bits=%016llx hash=%016llx tail=%016llx\n", steps,
           time, largest, (unsigned long long)bits, (unsigned long long)hash,
           (unsigned long long)tail);
    return 0;
}
