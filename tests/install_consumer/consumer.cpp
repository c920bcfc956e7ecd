// consumer.cpp: includes the installed C++ layer and reads a mesh file through it.
#include <osd_manifold/meshFile.h>
#include <osd_manifold/version.h>
#include <cstdio>

int main(int argc, char **argv)
{
    if (argc < 2) return 1;
    osdm_mesh_arrays a;
    osdm_error err;
    if (osdm_read_mesh_file(argv[1], nullptr, &a, &err) != OSDM_OK) {
        std::fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    std::printf("osd_manifold %s: %d vertices, %d faces\n", OsdManifold::GetVersionString(), a.num_vertices, a.num_faces);
    int ok = a.num_vertices == 766 && a.num_faces == 1536;
    osdm_mesh_arrays_free(&a);
    return ok ? 0 : 1;
}
