// SVG path data: parsing (SVG 1.1 §8.3 grammar), writing, and flattening into polylines whose
// straight segments stay within a tolerance of the exact curves.
//
// Flattening works in the transformed space (pixels): Béziers are affine-invariant, so the
// transformed curve is the Bézier of the transformed control points, and an elliptical arc maps to
// the ellipse arc P(θ) = C + a cos θ + b sin θ with a, b the transformed semi-axis vectors.
// Both are subdivided until a bound on the curve's distance from each chord is within the
// tolerance. Because every piece of curve is within `tolerance` of its chord and runs from one
// end of the chord to the other, its projection onto the chord covers the whole chord, so every
// point of the chord is within `tolerance` of the curve too (the bound holds both ways).
#include "mock3d/modeling/svg_path.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "mock3d/core/error.h"
#include "svg_number.h"

namespace mock3d::modeling {

namespace detail {

namespace {
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

std::size_t skip_digits(std::string_view s, std::size_t i) {
  while (i < s.size() && is_digit(s[i])) ++i;
  return i;
}

/// The decimal exponent of a valid non-zero number token's leading digit ("0.05" -> -2,
/// "12e3" -> 4): positive for an overflow, negative for an underflow (they are ~600 decades apart).
long decimal_magnitude(std::string_view token) {
  const std::size_t start = token[0] == '-' ? 1 : 0;
  std::size_t e = token.find_first_of("eE");
  if (e == std::string_view::npos) e = token.size();
  long exponent = 0;
  if (e < token.size()) {
    const char* b = token.data() + e + 1;
    const bool negative = *b == '-';
    if (*b == '+' || *b == '-') ++b;
    const auto [ptr, ec] = std::from_chars(b, token.data() + token.size(), exponent);
    if (ec == std::errc::result_out_of_range) exponent = 1L << 40;
    if (negative) exponent = -exponent;
  }
  const std::string_view mantissa = token.substr(start, e - start);
  const std::size_t first_nonzero = mantissa.find_first_not_of("0.");
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  if (first_nonzero == std::string_view::npos) return 0;
  return exponent + (first_nonzero < point ? long(point - first_nonzero) - 1 : -long(first_nonzero - point));
}
}  // namespace

NumberScan scan_number(std::string_view s, std::size_t& pos, double& value, std::size_t* end) {
  std::size_t i = pos;
  if (i >= s.size() || !starts_number(s[i])) return NumberScan::NotANumber;
  const bool plus = s[i] == '+';
  if (s[i] == '+' || s[i] == '-') ++i;
  const std::size_t int_begin = i;
  i = skip_digits(s, i);
  bool digits = i > int_begin;
  if (i < s.size() && s[i] == '.') {
    const std::size_t frac_begin = i + 1;
    const std::size_t frac_end = skip_digits(s, frac_begin);
    if (frac_end > frac_begin || digits) {
      digits = true;
      i = frac_end;
    }
  }
  if (!digits) {
    if (end) *end = i < s.size() && s[i] == '.' ? i + 1 : i;
    return NumberScan::Malformed;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && is_digit(s[j])) i = skip_digits(s, j);
  }
  // from_chars takes no leading '+'; the token is validated above, so it never sees "inf"/"nan".
  const char* first = s.data() + pos + (plus ? 1 : 0);
  const char* last = s.data() + i;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range) {
    if (decimal_magnitude(std::string_view(first, std::size_t(last - first))) > 0) {
      if (end) *end = i;
      return NumberScan::OutOfRange;
    }
    v = s[pos] == '-' ? -0.0 : 0.0;  // underflow reads as zero
  } else if (ec != std::errc() || ptr != last) {
    if (end) *end = i;
    return NumberScan::Malformed;
  }
  value = v;
  pos = i;
  return NumberScan::Ok;
}

std::string describe_char(char c) {
  if (c > ' ' && c < 127) return std::string("'") + c + "'";
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "byte 0x%02X", unsigned(static_cast<unsigned char>(c)));
  return buffer;
}

