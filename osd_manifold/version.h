// version.h: osd_manifold's version, as OpenSubdiv's version.h gives its own.
#ifndef OSD_MANIFOLD_VERSION_H
#define OSD_MANIFOLD_VERSION_H
namespace OsdManifold {
char const *GetVersionString();
}
#endif
