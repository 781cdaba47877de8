// Decoding PNG/JPEG bytes (a glTF's base colour texture) to RGBA8 with stb_image.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/status.h"

namespace p2m::engine {

struct DecodedImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // top row first
};

// `what` names the image in messages. Images above `max_pixels` are refused before decoding.
Result<DecodedImage> decode_image(std::span<const unsigned char> bytes, const std::string& what,
                                  std::uint64_t max_pixels = 1u << 26);

}  // namespace p2m::engine
