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
  /// GL_DEPTH_COMPONENT32F), nearest filtering. With `levels`, storage for a whole mip chain is
  /// allocated with it (immutable storage where the driver has it), so that ensure_mipmaps or
  /// glGenerateMipmap fills levels instead of reallocating the texture and copying level 0.
  static Texture target(int width, int height, GLenum internal_format, bool levels = false);
  /// An empty float render target array of `layers` layers (GL_R32F, ...), nearest filtering.
  static Texture target_array(int width, int height, int layers, GLenum internal_format);
  /// An RGBA32F 2D array, one layer per image (all of one size); bilinear, or with `mipmaps`
  /// trilinear.
  static Texture array_from_images(const std::vector<Image>& images, bool mipmaps);

  /// Builds the mip chain (once) and switches minification to trilinear. Images are uploaded
  /// without one and get it when first sampled below their own resolution.
  void ensure_mipmaps();
  bool mipmapped() const { return mipmapped_; }
  /// A render target's mip chain built again from its level 0, which was just drawn (its
  /// contents change from render to render, unlike an image's), then filter_trilinear.
  void build_target_mips() const;
  /// Trilinear minification and bilinear magnification, as build_target_mips leaves them: for a
  /// target whose levels still hold its contents after other passes set other filters.
  void filter_trilinear() const;
  /// Storage for the mip levels exists (allocated with the texture, or by an earlier mip build),
  /// whether or not they hold the current contents.
  bool has_levels() const { return has_levels_; }

  /// Replaces the contents of an RGBA32F 2D texture (array: one image per layer) by images of its
  /// size, in place; the mip chain is dropped (ensure_mipmaps builds it again).
  void upload(const std::vector<const Image*>& images);

  /// Of this size, internal format and layers (0: a 2D texture)?
  bool matches(int width, int height, GLenum internal_format, int layers) const {
    return id_ && width_ == width && height_ == height && format_ == internal_format && layers_ == layers;
  }

  GLuint id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
  GLenum target_ = GL_TEXTURE_2D;
  GLenum format_ = 0;
  int layers_ = 0;
  bool mipmapped_ = false;
  bool has_levels_ = false;
};

/// Textures kept for reuse. Whoever needs one of a size and format takes a kept one if there is
/// one, else gets a new one. A texture's memory is paid for when first touched (a page fault per
/// 4 KiB, slow on virtual machines: ~170 ms for a 64 MB RGBA32F target at 2048^2); a scene of the
/// same size as the last one reuses the last one's textures instead.
class TexturePool {
 public:
  /// As Texture::target; with `levels`, a kept texture that has mip storage is preferred (and
  /// one that has none, without).
  Texture target(int width, int height, GLenum internal_format, bool levels = false);
  Texture image(const Image& image, bool mipmaps);  ///< as Texture::from_image (and the same preference)
  Texture image_array(const std::vector<Image>& images, bool mipmaps);  ///< as Texture::array_from_images
  void give(Texture&& texture);  ///< keeps it (an empty texture is ignored)
  void clear() { kept_.clear(); }
  std::size_t size() const { return kept_.size(); }
  int reused = 0;   ///< textures handed out from the pool (counts for the caller to reset)
  int created = 0;  ///< textures made new because none kept matched

 private:
  Texture take(int width, int height, GLenum internal_format, int layers, bool levels);
  std::vector<Texture> kept_;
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
  /// A framebuffer drawing into one layer of a target array.
  static Framebuffer with_layer(const Texture& array, int layer);
  void bind() const;  ///< binds it and sets the viewport to its size
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0;
};

/// Reads `channels` (1-4) float channels of a texture back into an Image (row 0 on top).
Image read_texture(const Texture& texture, int channels, Encoding encoding);

}  // namespace mock3d::render
