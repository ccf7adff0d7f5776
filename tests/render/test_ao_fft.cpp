// Ambient occlusion by FFT (render/src/ao_fft.h) against the kernel summed sample by sample: a
// direct double-precision sum written here from SPEC §3, and the CPU reference renderer through
// the whole pass on llvmpipe (where the renderer takes the FFT path for whole-pixel spacings).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ao_fft.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/reference.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

// A(p) over the window, sample by sample, as ao_mean does it at whole-pixel offsets.
std::vector<double> direct_ao(const std::vector<float>& aux, int w, int h, int M, int s, bool gaussian) {
  std::vector<double> out(std::size_t(w) * std::size_t(h), 0.0);
  const double sigma = std::max(M * 0.5, 0.5);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float* c = &aux[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4];
      if (!(c[0] > 0.0f)) continue;
      double sum = 0.0, wsum = 0.0;
      for (int j = -M; j <= M; ++j)
        for (int i = -M; i <= M; ++i) {
          if (i == 0 && j == 0) continue;
          const int qx = x + i * s, qy = y + j * s;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const float* q = &aux[(std::size_t(qy) * std::size_t(w) + std::size_t(qx)) * 4];
          if (!(q[0] > 0.0f)) continue;
          const double len = std::sqrt(double(i * i + j * j)), ox = i / len, oy = -j / len;
          const double wt = gaussian ? std::exp(-(i * i + j * j) / (2.0 * sigma * sigma)) : 1.0;
          sum += wt * ((double(q[2]) - double(c[2])) * ox + (double(q[3]) - double(c[3])) * oy);
          wsum += wt;
        }
      out[std::size_t(y) * std::size_t(w) + std::size_t(x)] = wsum > 0 ? sum / wsum : 0.0;
    }
  return out;
}

TEST(AoFft, MatchesTheSampleBySampleSumForEveryWindow) {
  // A random field of unit normals over a domain with holes and a border it touches.
  const int w = 150, h = 110;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(-0.7f, 0.7f);
  std::vector<float> aux(std::size_t(w) * std::size_t(h) * 4, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* a = &aux[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4];
      const double dx = x - 60.0, dy = y - 50.0;
      const bool in = dx * dx + dy * dy < 55.0 * 55.0 && (x - 80) * (x - 80) + (y - 60) * (y - 60) > 100 && x > 3;
      a[0] = in ? 1.0f : 0.0f;
      a[2] = U(rng), a[3] = U(rng);
      a[1] = std::sqrt(std::max(0.0f, 1.0f - a[2] * a[2] - a[3] * a[3]));
    }
  struct Case {
    int M, s;
    bool gaussian;
  };
  for (const Case c : {Case{1, 1, false}, Case{4, 1, false}, Case{4, 3, true}, Case{16, 2, false}, Case{16, 1, true}, Case{32, 4, false}}) {
    SCOPED_TRACE("M " + std::to_string(c.M) + " s " + std::to_string(c.s) + (c.gaussian ? " gaussian" : ""));
    ASSERT_TRUE(render::ao_fft_applies(w, h, c.M, double(c.s)));
    std::vector<float> fft(std::size_t(w) * std::size_t(h));
    render::ao_by_fft(aux.data(), w, h, c.M, c.s, c.gaussian, fft.data());
    const std::vector<double> ref = direct_ao(aux, w, h, c.M, c.s, c.gaussian);
    double worst = 0.0;
    for (std::size_t p = 0; p < ref.size(); ++p) worst = std::max(worst, std::fabs(double(fft[p]) - ref[p]));
    EXPECT_LT(worst, 2e-6);  // measured: 1e-7 to 3e-7 (single precision)
    std::printf("M %d s %d%s: max |fft - direct| %.2e\n", c.M, c.s, c.gaussian ? " gaussian" : "", worst);
  }
  EXPECT_FALSE(render::ao_fft_applies(w, h, 4, 1.5));   // between pixels: the shader's bilinear samples
  EXPECT_FALSE(render::ao_fft_applies(32, 32, 4, 1.0));  // too small to be worth it
}

TEST(AoFft, ThePassAgreesWithTheReferenceRenderer) {
  // Whole-pixel spacings (the default 1/256 at 256, 512, 1024 is 1, 2, 4 pixels): on llvmpipe the
  // pass runs by FFT; on a GPU by the shader. Either way against the reference's direct sum.
  for (const auto& [size, M, gaussian] : {std::tuple<int, int, bool>{128, 4, false}, {128, 12, true}, {192, 16, false}}) {
    SCOPED_TRACE(std::to_string(size) + " M " + std::to_string(M));
    Scene scene = test::one_layer_scene(Light{});
    Layer& l = scene.layers[0];
    l.ao.enabled = true;
    l.ao.radius = M;
    l.ao.gaussian = gaussian;
    l.ao.spacing = 2.0 / size;  // 2 pixels
    const Image shape = data::rasterise_shape(data::torus(0.3, 0.15), size, size, {0.48, 0.5}, 2);
    const SceneAssets assets = test::assets_for(scene, shape);
    render::Renderer r(test::gl_context());
    r.set_scene(scene, assets);
    std::vector<render::ReferencePasses> ref;
    render::reference_render(scene, assets, {}, &ref, 2);
    const Image ao = r.render({0, 0, std::nullopt, render::View::AmbientOcclusion});
    std::string where;
    const double d = test::max_abs_diff(ao, ref[0].ao, &where);
    EXPECT_LT(d, 2e-6) << where;  // measured: 2e-7 to 4e-7, as the shader against the reference
    std::printf("%d^2, M %d: max |pass - reference| %.2e (%s)\n", size, M, d, test::gl_context().is_software() ? "FFT" : "shader");
  }
}

}  // namespace
}  // namespace mock3d
