// Contact labels per foot for the source and the retargeted target on the source's timeline,
// and where they disagree: what the timeline's contact strips draw.
#pragma once

#include <string>
#include <vector>

#include "app/studio/document.h"
#include "app/studio/pairing_info.h"

namespace p2m::studio {

struct ContactStrips {
  int frames = 0;                                  // source frames (the strip's x axis)
  std::vector<std::string> labels;                 // one per foot row
  std::vector<std::vector<unsigned char>> source;  // [row][source frame]
  std::vector<std::vector<unsigned char>> target;  // [row][source frame]; empty rows without a target motion
  int disagreements(int row) const;                // frames where both exist and differ
};

// Rows follow the pairing's feet (matched by role) when `feet` is given, else the source's feet
// in order with the target's feet by index. `target` (the retargeted preview) may be null; it is
// sampled at the source's frame times.
ContactStrips build_contact_strips(const ClipView& source, const ClipView* target, const std::vector<Correspondence>* feet);

}  // namespace p2m::studio
