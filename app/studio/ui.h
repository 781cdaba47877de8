// The studio's UI: the dark theme and one call that lays out and draws every panel for a frame.
// Only the GUI thread calls these, between ImGui::NewFrame and ImGui::Render.
#pragma once

#include "app/studio/layout.h"
#include "app/studio/scene_views.h"
#include "app/studio/studio.h"

namespace p2m::studio {

struct UiFrame {
  unsigned viewport_texture[2] = {0, 0};  // in: the scene views' textures
  bool viewport_top_down = false;         // in: their row 0 is the top (else the bottom, GL's way)
  ViewportRequest viewport[2];            // out: the image sizes the viewport panel placed
  bool quit = false;                      // out: File > Quit
  Layout layout;                          // out: where the panels went
  double ui_fps = 0;                      // in: shown in the status line
};

void apply_theme();
void draw_ui(Studio& studio, UiFrame& frame);

// Panels (one file each), drawn into fixed rectangles.
void draw_files_panel(Studio& studio, const Rect& r);
void draw_pairing_panel(Studio& studio, const Rect& r);
void draw_log_panel(Studio& studio, const Rect& r);
void draw_viewports_panel(Studio& studio, UiFrame& frame, const Rect& r);
void draw_inspector_panel(Studio& studio, const Rect& r);
void draw_timeline_panel(Studio& studio, const Rect& r);
void draw_training_panel(Studio& studio, const Rect& r);

// Shared by the panels: a fixed, undecorated-but-titled window at `r`.
bool begin_panel(const char* title, const Rect& r);
void end_panel();

}  // namespace p2m::studio
