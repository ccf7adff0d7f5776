#include "texture.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mock3d/core/error.h"

namespace mock3d::render {
namespace {

std::vector<float> to_rgba(const Image& image) {
  std::vector<float> rgba(image.pixel_count() * 4, 0.0f);
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    rgba[p * 4 + 3] = 1.0f;
    for (int c = 0; c < std::min(image.channels, 4); ++c) rgba[p * 4 + std::size_t(c)] = image.pixels[p * std::size_t(image.channels) + std::size_t(c)];
  }
  return rgba;
}

void check_size(int w, int h) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (w <= 0 || h <= 0 || w > max_size || h > max_size)
    fail("OpenGL", std::to_string(w) + "x" + std::to_string(h) + " is beyond this GPU's texture limit of " +
                       std::to_string(max_size) + " per side");
}

}  // namespace

Texture::~Texture() {
  if (id_) glDeleteTextures(1, &id_);
}
Texture::Texture(Texture&& o) noexcept { *this = std::move(o); }
Texture& Texture::operator=(Texture&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteTextures(1, &id_);
    id_ = std::exchange(o.id_, 0u);
    width_ = o.width_;
    height_ = o.height_;
    target_ = o.target_;
    format_ = o.format_;
    layers_ = o.layers_;
    mipmapped_ = o.mipmapped_;
    has_levels_ = o.has_levels_;
  }
  return *this;
}

