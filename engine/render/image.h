// An RGBA8 image, top row first, and writing it as PNG without ever leaving a half file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 is the top of the picture
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
};

// Writes `path.tmp-<pid>` and renames it over `path`; on failure nothing is left behind.
Status write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba);
inline Status write_png(const std::string& path, const Image& image) {
  return write_png(path, image.width, image.height, image.rgba);
}

}  // namespace p2m::render
