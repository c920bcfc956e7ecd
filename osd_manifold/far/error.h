// far/error.h: the settable error and warning callbacks of OpenSubdiv's far/error.h.
// Every failure of an osd_manifold factory (invalid topology, a descriptor without
// domainPositions, a numerical failure of the spline construction, out of memory)
// is reported here, then the factory returns null; no exception leaves the library.
// Without a callback, errors go to stderr as "Error: <message>" (warnings
// "Warning: <message>"). The callbacks are process-wide, as in OpenSubdiv; setting
// and reading them is thread-safe.
#ifndef OSD_MANIFOLD_FAR_ERROR_H
#define OSD_MANIFOLD_FAR_ERROR_H

namespace OsdManifold {
namespace Far {

typedef enum {
    FAR_NO_ERROR,
    FAR_FATAL_ERROR,
    FAR_INTERNAL_CODING_ERROR,
    FAR_CODING_ERROR,
    FAR_RUNTIME_ERROR
} ErrorType;

typedef void (*ErrorCallbackFunc)(ErrorType err, const char *message);
void SetErrorCallback(ErrorCallbackFunc func);

typedef void (*WarningCallbackFunc)(const char *message);
void SetWarningCallback(WarningCallbackFunc func);

void Error(ErrorType err, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void Warning(const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

} // namespace Far
} // namespace OsdManifold
#endif