void Texture::ensure_mipmaps() {
  if (!id_ || mipmapped_) return;
  glBindTexture(target_, id_);
  glGenerateMipmap(target_);
  glTexParameteri(target_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  mipmapped_ = true;
  has_levels_ = true;
  check_gl("building mipmaps");
}

void Texture::build_target_mips() const {
  glBindTexture(target_, id_);
  glGenerateMipmap(target_);
  filter_trilinear();
}

void Texture::filter_trilinear() const {
  glBindTexture(target_, id_);
  glTexParameteri(target_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(target_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

Texture Texture::from_image(const Image& image, bool mipmaps) {
  check_size(image.width, image.height);
  Texture t;
  t.width_ = image.width;
  t.height_ = image.height;
  t.format_ = GL_RGBA32F;
  std::vector<float> rgba;  // 4-channel images go up as they are, without a copy
  if (image.channels != 4) rgba = to_rgba(image);
  glGenTextures(1, &t.id_);
  glBindTexture(GL_TEXTURE_2D, t.id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width, image.height, 0, GL_RGBA, GL_FLOAT,
               image.channels == 4 ? image.pixels.data() : rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  check_gl("uploading an image");
  if (mipmaps) t.ensure_mipmaps();
  return t;
}

Texture Texture::target_array(int width, int height, int layers, GLenum internal_format) {
  check_size(width, height);
  Texture t;
  t.width_ = width;
  t.height_ = height;
  t.format_ = internal_format;
  t.layers_ = layers;
  t.target_ = GL_TEXTURE_2D_ARRAY;
  glGenTextures(1, &t.id_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, t.id_);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GLint(internal_format), width, height, layers, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  check_gl("creating a render target array");
  return t;
}

Texture Texture::target(int width, int height, GLenum internal_format, bool levels) {
  check_size(width, height);
  Texture t;
  t.width_ = width;
  t.height_ = height;
  t.format_ = internal_format;
  glGenTextures(1, &t.id_);
  glBindTexture(GL_TEXTURE_2D, t.id_);
  const bool depth = internal_format == GL_DEPTH_COMPONENT32F || internal_format == GL_DEPTH_COMPONENT24;
  const int count = levels ? 1 + int(std::floor(std::log2(double(std::max(width, height))))) : 1;
  if (levels && (epoxy_gl_version() >= 42 || epoxy_has_gl_extension("GL_ARB_texture_storage"))) {
    glTexStorage2D(GL_TEXTURE_2D, count, internal_format, width, height);
  } else {
    for (int l = 0; l < count; ++l)
      glTexImage2D(GL_TEXTURE_2D, l, GLint(internal_format), std::max(width >> l, 1), std::max(height >> l, 1), 0,
                   depth ? GL_DEPTH_COMPONENT : GL_RGBA, GL_FLOAT, nullptr);
  }
  t.has_levels_ = levels;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  check_gl("creating a render target");
  return t;
}

Texture Texture::array_from_images(const std::vector<Image>& images, bool mipmaps) {
  if (images.empty()) fail("OpenGL", "empty texture array");
  const int w = images[0].width, h = images[0].height;
  check_size(w, h);
  for (const Image& im : images)
    if (im.width != w || im.height != h) fail("OpenGL", "texture array layers differ in size");
  Texture t;
  t.width_ = w;
  t.height_ = h;
  t.target_ = GL_TEXTURE_2D_ARRAY;
  t.format_ = GL_RGBA32F;
  t.layers_ = int(images.size());
  glGenTextures(1, &t.id_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, t.id_);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA32F, w, h, GLsizei(images.size()), 0, GL_RGBA, GL_FLOAT, nullptr);
  for (std::size_t i = 0; i < images.size(); ++i) {
    std::vector<float> rgba;
    if (images[i].channels != 4) rgba = to_rgba(images[i]);
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, GLint(i), w, h, 1, GL_RGBA, GL_FLOAT,
                    images[i].channels == 4 ? images[i].pixels.data() : rgba.data());
  }
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  check_gl("uploading control images");
  if (mipmaps) t.ensure_mipmaps();
  return t;
}

void Texture::upload(const std::vector<const Image*>& images) {
  if (format_ != GL_RGBA32F || int(images.size()) != std::max(layers_, 1)) fail("OpenGL", "upload: not this texture's kind");
  glBindTexture(target_, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Image& im = *images[i];
    if (im.width != width_ || im.height != height_) fail("OpenGL", "upload: the image is not this texture's size");
    std::vector<float> rgba;
    if (im.channels != 4) rgba = to_rgba(im);
    const float* data = im.channels == 4 ? im.pixels.data() : rgba.data();
    if (target_ == GL_TEXTURE_2D_ARRAY)
      glTexSubImage3D(target_, 0, 0, 0, GLint(i), width_, height_, 1, GL_RGBA, GL_FLOAT, data);
    else
      glTexSubImage2D(target_, 0, 0, 0, width_, height_, GL_RGBA, GL_FLOAT, data);
  }
  glTexParameteri(target_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(target_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(target_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(target_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  mipmapped_ = false;
  check_gl("uploading an image");
}

Texture TexturePool::take(int width, int height, GLenum internal_format, int layers, bool levels) {
  for (int pass = 0; pass < 2; ++pass)  // first one whose mip storage is as wanted, then any
    for (std::size_t i = 0; i < kept_.size(); ++i)
      if (kept_[i].matches(width, height, internal_format, layers) && (pass == 1 || kept_[i].has_levels() == levels)) {
        Texture t = std::move(kept_[i]);
        kept_.erase(kept_.begin() + std::ptrdiff_t(i));
        reused += 1;
        return t;
      }
  created += 1;
  return Texture();
}

Texture TexturePool::target(int width, int height, GLenum internal_format, bool levels) {
  Texture t = take(width, height, internal_format, 0, levels);
  if (!t) return Texture::target(width, height, internal_format, levels);
  glBindTexture(GL_TEXTURE_2D, t.id());  // as Texture::target leaves it
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

Texture TexturePool::image(const Image& image, bool mipmaps) {
  Texture t = take(image.width, image.height, GL_RGBA32F, 0, mipmaps);
  if (!t) return Texture::from_image(image, mipmaps);
  t.upload({&image});
  if (mipmaps) t.ensure_mipmaps();
  return t;
}

Texture TexturePool::image_array(const std::vector<Image>& images, bool mipmaps) {
  if (images.empty()) return Texture::array_from_images(images, mipmaps);  // (its error)
  Texture t = take(images[0].width, images[0].height, GL_RGBA32F, int(images.size()), mipmaps);
  if (!t) return Texture::array_from_images(images, mipmaps);
  std::vector<const Image*> list;
  for (const Image& im : images) list.push_back(&im);
  t.upload(list);
  if (mipmaps) t.ensure_mipmaps();
  return t;
}

void TexturePool::give(Texture&& texture) {
  if (texture) kept_.push_back(std::move(texture));
}

Framebuffer::~Framebuffer() {
  if (id_) glDeleteFramebuffers(1, &id_);
}
Framebuffer::Framebuffer(Framebuffer&& o) noexcept { *this = std::move(o); }
Framebuffer& Framebuffer::operator=(Framebuffer&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteFramebuffers(1, &id_);
    id_ = std::exchange(o.id_, 0u);
    width_ = o.width_;
    height_ = o.height_;
  }
  return *this;
}

Framebuffer Framebuffer::with(const std::vector<const Texture*>& attachments, const Texture* depth) {
  Framebuffer f;
  glGenFramebuffers(1, &f.id_);
  glBindFramebuffer(GL_FRAMEBUFFER, f.id_);
  if (depth) glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth->id(), 0);
  std::vector<GLenum> draw;
  for (std::size_t i = 0; i < attachments.size(); ++i) {
    glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D, attachments[i]->id(), 0);
    draw.push_back(GLenum(GL_COLOR_ATTACHMENT0 + i));
  }
  glDrawBuffers(GLsizei(draw.size()), draw.data());
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) fail("OpenGL", "float render targets are not supported by this GPU/driver");
  f.width_ = attachments[0]->width();
  f.height_ = attachments[0]->height();
  check_gl("creating a framebuffer");
  return f;
}

Framebuffer Framebuffer::with_layer(const Texture& array, int layer) {
  Framebuffer f;
  glGenFramebuffers(1, &f.id_);
  glBindFramebuffer(GL_FRAMEBUFFER, f.id_);
  glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, array.id(), 0, layer);
  const GLenum draw = GL_COLOR_ATTACHMENT0;
  glDrawBuffers(1, &draw);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    fail("OpenGL", "float render target arrays are not supported by this GPU/driver");
  f.width_ = array.width();
  f.height_ = array.height();
  check_gl("creating a framebuffer on a texture layer");
  return f;
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glViewport(0, 0, width_, height_);
}

Image read_texture(const Texture& texture, int channels, Encoding encoding) {
  Framebuffer f = Framebuffer::with({&texture});
  f.bind();
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  if (channels == 4) {  // straight into the image: no second buffer, no copy
    Image out(texture.width(), texture.height(), 4, 0.0f, encoding);
    glReadPixels(0, 0, texture.width(), texture.height(), GL_RGBA, GL_FLOAT, out.pixels.data());
    check_gl("reading back a render target");
    return out;
  }
  std::vector<float> rgba(std::size_t(texture.width()) * std::size_t(texture.height()) * 4);
  glReadPixels(0, 0, texture.width(), texture.height(), GL_RGBA, GL_FLOAT, rgba.data());
  check_gl("reading back a render target");
  Image out(texture.width(), texture.height(), channels, 0.0f, encoding);
  for (std::size_t p = 0; p < out.pixel_count(); ++p)
    for (int c = 0; c < channels; ++c) out.pixels[p * std::size_t(channels) + std::size_t(c)] = rgba[p * 4 + std::size_t(c)];
  return out;
}

}  // namespace mock3d::render
