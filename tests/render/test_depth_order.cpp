// Where the layers of a billboard scene take each depth rank (render/src/depth_order.h
// rank_tiles): the tiles the composite draws a layer over at each rank, against rectangles of
// known depths laid out by hand.
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <utility>
#include <vector>

#include "depth_order.h"
#include "mock3d/core/error.h"

namespace mock3d::render {
namespace {

constexpr int W = 37, H = 21;  // not a whole number of tiles either way: the last ones are clipped

// A layer covering pixels [x0, x1) x [y0, y1) at depth d, -1 elsewhere.
std::vector<float> rect_layer(int x0, int y0, int x1, int y1, float d) {
  std::vector<float> f(std::size_t(W) * H, -1.0f);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) f[std::size_t(y) * W + std::size_t(x)] = d;
  return f;
}

using Tiles = std::set<std::pair<int, int>>;

// The tiles (i, j) the rectangles cover, checking that they are whole tiles (clipped only by the
// output) and do not overlap.
Tiles tiles_of(const Rects& rects) {
  Tiles t;
  for (const auto& r : rects) {
    EXPECT_EQ(r[0] % kCoverTile, 0);
    EXPECT_EQ(r[1] % kCoverTile, 0);
    EXPECT_TRUE(r[2] % kCoverTile == 0 || r[2] == W) << r[2];
    EXPECT_TRUE(r[3] % kCoverTile == 0 || r[3] == H) << r[3];
    EXPECT_LT(r[0], r[2]);
    EXPECT_LT(r[1], r[3]);
    for (int j = r[1] / kCoverTile; j * kCoverTile < r[3]; ++j)
      for (int i = r[0] / kCoverTile; i * kCoverTile < r[2]; ++i) EXPECT_TRUE(t.insert({i, j}).second) << "tile " << i << ", " << j << " twice";
  }
  return t;
}

// Every tile holding a pixel of [x0, x1) x [y0, y1).
Tiles tiles_over(int x0, int y0, int x1, int y1) {
  Tiles t;
  for (int j = y0 / kCoverTile; j * kCoverTile < y1; ++j)
    for (int i = x0 / kCoverTile; i * kCoverTile < x1; ++i) t.insert({i, j});
  return t;
}

Tiles unite(Tiles a, const Tiles& b) {
  a.insert(b.begin(), b.end());
  return a;
}

// A backdrop at depth 0 over everything; card A over [8, 24) x [0, 16) at 0.5; card B over
// [20, 37) x [6, 21) at 0.3, so behind A where they overlap ([20, 24) x [6, 16)).
TEST(DepthOrder, EachLayerTakesARankWhereTheLayersBehindItCountIt) {
  const auto t = rank_tiles({rect_layer(0, 0, W, H, 0.0f), rect_layer(8, 0, 24, 16, 0.5f), rect_layer(20, 6, W, H, 0.3f)}, W, H);
  ASSERT_EQ(t.size(), 3u);
  for (const auto& l : t) ASSERT_EQ(l.size(), 3u);
  // The backdrop: rank 0 wherever it is, never another.
  EXPECT_EQ(tiles_of(t[0][0]), tiles_over(0, 0, W, H));
  EXPECT_TRUE(t[0][1].empty());
  EXPECT_TRUE(t[0][2].empty());
  // A: rank 1 where only the backdrop is behind it, rank 2 where B is too.
  EXPECT_TRUE(t[1][0].empty());
  EXPECT_EQ(tiles_of(t[1][1]), unite(tiles_over(8, 0, 24, 6), tiles_over(8, 6, 20, 16)));
  EXPECT_EQ(tiles_of(t[1][2]), tiles_over(20, 6, 24, 16));
  // B: rank 1 everywhere (A, where they overlap, is in front of it).
  EXPECT_TRUE(t[2][0].empty());
  EXPECT_EQ(tiles_of(t[2][1]), tiles_over(20, 6, W, H));
  EXPECT_TRUE(t[2][2].empty());
}

TEST(DepthOrder, EqualDepthsGoByLayerOrderAndUncoveredPixelsTakeNoRank) {
  // Two layers over the same pixels at the same depth: the later one is in front (rank 1).
  const auto t = rank_tiles({rect_layer(9, 9, 17, 17, 0.25f), rect_layer(9, 9, 17, 17, 0.25f)}, W, H);
  EXPECT_EQ(tiles_of(t[0][0]), tiles_over(9, 9, 17, 17));
  EXPECT_TRUE(t[0][1].empty());
  EXPECT_TRUE(t[1][0].empty());
  EXPECT_EQ(tiles_of(t[1][1]), tiles_over(9, 9, 17, 17));
  // A layer that covers nothing takes no rank anywhere; depth 0 counts as covered.
  const auto e = rank_tiles({rect_layer(0, 0, 0, 0, 0.0f), rect_layer(0, 0, 1, 1, 0.0f)}, W, H);
  EXPECT_TRUE(e[0][0].empty() && e[0][1].empty());
  EXPECT_EQ(tiles_of(e[1][0]), tiles_over(0, 0, 1, 1));
}

TEST(DepthOrder, DepthsOfTheWrongSizeAreRefused) {
  EXPECT_THROW(rank_tiles({std::vector<float>(10, 0.0f)}, W, H), Error);
  EXPECT_THROW(layer_bounds({std::vector<float>(10, 0.0f)}, {std::vector<float>(10, 0.0f)}, W, H), Error);
}

// What a mirror's ray can meet of a layer: the box of its pixels in scene units (S = 37 pixels a
// unit, rows from the top: row v spans y in [(21 - v - 1) / S, (21 - v) / S]) and its depths from
// the least of its back and its front less 0.03 to its greatest front.
TEST(DepthOrder, ALayersBoundsAreItsPixelsBoxAndTheDepthsAMirrorsRayMeets) {
  std::vector<float> front = rect_layer(8, 0, 24, 16, 0.5f), back = rect_layer(8, 0, 24, 16, 0.49f);
  back[std::size_t(3) * W + 10] = 0.2f;   // one deep pixel of shell
  front[std::size_t(15) * W + 23] = 0.6f;  // one raised pixel, in the last row and column
  const auto b = layer_bounds({front, rect_layer(0, 0, 0, 0, 0.0f)}, {back, rect_layer(0, 0, 0, 0, 0.0f)}, W, H);
  ASSERT_EQ(b.size(), 2u);
  const float S = 37.0f;
  EXPECT_FLOAT_EQ(b[0][0], 8 / S);
  EXPECT_FLOAT_EQ(b[0][1], (21 - 16) / S);
  EXPECT_FLOAT_EQ(b[0][2], 24 / S);
  EXPECT_FLOAT_EQ(b[0][3], 21 / S);
  EXPECT_FLOAT_EQ(b[0][4], 0.2f);
  EXPECT_FLOAT_EQ(b[0][5], 0.6f);
  EXPECT_GT(b[1][0], b[1][2]);  // a layer that covers nothing: an empty box
  // Without the deep pixel the least depth is the front less 0.03 (the back lies above it).
  back[std::size_t(3) * W + 10] = 0.49f;
  EXPECT_FLOAT_EQ(layer_bounds({front}, {back}, W, H)[0][4], 0.5f - 0.03f);
}

}  // namespace
}  // namespace mock3d::render
