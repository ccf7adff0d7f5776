#include "mock3d/render/reference.h"

#include "mock3d/render/light_lines.h"
#include "mock3d/render/plan.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "cpu_lines.h"
#include "mock3d/core/glsl_math.h"
#include <glm/gtc/type_ptr.hpp>

namespace mock3d::glsl {
namespace {

// The accessors effects.glsl needs, over the current layer's decoded images (one per thread).
struct Grid {
  const Image* geo = nullptr;
  const Image* aux = nullptr;
};
thread_local Grid g_grid;

// The light-line grid of the `lines` shadow method (lines.glsl), row-major samples x lines.
struct LineArrays {
  int w = 0, h = 0;
  std::vector<vec4> bounds, result;
  std::vector<vec2> intervals;  // level 0 of the march's pyramid: each sample's line_interval
};
thread_local const LineArrays* g_lines = nullptr;

ivec2 grid_size() { return ivec2(g_grid.aux->width, g_grid.aux->height); }
vec4 texel_of_image(const Image& im, ivec2 t) {
  const int u = std::clamp(t.x, 0, im.width - 1), v = std::clamp(t.y, 0, im.height - 1);
  return vec4(im.at(u, v, 0), im.at(u, v, 1), im.at(u, v, 2), im.at(u, v, 3));
}
vec4 texel_geo(ivec2 t) { return texel_of_image(*g_grid.geo, t); }
vec4 texel_aux(ivec2 t) { return texel_of_image(*g_grid.aux, t); }

#define INOUT(T) T&
#define OUT(T) T&
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "mock3d/core/glsl/effects.glsl"
vec4 line_bounds_at(ivec2 t) { return g_lines->bounds[std::size_t(t.y) * std::size_t(g_lines->w) + std::size_t(t.x)]; }
vec4 line_result_at(ivec2 t) { return g_lines->result[std::size_t(t.y) * std::size_t(g_lines->w) + std::size_t(t.x)]; }
vec2 line_block_at(int, int sample, int line) {  // the reference marches every sample: level 0 only
  return g_lines->intervals[std::size_t(line) * std::size_t(g_lines->w) + std::size_t(sample)];
}
#include "mock3d/core/glsl/lines.glsl"
#include "mock3d/core/glsl/optics.glsl"
#pragma GCC diagnostic pop
#undef INOUT
#undef OUT

}  // namespace
}  // namespace mock3d::glsl

