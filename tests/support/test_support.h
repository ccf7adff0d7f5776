#pragma once
// Shared helpers for mock3d's tests: temporary folders, running the CLI, image comparison with
// failure messages that name the pixel, and process memory.
#include <string>

#include <gtest/gtest.h>

#include "mock3d/core/image.h"

namespace mock3d::test {

/// A folder under the build tree, unique to the running test: empty on the test's first call,
/// the same folder (files kept) on later calls, including those run_cli() makes.
std::string temp_dir();

struct CommandResult {
  int status = -1;         ///< exit status
  std::string out, err;    ///< captured stdout and stderr
};
/// Runs the built `mock3d` CLI with `args` (a shell-quoted string).
CommandResult run_cli(const std::string& args);
/// Runs a shell command line as it is, capturing its stdout and stderr like run_cli().
CommandResult run_shell(const std::string& command);

/// Peak resident set size of this process in MiB (getrusage).
double peak_rss_mib();

/// Max |a - b| over all samples; the worst pixel and channel in `where`.
double max_abs_diff(const Image& a, const Image& b, std::string* where = nullptr);
/// The q-quantile (0..1) of |a - b| over all samples.
double percentile_abs_diff(const Image& a, const Image& b, double q);

/// Mean |a - b| over all samples.
double mean_abs_diff(const Image& a, const Image& b);

/// Box-filters `image` down by an integer factor.
Image downsample(const Image& image, int factor);

/// Kendall's tau-b rank correlation of two equally long sequences.
double kendall_tau(const std::vector<double>& x, const std::vector<double>& y);

/// Sets environment variable `name` to `value` for its lifetime (null: unset), then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_, old_;
  bool had_ = false;
};

}  // namespace mock3d::test
