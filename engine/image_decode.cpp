// The one translation unit holding stb_image's implementation, static so that no other copy of
// stb in the program can clash with it; PNG and JPEG only (what glTF allows without extensions).
#include "engine/image_decode.h"

#include <climits>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace p2m::engine {

Result<DecodedImage> decode_image(std::span<const unsigned char> bytes, const std::string& what, std::uint64_t max_pixels) {
  if (bytes.empty() || bytes.size() > std::size_t(INT_MAX))
    return Status::error(format_error(what, 0, "cannot decode image", "1 .. 2^31 bytes", std::to_string(bytes.size()) + " bytes"));
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &w, &h, &channels))
    return Status::error(format_error(what, 0, "cannot decode image", "PNG or JPEG", stbi_failure_reason()));
  if (w < 1 || h < 1 || std::uint64_t(w) * std::uint64_t(h) > max_pixels)
    return Status::error(format_error(what, 0, "image too large", "at most " + std::to_string(max_pixels) + " pixels",
                                      std::to_string(w) + "x" + std::to_string(h)));
  stbi_uc* pixels = stbi_load_from_memory(data, size, &w, &h, &channels, 4);
  if (!pixels) return Status::error(format_error(what, 0, "cannot decode image", "PNG or JPEG", stbi_failure_reason()));
  DecodedImage out;
  out.width = w;
  out.height = h;
  out.rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(pixels);
  return out;
}

}  // namespace p2m::engine
