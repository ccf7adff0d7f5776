// Keying capture photos (foreground.h) against analytic sphere photos: the mask against the true
// disc, specks and holes cleaned without eroding the silhouette, the automatic key, parsing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "capture/sphere_photo.h"
#include "mock3d/capture/foreground.h"

namespace mock3d::capture {
namespace {

using test::render_sphere;
using test::SpherePhoto;

SpherePhoto grey_sphere() {
  SpherePhoto s;
  s.width = 160;
  s.height = 140;
  s.cx = 78.3;
  s.cy = 71.6;
  s.r = 50.2;
  for (auto& l : s.lights) l = {{0.4, 0.5, 0.77}, 0.7};
  return s;
}

bool in_disc(const SpherePhoto& s, int u, int v) {
  return std::hypot(u + 0.5 - s.cx, v + 0.5 - s.cy) < s.r;
}

double iou_with_disc(const Image& mask, const SpherePhoto& s) {
  double both = 0, either = 0;
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) {
      const bool a = mask.at(u, v) > 0.5f, b = in_disc(s, u, v);
      both += a && b;
      either += a || b;
    }
  return both / either;
}

double mask_area(const Image& mask) {
  double n = 0;
  for (float x : mask.pixels) n += x > 0.5f;
  return n;
}

void paint(Image& im, int u, int v, std::array<float, 3> rgb) {
  for (int c = 0; c < 3; ++c) im.at(u, v, c) = rgb[std::size_t(c)];
}

TEST(Foreground, KeyedMaskMatchesTheDisc) {
  const SpherePhoto s = grey_sphere();
  const Foreground fg = find_foreground(render_sphere(s), KeyOptions{}, "photo.png");
  const double iou = iou_with_disc(fg.mask, s), area = mask_area(fg.mask) / (3.14159265358979 * s.r * s.r);
  std::printf("    keyed: IoU %.4f with the disc, area %.4f of it\n", iou, area);
  EXPECT_GE(iou, 0.99);
  EXPECT_EQ(fg.specks_removed, 0);
}

TEST(Foreground, AutoKeyFindsTheYellowBackdrop) {
  const Foreground fg = find_foreground(render_sphere(grey_sphere()), KeyOptions{}, "photo.png");
  EXPECT_NEAR(fg.key[0], 1.0, 1.5 / 255);
  EXPECT_NEAR(fg.key[1], 1.0, 1.5 / 255);
  EXPECT_NEAR(fg.key[2], 0.0, 1.5 / 255);
}

TEST(Foreground, RemovesASpeckFillsAHoleAndKeepsTheSilhouette) {
  const SpherePhoto s = grey_sphere();
  Image photo = render_sphere(s);
  for (auto [du, dv] : {std::pair{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}})
    paint(photo, 12 + du, 14 + dv, {0.1f, 0.1f, 0.6f});
  for (int du = 0; du < 3; ++du) paint(photo, 70 + du, 60, {1.0f, 1.0f, 0.0f});  // key-coloured inside the disc
  const Foreground fg = find_foreground(photo, KeyOptions{}, "photo.png");
  EXPECT_EQ(fg.mask.at(12, 14), 0.0f) << "speck kept";
  for (int du = 0; du < 3; ++du) EXPECT_EQ(fg.mask.at(70 + du, 60), 1.0f) << "hole pixel " << du << " not filled";
  EXPECT_EQ(fg.specks_removed, 2);
  const double area = mask_area(fg.mask), truth = 3.14159265358979 * s.r * s.r;
  EXPECT_NEAR(area / truth, 1.0, 0.005) << "silhouette eroded or grown: " << area << " vs " << truth;
  EXPECT_GE(iou_with_disc(fg.mask, s), 0.99);
  const Foreground clean = find_foreground(render_sphere(s), KeyOptions{}, "photo.png");
  EXPECT_EQ(fg.mask.pixels, clean.mask.pixels) << "cleaning changed more than the speck and the hole";
}

TEST(Foreground, KeysARedGreenPhotoWithoutDeletingTheDarkerYellowObject) {
  SpherePhoto s = grey_sphere();
  s.lights[0] = {{0.75, 0.12, 0.65}, 0.85};
  s.lights[1] = {{-0.1, 0.7, 0.7}, 0.75};
  s.lights[2] = {{0, 0, 1}, 0};
  EXPECT_GE(iou_with_disc(find_foreground(render_sphere(s), KeyOptions{}, "rg.png").mask, s), 0.99);
}

TEST(Foreground, GrabCutRefinementKeepsTheDisc) {
  const SpherePhoto s = grey_sphere();
  KeyOptions o;
  o.grabcut = true;
  const Foreground fg = find_foreground(render_sphere(s), o, "photo.png");
  const double iou = iou_with_disc(fg.mask, s), area = mask_area(fg.mask) / (3.14159265358979 * s.r * s.r);
  std::printf("    grabcut: IoU %.4f with the disc, area %.4f of it\n", iou, area);
  EXPECT_GE(iou, 0.99);
}

TEST(Foreground, ExplicitKeyAndErrors) {
  const Image photo = render_sphere(grey_sphere());
  KeyOptions o;
  parse_key("#00ff00", o);  // nothing is green: every pixel is object
  test::expect_one_line_error([&] { find_foreground(photo, o, "photo.png"); }, {"photo.png: ", "nothing keyed"});
  o.tolerance = 2.0;  // every pixel within the box
  test::expect_one_line_error([&] { find_foreground(photo, o, "photo.png"); },
                              {"photo.png: ", "no object left", "--key"});
  test::expect_one_line_error([&] { find_foreground(Image(8, 8, 1), KeyOptions{}, "grey.png"); },
                              {"grey.png: ", "RGB"});
}

TEST(ParseKey, AcceptsAutoHexAndTriplesAndRefusesTheRest) {
  KeyOptions o;
  parse_key("#FF8000", o);
  EXPECT_FALSE(o.auto_key);
  EXPECT_DOUBLE_EQ(o.key[0], 1.0);
  EXPECT_DOUBLE_EQ(o.key[1], 128.0 / 255);
  EXPECT_DOUBLE_EQ(o.key[2], 0.0);
  parse_key("0, 255,12", o);
  EXPECT_DOUBLE_EQ(o.key[1], 1.0);
  EXPECT_DOUBLE_EQ(o.key[2], 12.0 / 255);
  parse_key("auto", o);
  EXPECT_TRUE(o.auto_key);
  for (const char* bad : {"#ff80", "#gg0000", "300,0,0", "1,2", "1,2,3,4", "yellow", ""})
    test::expect_one_line_error([&] { parse_key(bad, o, "--key"); }, {"--key: ", "#rrggbb"});
}

}  // namespace
}  // namespace mock3d::capture
