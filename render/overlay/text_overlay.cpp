#include "render/overlay/text_overlay.h"

#include <epoxy/gl.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <filesystem>
#include <vector>

#include "render/gl/gl_objects.h"
#include "render/gl/shader_library.h"

namespace ulr {

struct TextOverlay::State {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int pixel_height = 16;
  gl::Program program;
  gl::Texture texture;
  gl::VertexArray empty;
  std::string text;  // what the texture holds
  int width = 0, height = 0;
  ~State() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

TextOverlay::TextOverlay(int pixel_height) : state_(std::make_unique<State>()) {
  state_->pixel_height = pixel_height;
  const char* fonts[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
                         "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
  if (FT_Init_FreeType(&state_->library) != 0) return;
  for (const char* font : fonts) {
    if (std::filesystem::exists(font) && FT_New_Face(state_->library, font, 0, &state_->face) == 0) break;
  }
  if (!state_->face) return;
  FT_Set_Pixel_Sizes(state_->face, 0, static_cast<FT_UInt>(pixel_height));
  state_->program = gl::LinkProgram({{GL_VERTEX_SHADER, "fullscreen.vert", ShaderSource("fullscreen.vert")},
                                     {GL_FRAGMENT_SHADER, "text_overlay.frag", ShaderSource("text_overlay.frag")}});
  state_->empty = gl::CreateVertexArray();
}

TextOverlay::~TextOverlay() = default;

bool TextOverlay::available() const { return state_->face != nullptr; }

void TextOverlay::Draw(const std::string& text, int framebuffer_width, int framebuffer_height) {
  if (!available() || text.empty()) return;
  State& s = *state_;
  if (text != s.text) {
    // Rasterize the line into a coverage bitmap: a band one line high, padded.
    const int pad = 4;
    const int ascent = static_cast<int>(s.face->size->metrics.ascender >> 6);
    const int line = static_cast<int>(s.face->size->metrics.height >> 6);
    int pen = pad;
    std::vector<uint8_t> bitmap;
    int width = pad;
    for (char c : text) width += static_cast<int>(FT_Load_Char(s.face, static_cast<unsigned char>(c), FT_LOAD_DEFAULT) == 0
                                                      ? s.face->glyph->advance.x >> 6 : 0);
    width += pad;
    const int height = line + 2 * pad;
    bitmap.assign(static_cast<size_t>(width) * height, 0);
    for (char c : text) {
      if (FT_Load_Char(s.face, static_cast<unsigned char>(c), FT_LOAD_RENDER) != 0) continue;
      const FT_GlyphSlot g = s.face->glyph;
      for (unsigned row = 0; row < g->bitmap.rows; ++row) {
        for (unsigned col = 0; col < g->bitmap.width; ++col) {
          const int x = pen + g->bitmap_left + static_cast<int>(col);
          const int y = pad + ascent - g->bitmap_top + static_cast<int>(row);
          if (x < 0 || y < 0 || x >= width || y >= height) continue;
          bitmap[static_cast<size_t>(y) * width + x] = g->bitmap.buffer[row * g->bitmap.pitch + col];
        }
      }
      pen += static_cast<int>(g->advance.x >> 6);
    }
    s.texture = gl::CreateTexture(GL_TEXTURE_2D);
    glTextureStorage2D(s.texture.id(), 1, GL_R8, width, height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(s.texture.id(), 0, 0, 0, width, height, GL_RED, GL_UNSIGNED_BYTE, bitmap.data());
    s.text = text;
    s.width = width;
    s.height = height;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  // The band at the top of the window; y counts from the bottom in GL.
  const int origin_y = std::max(0, framebuffer_height - s.height);
  glViewport(0, origin_y, std::min(s.width, framebuffer_width), s.height);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(s.program.id());
  glBindTextureUnit(0, s.texture.id());
  glUniform1i(glGetUniformLocation(s.program.id(), "u_glyphs"), 0);
  glUniform2i(glGetUniformLocation(s.program.id(), "u_origin"), 0, origin_y);
  glBindVertexArray(s.empty.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_BLEND);
  glViewport(0, 0, framebuffer_width, framebuffer_height);
}

}  // namespace ulr
