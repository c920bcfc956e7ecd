/* osdm_info.c: `osdm info MESH [--json]`: what the library knows about a mesh. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "osdm_cli.h"

static const char info_help[] = "usage: osdm info MESH [--json]\n";

int cmd_info(int argc, char **argv)
{
    const char *path = NULL;
    int json = 0;
    for (int i = 0; i < argc; ++i) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(info_help, stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1]) return cli_usage_error("info: unknown option '%s'", argv[i]);
        else if (!path) path = argv[i];
        else return cli_usage_error("info: more than one mesh given");
    }
    if (!path) return cli_usage_error("info: no mesh given");

    osdm_error err = {OSDM_OK, ""};
    osdm_mesh *m = NULL;
    double t_read = 0, t_build = 0;
    if (cli_load_mesh(path, &m, &t_read, &t_build, &err)) return cli_fail(&err);

    osdm_component_info tot = osdm_mesh_totals(m);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "mesh", path);
    cJSON_AddNumberToObject(o, "vertices", tot.vertices);
    cJSON_AddNumberToObject(o, "edges", tot.edges);
    cJSON_AddNumberToObject(o, "faces", tot.faces);
    cJSON_AddNumberToObject(o, "input_vertices", osdm_mesh_num_vertices(m));
    cJSON_AddNumberToObject(o, "input_faces", osdm_mesh_num_input_faces(m));
    cJSON_AddNumberToObject(o, "reoriented_faces", osdm_mesh_num_reoriented_faces(m));
    cJSON_AddNumberToObject(o, "components", osdm_mesh_num_components(m));
    cJSON_AddNumberToObject(o, "boundary_loops", tot.boundary_loops);
    cJSON_AddNumberToObject(o, "genus", tot.genus);
    cJSON_AddNumberToObject(o, "euler_characteristic", tot.euler_characteristic);
    cJSON *comps = cJSON_AddArrayToObject(o, "component_list");
    for (int c = 0; c < osdm_mesh_num_components(m); ++c) {
        osdm_component_info ci = osdm_mesh_component(m, c);
        cJSON *co = cJSON_CreateObject();
        cJSON_AddNumberToObject(co, "vertices", ci.vertices);
        cJSON_AddNumberToObject(co, "edges", ci.edges);
        cJSON_AddNumberToObject(co, "faces", ci.faces);
        cJSON_AddNumberToObject(co, "boundary_loops", ci.boundary_loops);
        cJSON_AddNumberToObject(co, "genus", ci.genus);
        cJSON_AddNumberToObject(co, "euler_characteristic", ci.euler_characteristic);
        cJSON_AddItemToArray(comps, co);
    }
    cJSON *tm = cJSON_AddObjectToObject(o, "timings");
    cJSON_AddNumberToObject(tm, "read", t_read);
    cJSON_AddNumberToObject(tm, "validate", t_build);

    if (json) {
        char *s = cJSON_Print(o);
        puts(s);
        free(s);
    } else {
        printf("mesh: %s\nvertices: %d  edges: %d  faces: %d\ncomponents: %d  boundary loops: %d  genus: %d  "
               "euler characteristic: %d\n",
               path, tot.vertices, tot.edges, tot.faces, osdm_mesh_num_components(m), tot.boundary_loops,
               tot.genus, tot.euler_characteristic);
        if (osdm_mesh_num_reoriented_faces(m))
            printf("re-oriented faces: %d\n", osdm_mesh_num_reoriented_faces(m));
    }
    cJSON_Delete(o);
    osdm_mesh_destroy(m);
    return 0;
}
