#include "program.h"

#include <set>

#include "mock3d/core/error.h"
#include "mock3d/render/shader_source.h"

namespace mock3d::render {
namespace {

std::string type_name(GLenum t) {
  switch (t) {
    case GL_FLOAT: return "float";
    case GL_FLOAT_VEC2: return "vec2";
    case GL_FLOAT_VEC3: return "vec3";
    case GL_FLOAT_VEC4: return "vec4";
    case GL_INT: return "int";
    case GL_INT_VEC2: return "ivec2";
    case GL_BOOL: return "bool";
    case GL_FLOAT_MAT3: return "mat3";
    case GL_FLOAT_MAT4: return "mat4";
    case GL_SAMPLER_2D: return "sampler2D";
    case GL_SAMPLER_2D_ARRAY: return "sampler2DArray";
    default: return "GL type " + std::to_string(t);
  }
}

bool is_sampler(GLenum t) { return t == GL_SAMPLER_2D || t == GL_SAMPLER_2D_ARRAY; }

std::string first_lines(const std::string& log) {
  std::string out;
  int lines = 0;
  for (char c : log) {
    if (c == '\n') {
      if (++lines == 3) break;
      out += " | ";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string ProgramInterface::variant() const {
  if (constants.empty()) return name;
  std::string v = name + "[";
  for (std::size_t i = 0; i < constants.size(); ++i)
    v += (i ? "," : "") + constants[i].name + "=" + std::to_string(constants[i].value);
  return v + "]";
}

std::string with_constants(const std::string& source, const std::vector<ConstantDecl>& constants) {
  if (constants.empty()) return source;
  std::string defines;
  for (const ConstantDecl& c : constants) defines += "#define " + c.name + " " + std::to_string(c.value) + "\n";
  const std::size_t eol = source.find('\n');
  if (source.rfind("#version", 0) != 0 || eol == std::string::npos) return defines + source;
  return source.substr(0, eol + 1) + defines + source.substr(eol + 1);
}

GLuint compile_stage(GLenum stage, const std::string& name, const std::string& source) {
  const GLuint s = glCreateShader(stage);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    fail("shader " + name, "does not compile: " + first_lines(log));
  }
  return s;
}

Program::Program(const ProgramInterface& decl) : decl_(decl) {
  const GLuint vs = compile_stage(GL_VERTEX_SHADER, decl.vertex, with_constants(shader_source(decl.vertex), decl.constants));
  const GLuint fs =
      compile_stage(GL_FRAGMENT_SHADER, decl.fragment, with_constants(shader_source(decl.fragment), decl.constants));
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(id_, len, nullptr, log.data());
    fail("program " + decl.variant(), "does not link: " + first_lines(log));
  }

  // Reflection: what GL sees must be exactly what the C++ side declared.
  std::map<std::string, std::pair<GLenum, int>> active;
  GLint count = 0;
  glGetProgramiv(id_, GL_ACTIVE_UNIFORMS, &count);
  for (GLint i = 0; i < count; ++i) {
    char buf[256];
    GLsizei len = 0;
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(id_, GLuint(i), sizeof(buf), &len, &size, &type, buf);
    std::string n(buf, std::size_t(len));
    if (n.size() > 3 && n.compare(n.size() - 3, 3, "[0]") == 0) n.resize(n.size() - 3);
    active[n] = {type, size};
  }
  const std::string where = "program " + decl.variant();
  std::set<std::string> declared;
  for (const UniformDecl& u : decl.uniforms) {
    declared.insert(u.name);
    auto it = active.find(u.name);
    if (it == active.end())
      fail(where, "declares uniform " + u.name + " but the shader has no active uniform of that name (unused or misspelt?)");
    if (it->second.first != u.type || it->second.second != u.array_size)
      fail(where, "uniform " + u.name + " is declared " + type_name(u.type) + "[" + std::to_string(u.array_size) +
                      "] but the shader has " + type_name(it->second.first) + "[" + std::to_string(it->second.second) + "]");
    Slot s;
    s.location = glGetUniformLocation(id_, u.name.c_str());
    s.type = u.type;
    s.array_size = u.array_size;
    uniforms_[u.name] = s;
  }
  int unit = 0;
  glUseProgram(id_);
  for (const SamplerDecl& sd : decl.samplers) {
    declared.insert(sd.name);
    auto it = active.find(sd.name);
    if (it == active.end()) fail(where, "declares sampler " + sd.name + " but the shader does not use it");
    if (it->second.first != sd.type)
      fail(where, "sampler " + sd.name + " is declared " + type_name(sd.type) + " but the shader has " + type_name(it->second.first));
    SamplerSlot s;
    s.location = glGetUniformLocation(id_, sd.name.c_str());
    s.type = sd.type;
    s.unit = unit++;
    glUniform1i(s.location, s.unit);
    samplers_[sd.name] = s;
  }
  for (const auto& [n, t] : active)
    if (!declared.count(n))
      fail(where, "the shader has " + std::string(is_sampler(t.first) ? "sampler " : "uniform ") + n + " (" +
                      type_name(t.first) + ") that the C++ interface does not declare");
  glGenVertexArrays(1, &vao_);
  check_gl(("building program " + decl.name).c_str());
}

Program::~Program() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (id_) glDeleteProgram(id_);
}

void Program::use() { glUseProgram(id_); }

Program::Slot& Program::slot(const std::string& name, GLenum type, int count) {
  auto it = uniforms_.find(name);
  if (it == uniforms_.end()) fail("program " + decl_.variant(), "sets uniform " + name + ", which it does not declare");
  if (it->second.type != type || count > it->second.array_size)
    fail("program " + decl_.variant(), "sets uniform " + name + " as " + type_name(type) + "[" + std::to_string(count) +
                                      "] but it is declared " + type_name(it->second.type) + "[" +
                                      std::to_string(it->second.array_size) + "]");
  it->second.set = true;
  use();
  return it->second;
}

void Program::set(const std::string& n, float x) { glUniform1f(slot(n, GL_FLOAT, 1).location, x); }
void Program::set(const std::string& n, float x, float y) { glUniform2f(slot(n, GL_FLOAT_VEC2, 1).location, x, y); }
void Program::set(const std::string& n, float x, float y, float z) {
  glUniform3f(slot(n, GL_FLOAT_VEC3, 1).location, x, y, z);
}
void Program::set(const std::string& n, float x, float y, float z, float w) {
  glUniform4f(slot(n, GL_FLOAT_VEC4, 1).location, x, y, z, w);
}
void Program::set(const std::string& n, int x) { glUniform1i(slot(n, GL_INT, 1).location, x); }
void Program::set_array(const std::string& n, const std::vector<int>& v) {
  glUniform1iv(slot(n, GL_INT, int(v.size())).location, GLsizei(v.size()), v.data());
}
void Program::set_array(const std::string& n, const std::vector<float>& v) {
  glUniform1fv(slot(n, GL_FLOAT, int(v.size())).location, GLsizei(v.size()), v.data());
}
void Program::set_array_vec2(const std::string& n, const std::vector<float>& v) {
  glUniform2fv(slot(n, GL_FLOAT_VEC2, int(v.size() / 2)).location, GLsizei(v.size() / 2), v.data());
}

void Program::set_array_vec3(const std::string& n, const std::vector<float>& v) {
  glUniform3fv(slot(n, GL_FLOAT_VEC3, int(v.size() / 3)).location, GLsizei(v.size() / 3), v.data());
}

void Program::set_array_vec4(const std::string& n, const std::vector<float>& v) {
  glUniform4fv(slot(n, GL_FLOAT_VEC4, int(v.size() / 4)).location, GLsizei(v.size() / 4), v.data());
}

void Program::texture(const std::string& n, GLuint tex) {
  auto it = samplers_.find(n);
  if (it == samplers_.end()) fail("program " + decl_.variant(), "binds sampler " + n + ", which it does not declare");
  if (tex == 0) fail("program " + decl_.variant(), "binds texture 0 to sampler " + n);
  it->second.bound = tex;
}

void Program::bind_for_draw() {
  // Sampler bindings last one draw attempt, successful or not.
  std::map<std::string, SamplerSlot> bound = samplers_;
  for (auto& [n, s] : samplers_) s.bound = 0;
  for (const auto& [n, s] : uniforms_)
    if (!s.set) fail("program " + decl_.variant(), "draw with uniform " + n + " never set");
  for (const auto& [n, s] : bound)
    if (!s.bound) fail("program " + decl_.variant(), "draw with sampler " + n + " unbound");
  use();
  for (const auto& [n, s] : bound) {
    glActiveTexture(GLenum(GL_TEXTURE0 + s.unit));
    glBindTexture(s.type == GL_SAMPLER_2D_ARRAY ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_2D, s.bound);
  }
}

void Program::finish_draw() { check_gl(("drawing " + decl_.name).c_str()); }

void Program::draw() {
  bind_for_draw();
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  finish_draw();
}

void Program::draw_triangles(GLuint vao, int vertex_count) {
  if (vao == 0 || vertex_count < 0 || vertex_count % 3 != 0)
    fail("program " + decl_.variant(), "draw_triangles needs a vertex array and a multiple of 3 vertices");
  bind_for_draw();
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, vertex_count);
  glBindVertexArray(0);
  finish_draw();
}

}  // namespace mock3d::render
