// tinygltf's implementation compiled into the fuzz targets, so that its parser is
// instrumented too (coverage, ASan, UBSan): Debian ships it as a prebuilt shared library,
// whose code libFuzzer could neither see nor check. The executable's definitions take
// precedence over the shared library's, so core's calls land here. Images are not decoded
// by core (mesh_io_gltf.cpp skips them), so the stb image code is left out.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>
