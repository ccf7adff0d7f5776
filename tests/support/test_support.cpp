#include "support/test_support.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace mock3d::test {

std::string temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.') c = '_';
  const fs::path dir = fs::path(MOCK3D_BINARY_DIR) / "test-tmp" / (name + "-" + std::to_string(::getpid()));
  static std::string current;  // emptied on the first call of each test only, so files survive later calls
  if (current != dir.string()) {
    fs::remove_all(dir);
    current = dir.string();
  }
  fs::create_directories(dir);
  return dir.string();
}

CommandResult run_cli(const std::string& args) { return run_shell(std::string("'") + MOCK3D_CLI + "' " + args); }

CommandResult run_shell(const std::string& command) {
  const std::string dir = temp_dir() + "-cli";
  fs::create_directories(dir);
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  const std::string cmd = command + " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double max_abs_diff(const Image& a, const Image& b, std::string* where) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    if (where) *where = "size mismatch";
    return INFINITY;
  }
  double worst = 0;
  std::size_t wi = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = std::fabs(double(a.pixels[i]) - double(b.pixels[i]));
    if (!(d <= worst)) {  // NaN counts as worst
      worst = d;
      wi = i;
    }
  }
  if (where) {
    const std::size_t p = wi / std::size_t(a.channels);
    *where = "pixel (" + std::to_string(p % std::size_t(a.width)) + ", " + std::to_string(p / std::size_t(a.width)) +
             ") channel " + std::to_string(wi % std::size_t(a.channels)) + ": " + std::to_string(a.pixels[wi]) + " vs " +
             std::to_string(b.pixels[wi]);
  }
  return worst;
}

double mean_abs_diff(const Image& a, const Image& b) {
  if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return INFINITY;
  double s = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) s += std::fabs(double(a.pixels[i]) - double(b.pixels[i]));
  return s / double(a.pixels.size());
}

double percentile_abs_diff(const Image& a, const Image& b, double q) {
  if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return INFINITY;
  std::vector<double> d;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) d.push_back(std::fabs(double(a.pixels[i]) - double(b.pixels[i])));
  std::sort(d.begin(), d.end());
  return d[std::size_t(double(d.size() - 1) * q)];
}

Image downsample(const Image& im, int f) {
  Image out(im.width / f, im.height / f, im.channels, 0.0f, im.encoding);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      for (int c = 0; c < im.channels; ++c) {
        double s = 0;
        for (int j = 0; j < f; ++j)
          for (int i = 0; i < f; ++i) s += double(im.at(u * f + i, v * f + j, c));
        out.at(u, v, c) = float(s / (f * f));
      }
  return out;
}

double kendall_tau(const std::vector<double>& x, const std::vector<double>& y) {
  long long concordant = 0, discordant = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx == 0 && dy == 0) continue;
      if (dx == 0) { ++tx; continue; }
      if (dy == 0) { ++ty; continue; }
      if ((dx > 0) == (dy > 0)) ++concordant;
      else ++discordant;
    }
  const double n0 = double(concordant + discordant);
  const double denom = std::sqrt((n0 + double(tx)) * (n0 + double(ty)));
  return denom > 0 ? double(concordant - discordant) / denom : 0.0;
}

ScopedEnv::ScopedEnv(const char* name, const char* value) : name_(name) {
  if (const char* v = std::getenv(name)) had_ = true, old_ = v;
  if (value) setenv(name, value, 1);
  else unsetenv(name);
}

ScopedEnv::~ScopedEnv() {
  if (had_) setenv(name_.c_str(), old_.c_str(), 1);
  else unsetenv(name_.c_str());
}

}  // namespace mock3d::test
