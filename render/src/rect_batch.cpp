#include "rect_batch.h"

#include "program.h"

namespace mock3d::render {

RectBatch::RectBatch() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, GLsizei(2 * sizeof(float)), nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

RectBatch::~RectBatch() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void RectBatch::upload(const std::vector<std::array<int, 4>>& rects) {
  std::vector<float> v;
  v.reserve(rects.size() * 12);
  for (const auto& r : rects) {
    const float x0 = float(r[0]), y0 = float(r[1]), x1 = float(r[2]), y1 = float(r[3]);
    v.insert(v.end(), {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1});
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  vertices_ = int(v.size() / 2);
}

void RectBatch::draw(Program& p, float x_scale, int vw, int vh) const {
  if (vertices_ == 0) return;
  p.set("u_texel_scale", x_scale, 1.0f);
  p.set("u_viewport", float(vw), float(vh));
  p.draw_triangles(vao_, vertices_);
}

}  // namespace mock3d::render
