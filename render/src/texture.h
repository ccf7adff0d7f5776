#pragma once
// RAII GL textures and float render targets. Images are uploaded with row 0 first and read back
// the same way, so texel (u, v) of a texture is pixel (u, v) of the image (row 0 on top).
#include <vector>

#include "gl.h"
#include "mock3d/core/image.h"

namespace mock3d::render {

class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(Texture&& o) noexcept;
  Texture& operator=(Texture&& o) noexcept;
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  /// An RGBA32F 2D texture of `image` (1-4 channels; missing ones 0, alpha 1). Bilinear
  /// filtering, clamp to edge; with `mipmaps`, trilinear minification (see ensure_mipmaps).
  static Texture from_image(const Image& image, bool mipmaps);
  /// An empty float render target (GL_RGBA32F, or GL_R32F etc., or a depth format such as
  /// GL_DEPTH_COMPONENT32F), nearest filtering.
  static Texture target(int width, int height, GLenum internal_format);
  /// An RGBA32F 2D array, one layer per image (all of one size); bilinear, or with `mipmaps`
  /// trilinear.
  static Texture array_from_images(const std::vector<Image>& images, bool mipmaps);

  /// Builds the mip chain (once) and switches minification to trilinear. Images are uploaded
  /// without one and get it when first sampled below their own resolution.
  void ensure_mipmaps();
  bool mipmapped() const { return mipmapped_; }

  GLuint id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
  GLenum target_ = GL_TEXTURE_2D;
  bool mipmapped_ = false;
};

/// A framebuffer with up to 4 colour attachments, and optionally a depth texture.
class Framebuffer {
 public:
  Framebuffer() = default;
  ~Framebuffer();
  Framebuffer(Framebuffer&& o) noexcept;
  Framebuffer& operator=(Framebuffer&& o) noexcept;
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  static Framebuffer with(const std::vector<const Texture*>& attachments, const Texture* depth = nullptr);
  void bind() const;  ///< binds it and sets the viewport to its size

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
};

/// Reads `channels` (1-4) float channels of a texture back into an Image (row 0 on top).
Image read_texture(const Texture& texture, int channels, Encoding encoding);

}  // namespace mock3d::render
