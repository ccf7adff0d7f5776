#pragma once
// Rectangles drawn through rects.vert, two triangles each: the texel rectangles a light-line grid's
// stages draw (pass_shadow.cpp), the tiles of the output a layer covers (pass_composite.cpp).
#include <array>
#include <vector>

#include "gl.h"

namespace mock3d::render {

class Program;

class RectBatch {
 public:
  RectBatch();
  ~RectBatch();
  RectBatch(const RectBatch&) = delete;
  RectBatch& operator=(const RectBatch&) = delete;

  /// The rectangles to draw, (x0, y0, x1, y1) each in texels (x1, y1 past the last).
  void upload(const std::vector<std::array<int, 4>>& rects);
  /// Draws them with `p` (a rects.vert program) into a viewport of vw x vh texels, x scaled by x_scale.
  void draw(Program& p, float x_scale, int vw, int vh) const;

 private:
  GLuint vao_ = 0, vbo_ = 0;
  int vertices_ = 0;
};

}  // namespace mock3d::render
