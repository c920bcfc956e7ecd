// version.cpp: the library's version string (keeps the C++ layer a real library from the start).
#include "osd_manifold/version.h"

namespace OsdManifold {
char const *GetVersionString() { return "0.1.0"; }
}
