// Building a Scene from clips without GL: a ClipTrack holds one clip in display space (Y up,
// ground at 0, scaled), layout_side_by_side places tracks next to each other, build_scene
// turns a frame of each track into instances (bones, joints, footprints, paths, ghosts, grid).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/analysis.h"
#include "engine/clip.h"
#include "engine/gltf_mesh.h"
#include "engine/render/scene.h"

namespace p2m::render {

// Display scale. kCommonHeight (the default) scales every skeleton to height 1 so a hamster
// and a T.rex are equally readable side by side; kTrueScale keeps metres (file units times the
// analysis' metres_per_unit) so relative sizes are real.
enum class DisplayScale { kCommonHeight, kTrueScale };

struct ClipTrack {
  std::string name;
  std::vector<int> parents;
  int joint_count = 0;
  int frame_count = 0;
  double fps = 30;
  float height = 1;         // display units
  float display_scale = 1;  // display units per file unit
  engine::UpAxis up = engine::UpAxis::Y;
  std::vector<glm::vec3> positions;  // [frame * joint_count + joint], display space
  std::vector<int> feet;
  std::vector<unsigned char> contacts;  // [frame * feet.size() + k]
  std::vector<glm::vec3> root_path;     // per frame, on the ground (y = 0)
  glm::mat4 display_from_file{1};       // file units and axes -> display space (up, ground, scale)
  // A skinned mesh on this clip's skeleton (attach_mesh), or none.
  std::shared_ptr<const engine::SkinnedMesh> mesh;
  std::vector<glm::mat4> skin;          // [frame * joint_count + joint]: bind space -> display space
  std::vector<Bounds> mesh_boxes;       // per joint: bind-space box of the vertices it moves (may be empty)
  glm::vec3 position(int frame, int joint) const { return positions[static_cast<size_t>(frame) * joint_count + joint]; }
  const glm::mat4* skin_at(int frame) const { return &skin[static_cast<size_t>(frame) * joint_count]; }
  bool in_contact(int frame, int foot) const { return contacts[static_cast<size_t>(frame) * feet.size() + foot] != 0; }
};

// Runs the analysis (up axis, height, feet, contacts) and forward kinematics of every frame.
// `known_up`: the up axis when the format fixes it (glTF: +Y), instead of the analysis' guess;
// without it the clip's own `up` (engine::Clip), else the guess.
Result<ClipTrack> make_clip_track(const engine::Clip& clip, DisplayScale scale = DisplayScale::kCommonHeight,
                                  std::optional<engine::UpAxis> known_up = std::nullopt);
// From precomputed parts (tests, or a GUI that already has an analysis).
Result<ClipTrack> make_clip_track(const engine::Clip& clip, const engine::SkeletonAnalysis& analysis,
                                  const std::vector<unsigned char>& contacts, DisplayScale scale);

// Binds `mesh` to the track of `clip` (the clip the track was made from, or any clip on the same
// skeleton): checks the joints match and computes the joint transforms of every frame.
Status attach_mesh(ClipTrack& track, const engine::Clip& clip, std::shared_ptr<const engine::SkinnedMesh> mesh);

// Display-space bounds of the track's skinned mesh at `frame` (empty without a mesh): the
// union of each joint's vertex box carried by that joint. A skinned vertex is a convex blend of
// points inside those carried boxes, so it lies within their union's bounds.
Bounds mesh_bounds(const ClipTrack& track, int frame);

// Turns every track about the vertical axis by one yaw so that the motion's principal direction
// (of the first track's root path over the whole clip) runs along +X, the direction the layout
// places tracks in and the default camera sees across: a diagonal walk then fills the picture
// instead of its corners. Leaves the tracks alone when the path has no clear direction (it
// travels less than a third of the height, or wanders about as much across as along). Returns
// the yaw applied (radians about +Y).
float align_to_motion(const std::vector<ClipTrack*>& tracks);

struct SceneOptions {
  double trajectory_window_s = 1.0;  // the root path shown this long into the past and future
  int ghost_every = 0;               // > 0: a pale pose every N frames inside the window
  bool grid = true;
  bool trajectories = true;
  bool contacts = true;
  bool mesh = true;   // draw tracks' skinned meshes (when they have one)
  bool bones = true;  // draw bones and joints
  glm::vec4 background{0.15f, 0.16f, 0.18f, 1};
  glm::vec4 contact_colour{1.0f, 0.85f, 0.1f, 1};
  // The ground stage (and the grid on it). Empty: fit to this frame's content.
  Bounds stage;
};

// One track at one frame, shifted by `offset` (display units) and drawn in `colour`.
struct TrackView {
  const ClipTrack* track = nullptr;
  int frame = 0;
  glm::vec3 offset{0};
  glm::vec4 colour{0.3f, 0.55f, 0.95f, 1};
};

// A frame range of a track to place; the layout keeps every frame of the range in view.
struct TrackSpan {
  const ClipTrack* track = nullptr;
  int first_frame = 0;
  int last_frame = 0;
};

struct Layout {
  std::vector<glm::vec3> offsets;  // per span
  Bounds stage;                    // the ground rectangle under all spans (y = 0)
  Bounds view;                     // what the camera should frame over the whole range: every
                                   // pose (and skinned mesh) of every span, from the ground up
};

// Left to right (+X) in the order given, a gap of half the tallest height between them.
Layout layout_side_by_side(const std::vector<TrackSpan>& spans, const SceneOptions& options);

Scene build_scene(const std::vector<TrackView>& views, const SceneOptions& options);

// The default colours: source blue, target orange, then more.
glm::vec4 track_colour(int index);

// The frame of `track` at the time of frame `frame` of a clip playing at `fps`, looping.
int frame_at_time(const ClipTrack& track, double time_s);

}  // namespace p2m::render