namespace mock3d::render {
namespace {

using glsl::ivec2;
using glsl::vec2;
using glsl::vec3;
using glsl::vec4;

vec4 px4(const Image& im, int u, int v) { return vec4(im.at(u, v, 0), im.at(u, v, 1), im.at(u, v, 2), im.at(u, v, 3)); }
void set4(Image& im, int u, int v, vec4 x) {
  for (int c = 0; c < 4; ++c) im.at(u, v, c) = float(x[c]);
}

// Bilinear lookup at a texture coordinate (u right, v down in [0, 1]), clamp to edge: GL_LINEAR.
vec4 sample_uv(const Image& im, vec2 uv) {
  vec4 r;
  for (int c = 0; c < 4; ++c) r[c] = glsl::real(im.bilinear(float(uv.x * im.width), float(uv.y * im.height), c));
  return r;
}

// A box-filtered mip chain (level 0 = the image), as glGenerateMipmap builds it.
std::vector<Image> mip_chain(const Image& base) {
  std::vector<Image> chain{base};
  while (chain.back().width > 1 || chain.back().height > 1) {
    const Image& p = chain.back();
    Image n(std::max(1, p.width / 2), std::max(1, p.height / 2), p.channels, 0.0f, p.encoding);
    for (int v = 0; v < n.height; ++v)
      for (int u = 0; u < n.width; ++u)
        for (int c = 0; c < p.channels; ++c) {
          double s = 0;
          int k = 0;
          for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
              const int x = std::min(2 * u + i, p.width - 1), y = std::min(2 * v + j, p.height - 1);
              s += double(p.at(x, y, c));
              ++k;
            }
          n.at(u, v, c) = float(s / k);
        }
    chain.push_back(std::move(n));
  }
  return chain;
}

vec4 sample_lod(const std::vector<Image>& chain, vec2 uv, double lod) {
  lod = std::clamp(lod, 0.0, double(chain.size() - 1));
  const int l0 = int(std::floor(lod));
  const int l1 = std::min(l0 + 1, int(chain.size()) - 1);
  const double f = lod - l0;
  const vec4 a = sample_uv(chain[std::size_t(l0)], uv);
  if (f <= 0.0) return a;
  return glm::mix(a, sample_uv(chain[std::size_t(l1)], uv), f);
}

Image premultiplied(const Image& in, BlendSpace blend) {
  Image img = in;
  if (img.encoding == Encoding::Data) img.encoding = Encoding::SRGB;
  convert_encoding(img, blend == BlendSpace::Linear ? Encoding::Linear : Encoding::SRGB);
  for (std::size_t p = 0; p < img.pixel_count(); ++p)
    for (int c = 0; c < 3; ++c) img.pixels[p * 4 + std::size_t(c)] *= img.pixels[p * 4 + 3];
  return img;
}

int wrap_code(Wrap w) { return w == Wrap::Clamp ? 0 : w == Wrap::Mirror ? 1 : 2; }

// lines.glsl steps 1-4 on the CPU: samples, a sequential segmented sum along each line, the
// shell, and every sample's march (no skipping: the oracle of the GPU's skipping march).
glsl::LineArrays line_arrays(const LineGrid& G, const Light& light, const glsl::ShadowParams& SP,
                             const ReferencePasses& P, int threads) {
  glsl::LineArrays A;
  A.w = G.samples;
  A.h = G.lines;
  const std::size_t n = std::size_t(A.w) * std::size_t(A.h);
  A.bounds.assign(n, vec4(0.0));
  A.result.assign(n, vec4(0.0));
  const glsl::LineFrame F = glsl::frame_of(G);
  const int type = light.type == LightType::Point ? 0 : 1;
  const vec3 v = light.type == LightType::Point ? light.position : light.direction;
  parallel_rows(A.h, threads, [&](int j) {
    glsl::g_grid = {&P.geo, &P.aux};
    std::vector<vec4> info(std::size_t(A.w)), surf(std::size_t(A.w));
    for (int i = 0; i < A.w; ++i) info[std::size_t(i)] = glsl::line_sample(F, ivec2(i, j), SP, surf[std::size_t(i)]);
    vec2 sum(0.0, 1.0);
    for (int i = 0; i < A.w; ++i) {
      const vec4& x = info[std::size_t(i)];
      sum = i == 0 ? vec2(x.x, x.y) : glsl::scan_combine(sum, vec2(x.x, x.y));
      A.bounds[std::size_t(j) * std::size_t(A.w) + std::size_t(i)] = glsl::line_shell(sum.x, x, surf[std::size_t(i)], SP);
    }
  });
  A.intervals.resize(A.bounds.size());
  parallel_rows(A.h, threads, [&](int j) {
    glsl::g_grid = {&P.geo, &P.aux};
    for (int i = 0; i < A.w; ++i) {
      const std::size_t x = std::size_t(j) * std::size_t(A.w) + std::size_t(i);
      A.intervals[x] = glsl::line_interval(F, ivec2(i, j), A.bounds[x], type, v, SP);
    }
  });
  parallel_rows(A.h, threads, [&](int j) {
    glsl::g_grid = {&P.geo, &P.aux};
    glsl::g_lines = &A;
    for (int i = 0; i < A.w; ++i)
      A.result[std::size_t(j) * std::size_t(A.w) + std::size_t(i)] = glsl::line_march(F, ivec2(i, j), type, v, SP, 0);
  });
  return A;
}

// The domain's bounding box in output pixels with the margin its decode can spread over
// (domain_box_margin), as the GPU pass gets it
// (through the layer's placement `rect`, fractions of the output).
vec4 domain_box(const ShapeMap& sm, const std::array<double, 4>& rect, int w, int h) {
  const std::array<int, 4> b = domain_bounds(sm);
  auto at = [&](int k, double f) { return (rect[std::size_t(k)] + f * rect[std::size_t(k) + 2]) * (k == 0 ? w : h); };
  const double m = domain_box_margin(std::max(rect[2] * w / std::max(1, sm.width), rect[3] * h / std::max(1, sm.height)));
  return vec4(at(0, double(b[0]) / sm.width) - m, at(1, double(b[1]) / sm.height) - m,
              at(0, double(b[2]) / sm.width) + m, at(1, double(b[3]) / sm.height) + m);
}

}  // namespace

