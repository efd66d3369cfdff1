// The implementations of tinyobjloader and stb_image(_write), compiled from Debian's
// headers into the fuzzers with the sanitizers and coverage on, instead of linking
// libtinyobjloader.so and libstb.so: the same source (one Debian source package each),
// but instrumented, so that an out-of-bounds access inside them is reported where it
// happens and the fuzzer sees their branches.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
