// Camera responses (response.h): the sRGB standard's values, exact inverses, monotone curves,
// parsing.
#include <gtest/gtest.h>

#include <cmath>

#include "capture/sphere_photo.h"
#include "mock3d/capture/response.h"

namespace mock3d::capture {
namespace {

Response curve(std::vector<double> points) {
  Response r;
  r.kind = Response::Kind::Curve;
  r.curve = std::move(points);
  return r;
}

TEST(Response, SrgbFollowsIec61966) {
  const Response r;
  EXPECT_NEAR(r.to_linear(0.5), 0.214041140, 1e-9);
  EXPECT_NEAR(r.to_linear(0.04), 0.04 / 12.92, 1e-12);  // the linear segment
  EXPECT_NEAR(r.to_encoded(0.0031308), 0.0031308 * 12.92, 1e-9);
  EXPECT_EQ(r.to_linear(0.0), 0.0);
  EXPECT_NEAR(r.to_linear(1.0), 1.0, 1e-12);
  EXPECT_EQ(r.to_linear(-0.5), 0.0);  // clamped
  EXPECT_NEAR(r.to_linear(2.0), 1.0, 1e-12);
}

TEST(Response, EveryKindIsMonotoneAndItsInverseExact) {
  Response lin, g;
  lin.kind = Response::Kind::Linear;
  g.kind = Response::Kind::Gamma;
  g.gamma = 2.2;
  const Response c = curve({0.0, 0.01, 0.05, 0.2, 0.45, 1.0});
  for (const Response& r : {Response{}, lin, g, c}) {
    double last = -1;
    for (int k = 0; k <= 1000; ++k) {
      const double e = k / 1000.0, l = r.to_linear(e);
      EXPECT_GT(l, last) << r.describe() << " at " << e;
      EXPECT_NEAR(r.to_encoded(l), e, 1e-12) << r.describe() << " at " << e;
      last = l;
    }
  }
  EXPECT_NEAR(c.to_linear(0.3), 0.03, 1e-12);    // halfway between the points at 0.2 and 0.4
  EXPECT_NEAR(c.to_encoded(0.125), 0.5, 1e-12);  // halfway between 0.05 (at 0.4) and 0.2 (at 0.6)
}

TEST(Response, DescribesItself) {
  Response g;
  g.kind = Response::Kind::Gamma;
  g.gamma = 2.2;
  EXPECT_EQ(Response{}.describe(), "srgb");
  EXPECT_EQ(g.describe(), "gamma=2.2");
  EXPECT_EQ(curve({0, 0.25, 1}).describe(), "curve(3 points: 0, 0.25, 1)");
}

TEST(ParseResponse, AcceptsTheThreeFormsAndRefusesTheRest) {
  EXPECT_EQ(parse_response("srgb").kind, Response::Kind::SRGB);
  EXPECT_EQ(parse_response("Linear").kind, Response::Kind::Linear);
  const Response g = parse_response("gamma=1.8");
  EXPECT_EQ(g.kind, Response::Kind::Gamma);
  EXPECT_DOUBLE_EQ(g.gamma, 1.8);
  for (const char* bad : {"gamma=7", "gamma=0.1", "gamma=", "gamma=2x", "rec709", ""})
    test::expect_one_line_error([&] { parse_response(bad, "--response"); }, {"--response: ", "gamma"});
}

}  // namespace
}  // namespace mock3d::capture
