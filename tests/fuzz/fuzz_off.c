/* fuzz_off.c: libFuzzer harness for the OFF parser (osdm_parse_off), checks in
 * fuzz_parser.h. Seeds: ../shared/meshes (*.off), seeds/off, generated ones. */
#include "fuzz_parser.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fuzz_parser_one(osdm_parse_off, data, size); }
