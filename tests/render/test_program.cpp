// Program interfaces are declared in C++ and checked against GL reflection (STYLE.md item 5).
#include <gtest/gtest.h>

#include "mock3d/core/error.h"
#include "passes.h"
#include "program.h"
#include "support/gl_fixture.h"
#include "texture.h"

namespace mock3d::render {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Program, EveryShippedProgramMatchesItsDeclaration) {
  test::gl_context();
  std::vector<ProgramInterface> all = {blit_program(), ao_program(), ao_heights_program(), shadow_program(), lines_scan_program(), cast_march_program(),
                                       cast_combine_program(), cast_lifts_program(), layer_depth_program(), cover_tiles_program()};
  for (const auto& family : {decode_programs(), shade_programs(), composite_programs(), shadow_lines_programs()})
    all.insert(all.end(), family.begin(), family.end());
  for (const ProgramInterface& p : all) EXPECT_EQ(error_of([&] { Program prog(p); }), "") << p.variant();
}

TEST(Program, AWrongTypeOrAMissingOrAnUndeclaredUniformIsRefusedAtLink) {
  test::gl_context();
  ProgramInterface wrong_type = blit_program();
  wrong_type.uniforms[0].type = GL_FLOAT_VEC3;  // u_size is a vec2
  EXPECT_NE(error_of([&] { Program p(wrong_type); }).find("u_size is declared vec3"), std::string::npos);

  ProgramInterface missing = blit_program();
  missing.uniforms.push_back({"u_typo", GL_FLOAT});
  EXPECT_NE(error_of([&] { Program p(missing); }).find("u_typo"), std::string::npos);

  ProgramInterface undeclared = blit_program();
  undeclared.uniforms.pop_back();  // drop u_lod
  EXPECT_NE(error_of([&] { Program p(undeclared); }).find("does not declare"), std::string::npos);
}

TEST(Program, DrawingWithAnUnsetUniformOrUnboundSamplerIsAnErrorNotABlackImage) {
  test::gl_context();
  Program blit(blit_program());
  Texture target = Texture::target(4, 4, GL_RGBA32F);
  Framebuffer fb = Framebuffer::with({&target});
  fb.bind();
  blit.set("u_size", 4.0f, 4.0f);
  Image src(4, 4, 4, 0.5f);
  Texture tex = Texture::from_image(src, false);
  blit.texture("t_source", tex.id());
  EXPECT_NE(error_of([&] { blit.draw(); }).find("u_lod never set"), std::string::npos);
  blit.set("u_lod", 0.0f);
  EXPECT_NE(error_of([&] { blit.draw(); }).find("t_source unbound"), std::string::npos);  // bound per draw
  blit.texture("t_source", tex.id());
  EXPECT_EQ(error_of([&] { blit.draw(); }), "");
  EXPECT_NE(error_of([&] { blit.set("u_lod", 1); }).find("declared float"), std::string::npos);
}

}  // namespace
}  // namespace mock3d::render
