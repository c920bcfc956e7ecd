/* fuzz_obj.c: libFuzzer harness for the OBJ parser (osdm_parse_obj), checks in
 * fuzz_parser.h. Seeds: ../shared/meshes and bad/ (*.obj), seeds/obj, generated ones. */
#include "fuzz_parser.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fuzz_parser_one(osdm_parse_obj, data, size); }
