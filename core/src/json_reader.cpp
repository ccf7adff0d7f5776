#include "mock3d/core/json_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mock3d/core/error.h"

namespace mock3d::detail {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

namespace {
std::string type_name(const json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}
std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

void require_object(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_object()) fail(file, (path.empty() ? std::string("the document") : path) + ": must be an object, not " + type_name(j));
}

ObjectReader::ObjectReader(const json& object, std::string file, std::string path)
    : object_(object), file_(std::move(file)), path_(std::move(path)) {
  require_object(object_, file_, path_);
}

std::string ObjectReader::where(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ObjectReader::error(const std::string& key, const std::string& what) const { fail(file_, where(key) + ": " + what); }

bool ObjectReader::has(const std::string& key) {
  known_.insert(key);
  return object_.contains(key);
}

void ObjectReader::require(const std::string& key, const std::string& what) {
  if (has(key)) return;
  for (auto it = object_.begin(); it != object_.end(); ++it)
    if (edit_distance(it.key(), key) < 3) error(it.key(), "unknown key (did you mean \"" + key + "\"?)");
  error(key, what);
}

const json* ObjectReader::raw(const std::string& key) {
  known_.insert(key);
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

double ObjectReader::number(const std::string& key, double fallback, double lo, double hi) {
  const json* j = raw(key);
  if (!j) return fallback;
  if (!j->is_number()) error(key, "must be a number, not " + type_name(*j));
  const double x = j->get<double>();
  if (!std::isfinite(x) || x < lo || x > hi) error(key, fmt(x) + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
  return x;
}

int ObjectReader::integer(const std::string& key, int fallback, int lo, int hi) {
  const json* j = raw(key);
  if (!j) return fallback;
  if (j->is_number_unsigned() && j->get<unsigned long long>() > (unsigned long long)(std::max(hi, 0)))
    error(key, std::to_string(j->get<unsigned long long>()) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  if (j->is_number_float()) {  // an integer too large for 64 bits arrives as a float: name its value
    const double x = j->get<double>();
    if (std::isfinite(x) && x == std::floor(x) && (x < lo || x > hi))
      error(key, fmt(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  if (!j->is_number_integer()) error(key, "must be an integer, not " + (j->is_number() ? std::string("a fraction") : type_name(*j)));
  const long long x = j->get<long long>();
  if (x < lo || x > hi) error(key, std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(x);
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const json* j = raw(key);
  if (!j) return fallback;
  if (!j->is_boolean()) error(key, "must be true or false, not " + type_name(*j));
  return j->get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  const json* j = raw(key);
  if (!j) return fallback;
  if (!j->is_string()) error(key, "must be a string, not " + type_name(*j));
  return j->get<std::string>();
}

std::string ObjectReader::choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices) {
  const std::string s = string(key, fallback);
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  error(key, "\"" + s + "\" is not one of " + list);
}

void ObjectReader::numbers(const std::string& key, double* out, int n, double lo, double hi) {
  const json* j = raw(key);
  if (!j) return;
  if (!j->is_array() || int(j->size()) != n) error(key, "must be an array of " + std::to_string(n) + " numbers");
  for (int i = 0; i < n; ++i) {
    const json& e = (*j)[std::size_t(i)];
    if (!e.is_number()) error(key, "element " + std::to_string(i) + " must be a number, not " + type_name(e));
    const double x = e.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      error(key, "element " + std::to_string(i) + " = " + fmt(x) + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
    out[i] = x;
  }
}

void ObjectReader::finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (known_.count(it.key())) continue;
    std::string best;
    std::size_t best_d = 3;  // suggest only close matches
    for (const auto& k : known_) {
      const std::size_t d = edit_distance(it.key(), k);
      if (d < best_d) { best_d = d; best = k; }
    }
    fail(file_, where(it.key()) + ": unknown key" + (best.empty() ? std::string() : " (did you mean \"" + best + "\"?)"));
  }
}

glm::dvec4 parse_hex_colour(const std::string& s, const ObjectReader& r, const std::string& key) {
  auto bad = [&]() { r.error(key, "\"" + s + "\" is not a colour like \"#rrggbb\" or \"#rrggbbaa\""); };
  auto hex = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    bad();
    return 0;
  };
  if ((s.size() != 7 && s.size() != 9) || s[0] != '#') bad();
  glm::dvec4 c(0, 0, 0, 1);
  for (int i = 0; i < int(s.size() - 1) / 2; ++i) c[i] = (hex(s[std::size_t(1 + 2 * i)]) * 16 + hex(s[std::size_t(2 + 2 * i)])) / 255.0;
  return c;
}

glm::dvec4 ObjectReader::colour(const std::string& key, const glm::dvec4& fallback) {
  const json* j = raw(key);
  if (!j) return fallback;
  if (j->is_string()) return parse_hex_colour(j->get<std::string>(), *this, key);
  if (j->is_array() && (j->size() == 3 || j->size() == 4)) {
    glm::dvec4 c(0, 0, 0, 1);
    for (std::size_t i = 0; i < j->size(); ++i) {
      if (!(*j)[i].is_number()) error(key, "colour components must be numbers");
      const double x = (*j)[i].get<double>();
      if (!(x >= 0.0 && x <= 1.0)) error(key, "colour component " + std::to_string(i) + " must be in [0, 1]");
      c[int(i)] = x;
    }
    return c;
  }
  error(key, "must be a \"#rrggbb\" or \"#rrggbbaa\" colour or an array of 3 or 4 numbers in [0, 1]");
}

namespace {

// A SAX pass that only looks for a key given twice in one object, tracking the path for the message.
class DuplicateKeys : public nlohmann::json_sax<json> {
 public:
  std::string duplicate;  ///< the path of the first duplicate, "" if none

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    open(true);
    return true;
  }
  bool key(string_t& k) override {
    Level& l = stack_.back();
    if (!l.keys.insert(k).second) {
      duplicate = path() + (path().empty() ? "" : ".") + k;
      return false;
    }
    l.name = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override {
    open(false);
    return true;
  }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Level {
    bool object = true;
    std::set<std::string> keys;
    std::string name;  ///< the current key (an object)
    std::size_t index = 0;  ///< the current element (an array)
  };
  std::vector<Level> stack_;

  std::string path() const {  // the path of the value being read now, without the innermost key
    std::string p;
    for (std::size_t i = 0; i + 1 < stack_.size(); ++i) {
      const Level& l = stack_[i];
      if (l.object) p += (p.empty() ? "" : ".") + l.name;
      else p += "[" + std::to_string(l.index) + "]";
    }
    return p;
  }
  void open(bool object) {
    Level l;
    l.object = object;
    stack_.push_back(std::move(l));
  }
  bool close() {
    stack_.pop_back();
    return value();
  }
  bool value() {  // a value ended: the enclosing array moves to its next element
    if (!stack_.empty() && !stack_.back().object) stack_.back().index += 1;
    return true;
  }
};

}  // namespace

json parse_document(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto pos = what.find("parse error");
    fail(source, "not valid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {  // out_of_range 406: a number beyond a double's range (1e999)
    std::string what = e.what();
    const auto close = what.find("] ");
    fail(source, "not valid JSON: " + (close == std::string::npos ? what : what.substr(close + 2)) +
                     (e.id == 406 ? " (numbers must be finite)" : ""));
  }
  DuplicateKeys d;
  json::sax_parse(text, &d);
  if (!d.duplicate.empty()) fail(source, d.duplicate + ": duplicate key");
  return doc;
}

}  // namespace mock3d::detail
