// far/error.cpp: process-wide error / warning callbacks (far/error.h).
#include "osd_manifold/far/error.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>

namespace OsdManifold {
namespace Far {

namespace {
std::atomic<ErrorCallbackFunc> errorFunc{nullptr};
std::atomic<WarningCallbackFunc> warningFunc{nullptr};

const char *errorName(ErrorType err)
{
    switch (err) {
    case FAR_NO_ERROR: return "No Error";
    case FAR_FATAL_ERROR: return "Fatal Error";
    case FAR_INTERNAL_CODING_ERROR: return "Coding Error (internal)";
    case FAR_CODING_ERROR: return "Coding Error";
    case FAR_RUNTIME_ERROR: return "Error";
    }
    return "Error";
}
} // namespace

void SetErrorCallback(ErrorCallbackFunc func) { errorFunc.store(func); }
void SetWarningCallback(WarningCallbackFunc func) { warningFunc.store(func); }

void Error(ErrorType err, const char *format, ...)
{
    char message[10240];
    va_list ap;
    va_start(ap, format);
    std::vsnprintf(message, sizeof message, format, ap);
    va_end(ap);
    ErrorCallbackFunc f = errorFunc.load();
    if (f)
        f(err, message);
    else
        std::fprintf(stderr, "%s: %s\n", errorName(err), message);
}

void Warning(const char *format, ...)
{
    char message[10240];
    va_list ap;
    va_start(ap, format);
    std::vsnprintf(message, sizeof message, format, ap);
    va_end(ap);
    WarningCallbackFunc f = warningFunc.load();
    if (f)
        f(message);
    else
        std::fprintf(stderr, "Warning: %s\n", message);
}

} // namespace Far
} // namespace OsdManifold
