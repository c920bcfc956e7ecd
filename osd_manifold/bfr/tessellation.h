// bfr/tessellation.h: OsdManifold::Bfr::Tessellation is OpenSubdiv's own
// Bfr::Tessellation, re-exported: tessellation patterns depend only on the
// parameterization, which osd_manifold surfaces share with OpenSubdiv's (triangles).
// Only in builds with OpenSubdiv (this header is not installed otherwise).
#ifndef OSD_MANIFOLD_BFR_TESSELLATION_H
#define OSD_MANIFOLD_BFR_TESSELLATION_H

#include "osd_manifold/bfr/parameterization.h"
#include "osd_manifold/config.h"

#if !OSDM_HAVE_OPENSUBDIV
#error "osd_manifold/bfr/tessellation.h re-exports OpenSubdiv's Bfr::Tessellation: this osd_manifold was built without OpenSubdiv"
#endif

#include <opensubdiv/bfr/tessellation.h>

namespace OsdManifold {
namespace Bfr {
typedef OpenSubdiv::Bfr::Tessellation Tessellation;
} // namespace Bfr
} // namespace OsdManifold
#endif
