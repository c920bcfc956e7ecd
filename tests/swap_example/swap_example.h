// swap_example.h: the two lines in which the OpenSubdiv build and the osd_manifold
// build of swap_example.cpp differ: the include prefix and the namespace behind the
// program's `namespace OSD = ...;` alias. The build defines SWAP_WITH_OSD_MANIFOLD
// for the second build; everything else in the program is the same text.
#ifndef SWAP_EXAMPLE_H
#define SWAP_EXAMPLE_H

#ifdef SWAP_WITH_OSD_MANIFOLD
#define SWAP_HEADER(path) <osd_manifold/path> // was <opensubdiv/path>
#define SWAP_NAMESPACE OsdManifold            // was OpenSubdiv
#else
#define SWAP_HEADER(path) <opensubdiv/path>
#define SWAP_NAMESPACE OpenSubdiv
#endif

#endif