Image reference_render(const Scene& scene, const SceneAssets& assets, const RenderOptions& options,
                       std::vector<ReferencePasses>* out_passes, int threads) {
  const int w = options.width > 0 ? options.width : assets.width;
  const int h = options.height > 0 ? options.height : assets.height;
  const std::vector<Light>& lights = options.lights ? *options.lights : scene.lights;
  if (lights.empty() || lights.size() > 4) fail("reference", "1 to 4 lights");
  if (scene.has_billboards() && scene.layers.size() > 1)
    fail("reference", "billboard scenes of several layers are composited per pixel in depth order, which the reference does not do");
  const double S = double(std::max(w, h));
  const vec2 size(w, h);

  Image behind(w, h, 4);
  const Image bg = premultiplied(assets.background, scene.blend);
  parallel_rows(h, threads, [&](int v) {
    for (int u = 0; u < w; ++u) set4(behind, u, v, sample_uv(bg, vec2((u + 0.5) / w, (v + 0.5) / h)));
  });
  const std::vector<Image> env_chain = mip_chain(premultiplied(assets.environment, scene.blend));
  if (out_passes) out_passes->clear();

  for (std::size_t li = 0; li < scene.layers.size(); ++li) {
    const Layer& L = scene.layers[li];
    const LayerAssets& A = assets.layers[li];
    const Image& enc = A.shape_encoded;
    if (w < enc.width || h < enc.height) fail("reference", "output smaller than the layer's maps (no mip levels in the reference)");
    ReferencePasses P;
    P.normal = Image(w, h, 4);
    P.aux = Image(w, h, 4);
    P.geo = Image(w, h, 4);
    P.shade = Image(w, h, 4);
    const ShapeMapOptions& o = L.shape_options;
    const int disp = A.shape.displacement_mode == DisplacementMode::None || A.shape.displacement.empty()
                         ? 0 : (L.displacement_mode == DisplacementMode::Absolute ? 2 : 1);
    Image disp_raw;
    if (disp) {
      disp_raw = A.shape.displacement;
      for (float& z : disp_raw.pixels) z = 0.5f * (z + 1.0f);
    }
    const vec2 flip(o.flip_x ? -1.0 : 1.0, o.flip_y ? -1.0 : 1.0);
    const int blue = o.blue == BlueChannel::Thickness ? 0 : o.blue == BlueChannel::NormalZ ? 1 : 2;
    const LayerPlacement place = layer_placement(L, assets.width, assets.height);
    const vec4 rect(place.rect[0] * w, place.rect[1] * h, place.rect[2] * w, place.rect[3] * h);
    // decode
    parallel_rows(h, threads, [&](int v) {
      for (int u = 0; u < w; ++u) {
        const vec2 muv = glsl::map_uv(vec2(u + 0.5, v + 0.5), rect);
        const bool on = glsl::on_map(muv);
        const float x = float(muv.x * enc.width), y = float(muv.y * enc.height);
        const vec4 e = on ? vec4(enc.bilinear(x, y, 0), enc.bilinear(x, y, 1), enc.bilinear(x, y, 2),
                                 enc.channels >= 4 ? double(enc.bilinear(x, y, 3)) : 1.0)
                          : vec4(0.5, 0.5, 0.0, 0.0);
        const double raw_height =
            disp ? double(disp_raw.bilinear(float(muv.x * disp_raw.width), float(muv.y * disp_raw.height), 0)) : 0.5;
        vec4 aux, geo;
        glsl::decode_sample(e, raw_height, blue, enc.channels >= 4 || !on, disp, flip, o.quality, o.n2_min, aux, geo);
        glsl::decoded_on_card(aux, place.ex, place.ey, place.en);
        set4(P.aux, u, v, aux);
        set4(P.geo, u, v, geo);
        set4(P.normal, u, v, aux.x > 0 ? vec4(aux.z, aux.w, aux.y, geo.z) : vec4(0, 0, 1, 0));
      }
    });
    // ambient occlusion
    if (L.ao.enabled) {
      P.ao = Image(w, h, 1);
      parallel_rows(h, threads, [&](int v) {
        glsl::g_grid = {&P.geo, &P.aux};
        for (int u = 0; u < w; ++u)
          P.ao.at(u, v) = L.ao.method == AoMethod::Heights
                              ? float(glsl::ao_heights(vec2(u + 0.5, v + 0.5), L.ao.reach, S, disp, L.shadow.displacement_scale,
                                                       glsl::dither4(glsl::ivec2(u, v))))
                              : float(glsl::ao_mean(vec2(u + 0.5, v + 0.5), L.ao.radius, L.ao.spacing * S, L.ao.gaussian));
      });
    }
    // shadows
    if (L.shadow.enabled) {
      const Shadow& s = L.shadow;
      const glsl::ShadowParams SP{s.normal_scale, s.displacement_scale, s.thickness_scale, s.film, o.n2_min, s.quantum,
                                  s.step, s.max_steps, disp, s.back == BackSide::Mirror ? 1 : 0, s.back_mirror,
                                  domain_box(A.shape, place.rect, w, h), s.thickness_lift};
      P.shadow = Image(w, h, 4, 1.0f);
      P.detail = Image(w, h, 4);
      // The `lines` method: each light's grid, sequentially summed and marched without skipping.
      std::vector<LineGrid> grids(lights.size());
      std::vector<glsl::LineArrays> arrays(lights.size());
      if (s.method == ShadowMethod::Lines) {
        const vec4 bx = SP.box;
        for (std::size_t k = 0; k < lights.size(); ++k) {
          grids[k] = light_line_grid(lights[k], {bx.x, bx.y, bx.z, bx.w}, w, h, s.step);
          if (grids[k].kind >= 0) arrays[k] = line_arrays(grids[k], lights[k], SP, P, threads);
        }
      }
      parallel_rows(h, threads, [&](int v) {
        glsl::g_grid = {&P.geo, &P.aux};
        for (int u = 0; u < w; ++u) {
          const vec2 px(u + 0.5, v + 0.5);
          const vec2 p = glsl::pixel_to_scene(px, size);
          for (std::size_t k = 0; k < lights.size(); ++k) {
            const Light& l = lights[k];
            const glsl::LightRay ray = glsl::light_ray(p, l.type == LightType::Point ? 0 : 1,
                                                       l.type == LightType::Point ? l.position : l.direction);
            vec3 len;
            if (grids[k].kind >= 0) {
              glsl::g_lines = &arrays[k];
              len = glsl::lines_shadow(px, glsl::frame_of(grids[k]), ray, SP, s.gain, glsl::kLinesEdge);
            } else {
              len = glsl::march_shadow(px, ray, SP);
            }
            P.shadow.at(u, v, int(k)) = float(glsl::shadow_term(vec2(len.x, len.y), s.film, s.gain));
            if (k == 0) set4(P.detail, u, v, vec4(len.z, len.x, len.y, 0.0));
          }
        }
      });
    }
    // shade
    const bool use_ao = L.ao.enabled, use_shadow = L.shadow.enabled;
    const bool use_diffuse = !(L.shadow.enabled && L.shadow.film > 0.0);
    const vec3 wts(use_diffuse ? L.combine.weight_diffuse : 0.0, use_ao ? L.combine.weight_ao : 0.0,
                   use_shadow ? L.combine.weight_shadow : 0.0);
    const int mode = int(L.combine.mode);
    const int axes = L.controls.axes;
    const bool at_surface = diffuse_at_surface(L, disp != 0, place.card);
    parallel_rows(h, threads, [&](int v) {
      for (int u = 0; u < w; ++u) {
        const vec3 n(P.normal.at(u, v, 0), P.normal.at(u, v, 1), P.normal.at(u, v, 2));
        const vec3 p = glsl::diffuse_point_position(glsl::pixel_to_scene(vec2(u + 0.5, v + 0.5), size), at_surface ? 1 : 0,
                                                    place.centre, place.en, double(P.geo.at(u, v, 3)), disp, L.shadow.displacement_scale);
        const double ca = use_ao ? glsl::ao_term(double(P.ao.at(u, v)), L.ao.gain, mode == 0) : 1.0;
        vec4 c(0.0);
        double sum = 0;
        for (std::size_t k = 0; k < lights.size(); ++k) {
          const Light& l = lights[k];
          double cd = 1.0;
          if (use_diffuse)
            cd = l.type == LightType::Point ? glsl::diffuse_point(n, p, l.position, l.falloff_distance)
                                            : glsl::diffuse_directional(n, l.direction);
          const double cs = use_shadow ? double(P.shadow.at(u, v, int(k))) : 1.0;
          const double ck = glsl::combine_terms(cd, ca, cs, mode, wts);
          c[int(k)] = ck;
          sum += ck;
        }
        if (axes == 1) c = vec4(std::min(sum, 1.0), 0, 0, 0);
        for (int k = 0; k < axes; ++k) c[k] = glsl::remap_shading(c[k], L.remap.center, L.remap.width, L.remap.bands);
        if (!(P.aux.at(u, v, 0) > 0.0f)) c = vec4(0.0);  // as the renderer's shading view: 0 off the layer (the composite reads none of it)
        set4(P.shade, u, v, c);
      }
    });
    // composite
    std::vector<Image> controls;
    for (const Image& c : A.controls) controls.push_back(premultiplied(c, scene.blend));
    const bool opaque = layer_is_opaque(L, controls_are_opaque(A));
    const bool reflect = L.reflection.enabled && !opaque, refract = L.refraction.enabled && !opaque;
    const std::vector<Image> behind_chain = refract && L.refraction.translucency > 0 ? mip_chain(behind) : std::vector<Image>{behind};
    const double a = std::log2(std::clamp(L.refraction.ior, 0.5, 2.0));
    const vec2 extent(w / S, h / S);
    const Light& l0 = lights[0];
    const vec3 lv = l0.type == LightType::Point ? l0.position : glm::normalize(l0.direction);
    const double env_levels = double(env_chain.size() - 1);
    const int K = L.controls.per_axis();
    Image next(w, h, 4);
    parallel_rows(h, threads, [&](int v) {
      for (int u = 0; u < w; ++u) {
        const vec4 here = px4(behind, u, v);
        const double cov = double(P.aux.at(u, v, 0));
        if (cov <= 0) {
          set4(next, u, v, here);
          continue;
        }
        const vec2 uv = glsl::map_uv(vec2(u + 0.5, v + 0.5), rect);  // the control images lie on the layer's maps
        const vec4 c = px4(P.shade, u, v);
        vec4 I(0.0);
        for (std::size_t i = 0; i < controls.size(); ++i)
          I += glsl::control_weight(int(i), c, axes, K) * sample_uv(controls[i], uv);
        vec4 seen = here;
        if (reflect || refract) {
          const vec2 nxy(P.aux.at(u, v, 2), P.aux.at(u, v, 3));
          const double T = double(P.geo.at(u, v, 2));
          const vec2 p = glsl::pixel_to_scene(vec2(u + 0.5, v + 0.5), size);
          vec4 refracted = here;
          const int is_card = place.card ? 1 : 0;
          if (refract) {
            const double t = L.refraction.depth * T * glsl::refraction_depth_scale(p, is_card, place.centre, place.en);
            const vec2 q = glsl::refraction_position(p, nxy, a, t);
            const double blur_px = L.refraction.translucency * std::fabs(a) * t * glm::length(nxy) * S;
            refracted = sample_lod(behind_chain, glsl::wrap_uv(q, extent, wrap_code(L.refraction.wrap)), std::log2(1.0 + blur_px));
          }
          double f = 0.0;
          vec4 reflected(0.0);
          if (reflect) {
            const vec2 r = glsl::reflection_position(p, nxy, glsl::optics_depth(p, is_card, place.centre, place.en),
                                                     L.reflection.offset, L.reflection.light_follow,
                                                     vec2(lv.x, lv.y), 0.5 * extent);
            const double rough = !A.gloss.empty() ? double(A.gloss.bilinear(float(uv.x * A.gloss.width), float(uv.y * A.gloss.height), 0))
                                                  : L.reflection.gloss;
            const double levels = (L.reflection.gloss > 0 || !A.gloss.empty()) ? env_levels : 0.0;
            reflected = sample_lod(env_chain, glsl::wrap_uv(r, extent, wrap_code(L.reflection.wrap)), std::clamp(rough, 0.0, 1.0) * levels);
            const Fresnel& fr = L.fresnel;
            if (fr.constant >= 0) {
              f = fr.constant;
            } else {
              auto packed = [](const std::vector<std::array<double, 2>>& cv, int q) {
                vec4 x(0.0);
                for (int e = 0; e < 2; ++e)
                  if (std::size_t(2 * q + e) < cv.size()) {
                    x[2 * e] = cv[std::size_t(2 * q + e)][0];
                    x[2 * e + 1] = cv[std::size_t(2 * q + e)][1];
                  }
                return x;
              };
              const double tf = glsl::fresnel_t(nxy, fr.sensitivity);
              const double fm = glsl::piecewise_linear(packed(fr.minus, 0), packed(fr.minus, 1), packed(fr.minus, 2),
                                                       packed(fr.minus, 3), int(fr.minus.size()), tf);
              const double fp = glsl::piecewise_linear(packed(fr.plus, 0), packed(fr.plus, 1), packed(fr.plus, 2),
                                                       packed(fr.plus, 3), int(fr.plus.size()), tf);
              f = std::clamp(glsl::fresnel_blend(fm, fp, a), 0.0, 1.0);
            }
          }
          seen = f * reflected + (1.0 - f) * refracted;
        }
        const vec4 layer = L.alpha * I + (1.0 - L.alpha * I.a) * seen;
        set4(next, u, v, cov * layer + (1.0 - cov) * here);
      }
    });
    behind = std::move(next);
    if (out_passes) out_passes->push_back(std::move(P));
  }

  const ReferencePasses* last = out_passes && !out_passes->empty() ? &out_passes->back() : nullptr;
  switch (options.view) {
    case View::Composite: break;
    default:
      if (!last) fail("reference", "intermediate views need the passes argument");
  }
  if (options.view == View::Shading) return last->shade;
  if (options.view == View::Normal) return last->normal;
  if (options.view == View::Coverage) return extract_channels(last->aux, 0, 1);
  if (options.view == View::AmbientOcclusion) return last->ao;
  if (options.view == View::Shadow) return last->shadow;
  if (options.view == View::Height) return last->detail;
  Image out = behind;
  out.encoding = scene.blend == BlendSpace::Linear ? Encoding::Linear : Encoding::SRGB;
  for (std::size_t p = 0; p < out.pixel_count(); ++p) {
    float* px = &out.pixels[p * 4];
    if (px[3] > 0.0f)
      for (int c = 0; c < 3; ++c) px[c] /= px[3];
  }
  if (out.encoding == Encoding::Linear) convert_encoding(out, Encoding::SRGB);
  return out;
}

}  // namespace mock3d::render
