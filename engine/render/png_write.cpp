// PNG output through stb_image_write; the one translation unit holding its implementation.
#include "engine/atomic_file.h"
#include "engine/render/image.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_WINDOWS_UTF8
#include <stb_image_write.h>

namespace p2m::render {

Status write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4)
    return Status::error(format_error(path, 0, "bad image for PNG", "width*height*4 bytes",
                                      std::to_string(rgba.size()) + " bytes for " + std::to_string(width) + "x" +
                                          std::to_string(height)));
  return engine::write_file_atomically(path, [&](const std::string& tmp) {
    if (!stbi_write_png(tmp.c_str(), width, height, 4, rgba.data(), width * 4))
      return Status::error(format_error(path, 0, "cannot write PNG", "a writable path", "write failed"));
    return Status::ok();
  });
}

}  // namespace p2m::render
