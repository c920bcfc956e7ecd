/* consumer.c: builds a tetrahedron through the installed C API and checks its genus. */
#include <osdm/osdm_mesh.h>
#include <stdio.h>

int main(void)
{
    const double pos[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    const int tri[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    osdm_mesh_desc d = {4, pos, 4, NULL, tri};
    osdm_mesh *m = NULL;
    osdm_error err;
    if (osdm_mesh_create(&d, &m, &err) != OSDM_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    osdm_component_info t = osdm_mesh_totals(m);
    osdm_mesh_destroy(m);
    printf("edges %d genus %d\n", t.edges, t.genus);
    return t.edges == 6 && t.genus == 0 ? 0 : 1;
}
