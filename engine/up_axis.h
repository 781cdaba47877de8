// The world's up axis of a skeleton's frame. Files state it (glTF is +Y up by its specification) or
// the analysis guesses it (BVH has no such field).
#pragma once

namespace p2m::engine {

enum class UpAxis { Y, Z };
inline int up_index(UpAxis up) { return up == UpAxis::Y ? 1 : 2; }

}  // namespace p2m::engine
