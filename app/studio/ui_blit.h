// Viewport images copied instead of drawn. ImGui shows a viewport as a textured, blended quad;
// on llvmpipe that costs ~10 ns per pixel, and a playing viewport is redrawn every frame. An
// image drawn at its texture's size, on whole pixels, untinted and from an opaque texture is the
// texture's pixels, so it is copied with glBlitFramebuffer (a memcpy in llvmpipe), and what lies
// under it is not drawn at all: inside it the redraw starts at its command.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "app/studio/pixel_rects.h"

struct ImDrawCmd;
struct ImDrawData;

namespace p2m::studio {

// The pixels a command's clip rectangle lets through, truncated as the renderer's scissor is.
PixelRect command_scissor(const ImDrawCmd& cmd, const ImDrawData& data);

struct BlitSource {  // a framebuffer holding an opaque texture's pixels
  unsigned framebuffer = 0;
  int width = 0, height = 0;
  bool top_down = false;  // texture row 0 is the picture's top (else its bottom)
};
// The blit source for a texture, or framebuffer 0 when it must be drawn as usual.
using BlitSourceOf = std::function<BlitSource(std::uintptr_t texture)>;

struct BlitImage {
  int command = 0;       // its command's place among all commands of the draw data, in order
  PixelRect screen;      // framebuffer pixels it covers (clipped by its command), origin top left
  PixelRect image;       // the whole image's pixels, origin top left (screen is inside it)
  BlitSource source;
};

// The commands of `data` that can be copied: one quad (6 indices, 4 vertices) of a texture with a
// source of its size, white, on whole pixels, showing the texture upright: UVs (0,1) at the top
// left and (1,0) at the bottom right for bottom-up rows, (0,0) and (1,1) for top-down ones.
std::vector<BlitImage> find_blit_images(const ImDrawData* data, int fb_width, int fb_height, const BlitSourceOf& source_of);

struct RedrawRegion {
  PixelRect rect;
  int first_command = 0;  // commands before it are hidden here (under an opaque image)
};

// The disjoint `dirty` rectangles cut along the images: the parts inside image k redraw from its
// command on, the rest from the first command.
std::vector<RedrawRegion> redraw_regions(const std::vector<PixelRect>& dirty, const std::vector<BlitImage>& images);

}  // namespace p2m::studio
