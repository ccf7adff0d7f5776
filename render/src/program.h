#pragma once
// Shader programs that declare their interface in C++ (as Polyscope does): every uniform and
// sampler with its GLSL type. At link time the declaration is checked against GL's reflection
// (a declared name GL does not see, an active one not declared, or a type or array size that
// differs is an Error); drawing with a declared uniform never set, or a sampler unbound for this
// draw, is an Error too, never a black image.
#include <map>
#include <string>
#include <vector>

#include "gl.h"

namespace mock3d::render {

struct UniformDecl {
  std::string name;
  GLenum type;        ///< GL_FLOAT, GL_FLOAT_VEC2, GL_INT, ...
  int array_size = 1;
};

struct SamplerDecl {
  std::string name;
  GLenum type;        ///< GL_SAMPLER_2D, GL_SAMPLER_2D_ARRAY
};

/// A specialisation constant: `#define name value` ahead of both stages' source. A program's
/// variant is compiled for one scene's choices (which effects, which light type) and carries no
/// code for the others: a branch on a uniform costs both sides on SIMD hardware, and llvmpipe
/// executes every side of every such branch. The variant's uniforms are only those its code
/// uses, and the reflection check below holds each variant to its own declaration.
struct ConstantDecl {
  std::string name;  ///< K_... by convention
  int value = 0;
};

struct ProgramInterface {
  std::string name;
  std::string vertex;    ///< embedded stage name, e.g. "fullscreen.vert"
  std::string fragment;  ///< e.g. "composite.frag"
  std::vector<UniformDecl> uniforms;
  std::vector<SamplerDecl> samplers;
  int outputs = 1;       ///< colour attachments written
  std::vector<ConstantDecl> constants;  ///< the variant (empty: the program has one)

  /// "composite[K_REFLECT=1,K_REFRACT=0]": the name with the variant's constants, in order.
  std::string variant() const;
};

/// `source` with `#define` lines for `constants` after its `#version` line.
std::string with_constants(const std::string& source, const std::vector<ConstantDecl>& constants);

class Program {
 public:
  explicit Program(const ProgramInterface& decl);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  const std::string& name() const { return decl_.name; }

  void set(const std::string& name, float x);
  void set(const std::string& name, float x, float y);
  void set(const std::string& name, float x, float y, float z);
  void set(const std::string& name, float x, float y, float z, float w);
  void set(const std::string& name, int x);
  void set_array(const std::string& name, const std::vector<int>& v);
  void set_array(const std::string& name, const std::vector<float>& v);
  void set_array_vec2(const std::string& name, const std::vector<float>& xy);
  void set_array_vec3(const std::string& name, const std::vector<float>& xyz);
  void set_array_vec4(const std::string& name, const std::vector<float>& xyzw);
  /// Binds `texture` (of the declared sampler type) for the next draw.
  void texture(const std::string& name, GLuint texture);

  /// Draws a full-viewport triangle into the bound framebuffer, after checking that every
  /// declared uniform has been set and every sampler bound.
  void draw();
  /// Draws `vertex_count` vertices of `vao` (its attribute layout is the vertex stage's) as
  /// triangles into the bound framebuffer, with the same checks as draw().
  void draw_triangles(GLuint vao, int vertex_count);

 private:
  struct Slot {
    GLint location = -1;
    GLenum type = 0;
    int array_size = 1;
    bool set = false;
  };
  Slot& slot(const std::string& name, GLenum type, int count);
  void use();
  void bind_for_draw();   ///< the checks of draw(), then binds the program and its samplers
  void finish_draw();     ///< unbinds the samplers (they are bound per draw) and checks GL errors

  ProgramInterface decl_;
  GLuint id_ = 0;
  GLuint vao_ = 0;
  std::map<std::string, Slot> uniforms_;
  struct SamplerSlot {
    GLint location = -1;
    GLenum type = 0;
    int unit = 0;
    GLuint bound = 0;
  };
  std::map<std::string, SamplerSlot> samplers_;
};

/// Compiles one stage; errors name the stage and carry the compiler's first line.
GLuint compile_stage(GLenum stage, const std::string& name, const std::string& source);

}  // namespace mock3d::render
