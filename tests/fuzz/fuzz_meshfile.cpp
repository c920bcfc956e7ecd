// fuzz_meshfile.cpp: libFuzzer harness for the PLY and STL readers behind
// osdm_read_mesh_file (osd_manifold/meshFile.cpp over OpenMesh). The bytes go to a
// temporary file per run (the entry point takes a path): "DIR/osdm_fuzz_PID.ply"
// when they start with "ply", else ".stl" (ASCII or binary, as OpenMesh decides).
// DIR is /dev/shm when writable, else TMPDIR or /tmp; the file is overwritten in
// place and cut to size, never truncated to 0 first (on ext4 that makes every
// close() flush to disk: 100 runs/s instead of thousands).
// Checks as for the OBJ/OFF parsers (fuzz_parser.h): error record, empty output on
// failure, well-formed arrays, two reads bit-identical, small limits consistent,
// then osdm_mesh_create on the result.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <fcntl.h>
#include <unistd.h>

#include "fuzz_parser.h"
#include "osd_manifold/meshFile.h"

namespace {

std::string g_ply, g_stl;

void remove_files()
{
    std::remove(g_ply.c_str());
    std::remove(g_stl.c_str());
}

osdm_status read_via_file(const char *data, size_t size, const osdm_read_limits *limits, osdm_mesh_arrays *out,
                          osdm_error *err)
{
    const bool ply = size >= 3 && std::memcmp(data, "ply", 3) == 0;
    const std::string &path = ply ? g_ply : g_stl;
    int fd = open(path.c_str(), O_WRONLY | O_CREAT, 0600);
    FUZZ_CHECKF(fd >= 0, "cannot write %s", path.c_str());
    FUZZ_CHECK(size == 0 || pwrite(fd, data, size, 0) == (ssize_t)size);
    FUZZ_CHECK(ftruncate(fd, (off_t)size) == 0);
    FUZZ_CHECK(close(fd) == 0);
    return osdm_read_mesh_file(path.c_str(), limits, out, err);
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***)
{
    const char *dir = std::getenv("TMPDIR");
    if (access("/dev/shm", W_OK) == 0) dir = "/dev/shm";
    std::string base = std::string(dir && *dir ? dir : "/tmp") + "/osdm_fuzz_" + std::to_string(getpid());
    g_ply = base + ".ply";
    g_stl = base + ".stl";
    std::atexit(remove_files);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_parser_one(read_via_file, data, size);
}