std::string format_number(double v) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc() ? std::string(buffer, ptr) : std::string("0");
}

}  // namespace detail

namespace {

using detail::is_svg_space;
using detail::NumberScan;
using detail::starts_number;
using glm::dvec2;

constexpr double kPi = 3.14159265358979323846;
/// Points closer than this (in the transformed units, pixels) are one point: shorter segments
/// are dropped and a closed polyline whose last point is this near its first does not repeat it.
constexpr double kSamePoint = 1e-9;
/// Subdivision depth limit per curve (per quarter turn for arcs): at most 2^24 segments, reached
/// only when the tolerance is absurdly small next to the curve.
constexpr int kMaxDepth = 24;
/// The most segments one path flattens into. A curve inside any canvas mock3d draws (16384 pixels)
/// needs a few thousand at the finest tolerance; a path past this is far larger than any canvas
/// (coordinates of 1e13 from a broken file), and is refused rather than flattened for minutes.
constexpr std::size_t kMaxPathSegments = std::size_t(1) << 18;

bool is_command(char c) {
  return c != '\0' && std::string_view("MmLlHhVvCcSsQqTtAaZz").find(c) != std::string_view::npos;
}

bool is_letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
char to_upper(char c) {
  return c >= 'a' && c <= 'z' ? char(c - 'a' + 'A') : c;
}
bool is_finite(dvec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// ---------------------------------------------------------------------------------------------
// Parsing

/// A recursive-descent reader of one path data string; positions in errors count from 1.
class PathParser {
 public:
  PathParser(const std::string& data, const std::string& where) : s_(data), where_(where) {}

  Path parse() {
    skip_space();
    if (at_end()) return {};
    if (s_[pos_] != 'M' && s_[pos_] != 'm') {
      const char c = s_[pos_];
      error(pos_, is_letter(c) && !is_command(c)
                      ? unknown_command(c)
                      : "path data must start with M or m, found " + detail::describe_char(c));
    }
    char command = 0;
    while (true) {
      skip_space();
      if (at_end()) break;
      const char c = s_[pos_];
      if (is_letter(c)) {
        if (!is_command(c)) error(pos_, unknown_command(c));
        command = c;
        ++pos_;
      } else if (!(starts_number(c) && command != 'Z' && command != 'z')) {
        error(pos_, "expected a number or a command letter, found " + detail::describe_char(c));
      }  // else: the previous command repeats with a new set of arguments
      argument_set(command);
      if (command == 'M') command = 'L';  // extra pairs after a moveto are linetos
      if (command == 'm') command = 'l';
      skip_comma_space();
    }
    return std::move(path_);
  }

 private:
  const std::string& s_;
  const std::string& where_;
  std::size_t pos_ = 0;
  Path path_;
  bool open_ = false;  ///< whether path_.subpaths.back() still takes segments
  dvec2 current_{0.0}, start_{0.0};
  dvec2 last_c2_{0.0}, last_q_{0.0};  ///< last cubic's second / last quadratic's control point
  char previous_ = 0;                 ///< upper-case letter of the previous command

  bool at_end() const { return pos_ >= s_.size(); }
  void skip_space() {
    while (!at_end() && is_svg_space(s_[pos_])) ++pos_;
  }
  void skip_comma_space() {
    skip_space();
    if (!at_end() && s_[pos_] == ',') ++pos_;
    skip_space();
  }
  static std::string unknown_command(char c) { return "unknown command " + detail::describe_char(c); }
  [[noreturn]] void error(std::size_t at, const std::string& what) const {
    fail(where_, what + " at character " + std::to_string(at + 1));
  }

  double number() {
    skip_space();
    double value = 0.0;
    std::size_t end = pos_;
    switch (detail::scan_number(s_, pos_, value, &end)) {
      case NumberScan::Ok:
        return value;
      case NumberScan::NotANumber:
        error(pos_, at_end() ? std::string("expected a number, found the end of the data")
                             : "expected a number, found " + detail::describe_char(s_[pos_]));
      case NumberScan::Malformed:
        error(pos_, "malformed number \"" + s_.substr(pos_, end - pos_) + "\"");
      case NumberScan::OutOfRange:
        error(pos_, "number " + s_.substr(pos_, end - pos_) + " is out of range (not finite)");
    }
    return value;
  }

  /// The next number after an optional comma.
  double next_number() {
    skip_comma_space();
    return number();
  }

  /// A coordinate pair, relative to `base`; the sum must stay finite.
  dvec2 point(dvec2 base, bool first) {
    skip_space();
    const std::size_t at = pos_;
    const double x = first ? number() : next_number();
    const double y = next_number();
    const dvec2 p = base + dvec2(x, y);
    if (!is_finite(p)) error(at, "coordinate out of range (relative coordinates add up to a non-finite value)");
    return p;
  }

  bool flag() {
    skip_comma_space();
    if (at_end()) error(pos_, "expected an arc flag (0 or 1), found the end of the data");
    const char c = s_[pos_];
    if (c != '0' && c != '1') error(pos_, "arc flag must be 0 or 1, found " + detail::describe_char(c));
    ++pos_;
    return c == '1';
  }

  void begin_subpath(dvec2 p) {
    path_.subpaths.push_back(Subpath{p, {}, false});
    open_ = true;
    current_ = start_ = p;
  }

  void add(const PathSegment& segment) {
    if (!open_) begin_subpath(current_);  // drawing after Z: a new subpath at the old start
    path_.subpaths.back().segments.push_back(segment);
    current_ = segment.end;
  }

  void line_to(dvec2 p) {
    PathSegment s;
    s.kind = PathSegment::Kind::Line;
    s.end = p;
    add(s);
  }

  void bezier_to(PathSegment::Kind kind, dvec2 c1, dvec2 c2, dvec2 end) {
    PathSegment s;
    s.kind = kind;
    s.c1 = c1;
    s.c2 = c2;
    s.end = end;
    add(s);
  }

  /// The control point S / T reflect: the previous command's when it was of the same family.
  dvec2 reflected(bool cubic) const {
    const bool same_family = cubic ? previous_ == 'C' || previous_ == 'S' : previous_ == 'Q' || previous_ == 'T';
    const dvec2 c = same_family ? 2.0 * current_ - (cubic ? last_c2_ : last_q_) : current_;
    if (!is_finite(c)) error(pos_, "the reflected control point is out of range (not finite)");
    return c;
  }

  void argument_set(char command) {
    const bool relative = command >= 'a';
    const char up = to_upper(command);
    const dvec2 base = relative ? current_ : dvec2(0.0);
    switch (up) {
      case 'M':
        begin_subpath(point(base, true));
        break;
      case 'L':
        line_to(point(base, true));
        break;
      case 'H': {
        const std::size_t at = (skip_space(), pos_);
        const double x = number() + base.x;
        if (!std::isfinite(x)) error(at, "coordinate out of range (relative coordinates add up to a non-finite value)");
        line_to({x, current_.y});
        break;
      }
      case 'V': {
        const std::size_t at = (skip_space(), pos_);
        const double y = number() + base.y;
        if (!std::isfinite(y)) error(at, "coordinate out of range (relative coordinates add up to a non-finite value)");
        line_to({current_.x, y});
        break;
      }
      case 'C': {
        const dvec2 c1 = point(base, true), c2 = point(base, false), end = point(base, false);
        bezier_to(PathSegment::Kind::Cubic, c1, c2, end);
        last_c2_ = c2;
        break;
      }
      case 'S': {
        const dvec2 c1 = reflected(true), c2 = point(base, true), end = point(base, false);
        bezier_to(PathSegment::Kind::Cubic, c1, c2, end);
        last_c2_ = c2;
        break;
      }
      case 'Q': {
        const dvec2 q = point(base, true), end = point(base, false);
        bezier_to(PathSegment::Kind::Quadratic, q, dvec2(0.0), end);
        last_q_ = q;
        break;
      }
      case 'T': {
        const dvec2 q = reflected(false), end = point(base, true);
        bezier_to(PathSegment::Kind::Quadratic, q, dvec2(0.0), end);
        last_q_ = q;
        break;
      }
      case 'A': {
        PathSegment s;
        s.kind = PathSegment::Kind::Arc;
        s.rx = number();
        s.ry = next_number();
        s.rotation_degrees = next_number();
        s.large_arc = flag();
        s.sweep = flag();
        s.end = point(base, false);
        add(s);
        break;
      }
      case 'Z':
        if (open_) path_.subpaths.back().closed = true;
        open_ = false;
        current_ = start_;
        break;
      default:
        break;
    }
    previous_ = up;
  }
};

// ---------------------------------------------------------------------------------------------
// Flattening

/// `v` normalised, or the chord's direction where |v| <= tiny (a vanishing derivative).
dvec2 unit_or_chord(dvec2 v, dvec2 chord, double tiny) {
  const double n = glm::length(v);
  if (n > tiny && std::isfinite(n)) return v / n;
  const double c = glm::length(chord);
  return c > 0.0 ? chord / c : dvec2(0.0);
}

double distance_to_segment(dvec2 p, dvec2 a, dvec2 b) {
  const dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

/// Collects the straight segments of one subpath, dropping the ones shorter than kSamePoint.
class PolylineBuilder {
 public:
  /// `budget`: segments the whole path may still take (kMaxPathSegments), shared by its subpaths.
  PolylineBuilder(dvec2 start, std::size_t& budget, double tolerance) : budget_(budget), tolerance_(tolerance) {
    line_.points.push_back(start);
  }

  dvec2 last() const { return line_.points.back(); }

  /// A segment from last() to `p`; d0, d1 are the exact curve's derivatives at its two ends (any
  /// length, direction of travel); one no longer than `tiny` is replaced by the chord direction.
  void segment_to(dvec2 p, dvec2 d0, dvec2 d1, double tiny) {
    const dvec2 chord = p - last();
    if (!(glm::length(chord) > kSamePoint)) return;
    if (budget_ == 0)
      fail("path", "more than " + std::to_string(kMaxPathSegments) + " segments at a tolerance of " + detail::format_number(tolerance_) +
                       " pixels: a curve far larger than any canvas (scale the drawing down)");
    budget_ -= 1;
    line_.points.push_back(p);
    line_.tangents.push_back({unit_or_chord(d0, chord, tiny), unit_or_chord(d1, chord, tiny)});
  }

  /// A straight segment: both tangents are its direction.
  void line_to(dvec2 p) {
    const dvec2 chord = p - last();
    segment_to(p, chord, chord, 0.0);
  }

  /// The polyline, or false when nothing was drawn. Closing adds the segment back to the start
  /// unless the last point already is the start.
  bool finish(bool closed, Polyline& out) {
    if (line_.tangents.empty()) return false;
    if (closed) {
      const dvec2 first = line_.points.front();
      if (glm::length(last() - first) <= kSamePoint) {
        line_.points.pop_back();  // the last segment ends at points[0]
      } else {
        const dvec2 chord = first - last();
        const dvec2 t = chord / glm::length(chord);
        line_.tangents.push_back({t, t});
      }
      line_.closed = true;
    }
    out = std::move(line_);
    return true;
  }

 private:
  Polyline line_;
  std::size_t& budget_;
  double tolerance_;
};

// Cubic Bézier (quadratics are degree-elevated to cubics: the same curve and parameterisation).
struct Cubic {
  std::array<dvec2, 4> p;
  dvec2 derivative(double t) const {
    const double s = 1.0 - t;
    return 3.0 * (s * s * (p[1] - p[0]) + 2.0 * s * t * (p[2] - p[1]) + t * t * (p[3] - p[2]));
  }
};

/// de Casteljau split at 1/2: the two halves' control points.
void split_half(const std::array<dvec2, 4>& q, std::array<dvec2, 4>& left, std::array<dvec2, 4>& right) {
  const dvec2 a = 0.5 * (q[0] + q[1]), b = 0.5 * (q[1] + q[2]), c = 0.5 * (q[2] + q[3]);
  const dvec2 ab = 0.5 * (a + b), bc = 0.5 * (b + c), mid = 0.5 * (ab + bc);
  left = {q[0], a, ab, mid};
  right = {mid, bc, c, q[3]};
}

class CubicFlattener {
 public:
  CubicFlattener(const Cubic& curve, double tolerance, PolylineBuilder& out)
      : curve_(curve), tolerance_(tolerance), out_(out) {
    const double polygon = glm::length(curve.p[1] - curve.p[0]) + glm::length(curve.p[2] - curve.p[1]) +
                           glm::length(curve.p[3] - curve.p[2]);
    tiny_ = 1e-9 * polygon;
  }

  void run() { subdivide(curve_.p, 0.0, 1.0, 0); }

 private:
  const Cubic& curve_;
  double tolerance_, tiny_ = 0.0;
  PolylineBuilder& out_;

  /// The piece lies in its control polygon's convex hull, hence within the control points'
  /// largest distance from the chord.
  bool flat(const std::array<dvec2, 4>& q) const {
    return distance_to_segment(q[1], q[0], q[3]) <= tolerance_ && distance_to_segment(q[2], q[0], q[3]) <= tolerance_;
  }

  void subdivide(const std::array<dvec2, 4>& q, double t0, double t1, int depth) {
    if (depth >= kMaxDepth || flat(q)) {
      out_.segment_to(q[3], curve_.derivative(t0), curve_.derivative(t1), tiny_);
      return;
    }
    std::array<dvec2, 4> left, right;
    split_half(q, left, right);
    const double tm = 0.5 * (t0 + t1);
    subdivide(left, t0, tm, depth + 1);
    subdivide(right, tm, t1, depth + 1);
  }
};

void flatten_cubic(const Cubic& curve, double tolerance, PolylineBuilder& out) {
  const bool finite = std::all_of(curve.p.begin(), curve.p.end(), [](dvec2 p) { return is_finite(p); });
  if (finite) CubicFlattener(curve, tolerance, out).run();
  if (!finite) out.line_to(curve.p[3]);  // overflowed by the transform: no curve to follow
}

/// An arc in centre form (SVG 1.1 F.6.5), user units: P(θ) = centre + R(φ) (rx cos θ, ry sin θ)
/// for θ from theta1 to theta1 + dtheta.
struct ArcCentre {
  dvec2 centre{0.0};
  double rx = 0, ry = 0, phi = 0, theta1 = 0, dtheta = 0;
};

enum class ArcShape { Nothing, Line, Ellipse };

/// Converts an arc from `from` to its centre form, applying F.6.2 (absolute radii; zero radius
/// is a line; same end points draw nothing) and F.6.6 (radii scaled up until the arc fits).
ArcShape arc_centre(dvec2 from, const PathSegment& s, ArcCentre& out) {
  const dvec2 to = s.end;
  if (from == to) return ArcShape::Nothing;
  double rx = std::fabs(s.rx), ry = std::fabs(s.ry);
  if (rx == 0.0 || ry == 0.0) return ArcShape::Line;
  const double phi = std::fmod(s.rotation_degrees, 360.0) * kPi / 180.0;
  const double cp = std::cos(phi), sp = std::sin(phi);
  const dvec2 h = 0.5 * (from - to);
  const dvec2 p{cp * h.x + sp * h.y, -sp * h.x + cp * h.y};  // (x1', y1')
  // In units of the radii, (X, Y) = (x1'/rx, y1'/ry); F.6.5.2's radicand is then 1/λ - 1 with
  // λ = X² + Y² (no products of squared radii to overflow). λ > 1: the radii are scaled by √λ.
  double lambda = (p.x / rx) * (p.x / rx) + (p.y / ry) * (p.y / ry);
  if (lambda > 1.0) {
    rx *= std::sqrt(lambda);
    ry *= std::sqrt(lambda);
    lambda = 1.0;
  }
  double k = std::sqrt(std::max(0.0, 1.0 / lambda - 1.0));
  if (s.large_arc == s.sweep) k = -k;
  const dvec2 cp_{k * rx * (p.y / ry), -k * ry * (p.x / rx)};  // (cx', cy')
  out.centre = dvec2{cp * cp_.x - sp * cp_.y, sp * cp_.x + cp * cp_.y} + 0.5 * (from + to);
  out.rx = rx;
  out.ry = ry;
  out.phi = phi;
  const dvec2 u{(p.x - cp_.x) / rx, (p.y - cp_.y) / ry};
  const dvec2 v{(-p.x - cp_.x) / rx, (-p.y - cp_.y) / ry};
  out.theta1 = std::atan2(u.y, u.x);
  double dtheta = std::atan2(v.y, v.x) - out.theta1;
  if (s.sweep && dtheta < 0.0) dtheta += 2.0 * kPi;
  if (!s.sweep && dtheta > 0.0) dtheta -= 2.0 * kPi;
  out.dtheta = dtheta;
  return ArcShape::Ellipse;
}

/// The transformed ellipse P(θ) = centre + a cos θ + b sin θ, travelled with sign `direction`.
class ArcFlattener {
 public:
  ArcFlattener(const ArcCentre& arc, const Affine2& transform, double tolerance, PolylineBuilder& out)
      : arc_(arc), tolerance_(tolerance), out_(out) {
    const double cp = std::cos(arc.phi), sp = std::sin(arc.phi);
    centre_ = transform.apply(arc.centre);
    a_ = transform.apply_vector(dvec2{cp, sp} * arc.rx);
    b_ = transform.apply_vector(dvec2{-sp, cp} * arc.ry);
    direction_ = arc.dtheta < 0.0 ? -1.0 : 1.0;
    tiny_ = 1e-9 * (glm::length(a_) + glm::length(b_));
  }

  /// Flattens to `end` (the exact transformed end point, used instead of P(θ1 + Δθ)).
  void run(dvec2 end) {
    if (!is_finite(centre_) || !is_finite(a_) || !is_finite(b_)) {
      out_.line_to(end);  // overflowed by the transform: no ellipse to follow
      return;
    }
    const int pieces = std::max(1, int(std::ceil(std::fabs(arc_.dtheta) / (0.5 * kPi) - 1e-12)));
    const double step = arc_.dtheta / pieces;
    for (int i = 0; i < pieces; ++i) {
      const double t0 = arc_.theta1 + i * step, t1 = arc_.theta1 + (i + 1) * step;
      subdivide(t0, t1, i + 1 == pieces ? end : at(t1), 0);
    }
  }

 private:
  const ArcCentre& arc_;
  double tolerance_;
  PolylineBuilder& out_;
  dvec2 centre_{0.0}, a_{0.0}, b_{0.0};
  double direction_ = 1.0, tiny_ = 0.0;

  dvec2 at(double theta) const { return centre_ + a_ * std::cos(theta) + b_ * std::sin(theta); }
  dvec2 derivative(double theta) const { return direction_ * (-a_ * std::sin(theta) + b_ * std::cos(theta)); }

  /// A unit-circle arc of half-angle h lies between its chord and the chord moved by
  /// (1 - cos h) along the bisector u; mapped, that offset is (1 - cos h) |a cos θm + b sin θm|.
  bool flat(double t0, double t1) const {
    const double half = 0.5 * std::fabs(t1 - t0), mid = 0.5 * (t0 + t1);
    const double sagitta = 2.0 * std::sin(0.5 * half) * std::sin(0.5 * half);
    return sagitta * glm::length(a_ * std::cos(mid) + b_ * std::sin(mid)) <= tolerance_;
  }

  void subdivide(double t0, double t1, dvec2 end, int depth) {
    if (depth >= kMaxDepth || flat(t0, t1)) {
      out_.segment_to(end, derivative(t0), derivative(t1), tiny_);
      return;
    }
    const double tm = 0.5 * (t0 + t1);
    subdivide(t0, tm, at(tm), depth + 1);
    subdivide(tm, t1, end, depth + 1);
  }
};

void flatten_segment(dvec2 from, const PathSegment& s, const Affine2& transform, double tolerance,
                     PolylineBuilder& out) {
  const dvec2 end = transform.apply(s.end);
  switch (s.kind) {
    case PathSegment::Kind::Line:
      out.line_to(end);
      break;
    case PathSegment::Kind::Quadratic: {
      const dvec2 p0 = transform.apply(from), q = transform.apply(s.c1);
      flatten_cubic(Cubic{{p0, p0 + (2.0 / 3.0) * (q - p0), end + (2.0 / 3.0) * (q - end), end}}, tolerance, out);
      break;
    }
    case PathSegment::Kind::Cubic:
      flatten_cubic(Cubic{{transform.apply(from), transform.apply(s.c1), transform.apply(s.c2), end}}, tolerance, out);
      break;
    case PathSegment::Kind::Arc: {
      ArcCentre arc;
      const ArcShape shape = arc_centre(from, s, arc);
      if (shape == ArcShape::Line) out.line_to(end);
      if (shape == ArcShape::Ellipse) ArcFlattener(arc, transform, tolerance, out).run(end);
      break;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Writing

void append_point(std::string& out, dvec2 p) {
  out += detail::format_number(p.x);
  out += ' ';
  out += detail::format_number(p.y);
}

void append_segment(std::string& out, const PathSegment& s) {
  switch (s.kind) {
    case PathSegment::Kind::Line:
      out += " L";
      break;
    case PathSegment::Kind::Quadratic:
      out += " Q";
      append_point(out, s.c1);
      out += ' ';
      break;
    case PathSegment::Kind::Cubic:
      out += " C";
      append_point(out, s.c1);
      out += ' ';
      append_point(out, s.c2);
      out += ' ';
      break;
    case PathSegment::Kind::Arc:
      out += " A";
      append_point(out, {s.rx, s.ry});
      out += ' ' + detail::format_number(s.rotation_degrees) + (s.large_arc ? " 1" : " 0") + (s.sweep ? " 1 " : " 0 ");
      break;
  }
  append_point(out, s.end);
}

}  // namespace

Path parse_svg_path(const std::string& data, const std::string& where) {
  return PathParser(data, where).parse();
}

std::string to_svg_path_data(const Path& path) {
  std::string out;
  for (const Subpath& sub : path.subpaths) {
    if (!out.empty()) out += ' ';
    out += 'M';
    append_point(out, sub.start);
    for (const PathSegment& s : sub.segments) append_segment(out, s);
    if (sub.closed) out += " Z";
  }
  return out;
}

std::vector<Polyline> flatten_path(const Path& path, double tolerance, const Affine2& transform) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    fail("flatten_path", "tolerance must be a positive number of pixels, not " + detail::format_number(tolerance));
  std::vector<Polyline> result;
  std::size_t budget = kMaxPathSegments;
  for (const Subpath& sub : path.subpaths) {
    PolylineBuilder builder(transform.apply(sub.start), budget, tolerance);
    dvec2 from = sub.start;
    for (const PathSegment& s : sub.segments) {
      flatten_segment(from, s, transform, tolerance, builder);
      from = s.end;
    }
    Polyline line;
    if (builder.finish(sub.closed, line)) result.push_back(std::move(line));
  }
  return result;
}

double polyline_length(const std::vector<Polyline>& polylines) {
  double total = 0.0;
  for (const Polyline& line : polylines) {
    const std::size_t n = line.points.size();
    for (std::size_t i = 0; i < line.segments(); ++i) total += glm::length(line.points[(i + 1) % n] - line.points[i]);
  }
  return total;
}

}  // namespace mock3d::modeling
