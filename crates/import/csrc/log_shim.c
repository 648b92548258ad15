/* The FMI 2.0 logger callback is variadic (printf-style), which stable Rust
 * cannot define. This shim formats the message and hands it to a Rust sink.
 * The master passes a pointer to a struct whose first member is the sink as
 * componentEnvironment, so the FMU's env pointer comes back to Rust intact. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*mgfmu_log_sink)(void *env, const char *instance, int status,
                               const char *category, const char *message);

struct mgfmu_log_env {
    mgfmu_log_sink sink;
};

void mgfmu_log_shim(void *env, const char *instance, int status,
                    const char *category, const char *format, ...) {
    if (env == NULL || format == NULL) return;
    va_list args;
    va_start(args, format);
    int n = vsnprintf(NULL, 0, format, args);
    va_end(args);
    if (n < 0) return;
    char *buffer = malloc((size_t)n + 1);
    if (buffer == NULL) return;
    va_start(args, format);
    vsnprintf(buffer, (size_t)n + 1, format, args);
    va_end(args);
    ((struct mgfmu_log_env *)env)->sink(env, instance, status, category, buffer);
    free(buffer);
}
