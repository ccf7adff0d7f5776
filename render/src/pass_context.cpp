#include "pass_context.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mock3d::render {

std::string key_of(const std::vector<double>& values) {
  std::ostringstream s;
  s.precision(17);
  for (double v : values) s << v << ';';
  return s.str();
}

std::vector<double> light_values(const std::vector<Light>& lights) {
  std::vector<double> v;
  for (const Light& l : lights) {
    const glm::dvec3 x = l.type == LightType::Point ? l.position : l.direction;
    v.insert(v.end(), {double(l.type == LightType::Point), x.x, x.y, x.z, l.falloff_distance});
  }
  return v;
}

float lod_for(int src_w, int src_h, int dst_w, int dst_h) {
  const double r = std::max(double(src_w) / dst_w, double(src_h) / dst_h);
  return r <= 1.0 ? 0.0f : float(std::log2(r));
}

int wrap_code(Wrap w) { return w == Wrap::Clamp ? 0 : w == Wrap::Mirror ? 1 : 2; }

int mip_levels(int w, int h) { return int(std::floor(std::log2(double(std::max(w, h))))); }

int displacement_code(const Layer& layer, bool has_map) {
  return has_map ? (layer.displacement_mode == DisplacementMode::Absolute ? 2 : 1) : 0;
}

Program& PassContext::program(const ProgramInterface& decl) {
  std::unique_ptr<Program>& p = variants_[decl.variant()];
  if (!p) {
    const auto t0 = Clock::now();
    p = std::make_unique<Program>(decl);
    stats.programs_compiled += 1;
    stats.compile_ms += ms_since(t0);
  }
  return *p;
}

PassTiming& PassContext::timing(const std::string& name) {
  for (PassTiming& p : stats.passes)
    if (p.name == name) return p;
  stats.passes.push_back({name, 0, 0.0, 0});
  return stats.passes.back();
}

void PassContext::add_stage(const std::string& name, double ms) {
  for (PassTiming& p : stats.stages)
    if (p.name == name) {
      p.runs += 1;
      p.gpu_ms += ms;
      return;
    }
  stats.stages.push_back({name, 1, ms, 0});
}

float PassContext::lod_with_mips(Texture& t, int w, int h) {
  const float lod = lod_for(t.width(), t.height(), w, h);
  if (lod > 0 && !t.mipmapped()) timed("mipmaps", [&] { t.ensure_mipmaps(); });
  return lod;
}

void PassContext::light_uniforms(Program& p, const std::vector<Light>& lights, bool with_falloff, bool count_is_constant) {
  const std::size_t slots = count_is_constant ? lights.size() : std::size_t(kMaxLights);
  std::vector<int> types;
  std::vector<float> vecs, falloff;
  for (const Light& l : lights) {
    types.push_back(l.type == LightType::Point ? 0 : 1);
    const glm::dvec3 v = l.type == LightType::Point ? l.position : l.direction;
    vecs.insert(vecs.end(), {float(v.x), float(v.y), float(v.z)});
    falloff.push_back(float(l.falloff_distance));
  }
  while (types.size() < slots) {
    types.push_back(0);
    vecs.insert(vecs.end(), {0.f, 0.f, 1.f});
    falloff.push_back(0.f);
  }
  if (!count_is_constant) p.set("u_light_count", int(lights.size()));
  p.set_array("u_light_type", types);
  p.set_array_vec3("u_light_vec", vecs);
  if (with_falloff) p.set_array("u_light_falloff", falloff);
}

std::vector<std::array<int, 4>> cover_rects(const std::vector<float>& tiles, int tw, int th, int w, int h) {
  constexpr int T = kCoverTile;
  std::vector<std::array<int, 4>> done, open;  // open: rectangles reaching the row above
  for (int j = 0; j < th; ++j) {
    std::vector<std::array<int, 4>> row;
    for (int i = 0; i < tw;) {
      if (!(tiles[std::size_t(j) * std::size_t(tw) + std::size_t(i)] > 0.0f)) {
        ++i;
        continue;
      }
      int i1 = i;
      while (i1 < tw && tiles[std::size_t(j) * std::size_t(tw) + std::size_t(i1)] > 0.0f) ++i1;
      std::array<int, 4> r{i * T, j * T, std::min(i1 * T, w), std::min((j + 1) * T, h)};
      const auto above = std::find_if(open.begin(), open.end(), [&](const auto& a) { return a[0] == r[0] && a[2] == r[2]; });
      if (above != open.end()) {
        r[1] = (*above)[1];
        open.erase(above);
      }
      row.push_back(r);
      i = i1;
    }
    done.insert(done.end(), open.begin(), open.end());
    open = std::move(row);
  }
  done.insert(done.end(), open.begin(), open.end());
  return done;
}

bool covers_part(const std::vector<std::array<int, 4>>& rects, int w, int h) {
  long long covered = 0;
  for (const auto& r : rects) covered += (long long)(r[2] - r[0]) * (r[3] - r[1]);
  return covered < (long long)w * h * 9 / 10;
}

}  // namespace mock3d::render
