/* osdm_cmp_cli.h: the osdm subcommands built on the comparison harness (compare/):
 * `osdm compare`, `osdm bench`, `osdm render`, `osdm demo`. In a build without the
 * harness (no OpenSubdiv or no Embree) each reports "not supported in this build". */
#ifndef OSDM_CMP_CLI_H
#define OSDM_CMP_CLI_H

int cmd_compare(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_demo(int argc, char **argv);

/* One line each for osdm's usage text. */
#define OSDM_CMP_USAGE_LINES \
    "  compare MESH [--json]     the spline against OpenSubdiv's Loop surface [--report DIR] [--rate R]\n" \
    "  bench MESH [--json]       evaluation throughput, spline and Loop, same points [--points N]\n" \
    "  render MESH -o OUT.png    an Embree ray-traced picture [--surface spline|loop|control]\n" \
    "  demo [--out DIR]          everything on the bundled genus-2 mesh, report in DIR (out/demo)\n"

#endif
