#pragma once
// Helpers for the benchmarks: medians of repeated timings, markdown tables, and rewriting one
// section of docs/performance.md, so each benchmark owns its section and no other.
#include <functional>
#include <string>
#include <vector>

namespace mock3d::bench {

/// Runs `f` `repeats` times (after one warm-up) and returns the median wall time in ms.
double median_ms(const std::function<void()>& f, int repeats);

/// The median of `v` (copied).
double median(std::vector<double> v);

/// A one-line description of this machine (CPU model, cores, memory) for the tables.
std::string machine_description();

/// Replaces the text between "<!-- BEGIN <section> -->" and "<!-- END <section> -->" of
/// `markdown_path` (appending the markers if missing) with `body`, via a temporary file.
void write_section(const std::string& markdown_path, const std::string& section, const std::string& body);

/// A markdown table from a header row and rows of cells.
std::string markdown_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

/// printf-style formatting into a std::string.
std::string fmt(const char* format, ...);

}  // namespace mock3d::bench
