// The one translation unit that compiles tinygltf's implementation (JSON via nlohmann-json3-dev).
// Every TU including tiny_gltf.h must define the same TINYGLTF_NO_* macros (class layout/defaults).
#define TINYGLTF_IMPLEMENTATION
// We read skeletons and animations only: images are never decoded or written, and external
// image files are never opened (the reader installs a no-op image loader).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
