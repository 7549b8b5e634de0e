// A line of text drawn over a window's picture: the viewer's status line.
// Glyphs come from FreeType and a monospace system font (fonts-dejavu-core).
#pragma once

#include <memory>
#include <string>

namespace ulr {

class TextOverlay {
 public:
  // Needs a current GL context. Without FreeType's font the overlay is unavailable
  // (Draw does nothing) rather than an error: the title bar still shows the status.
  explicit TextOverlay(int pixel_height = 16);
  ~TextOverlay();
  bool available() const;
  // Draws `text` at the top-left of the current framebuffer on a dark band.
  void Draw(const std::string& text, int framebuffer_width, int framebuffer_height);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ulr
