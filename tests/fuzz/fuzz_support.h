#pragma once
// What the fuzz harnesses share (docs/reliability.md). Every harness feeds one input to one of
// mock3d's readers the way the commands do, and a finding is anything but a clean answer:
//  - a crash or a sanitizer report (AddressSanitizer, UndefinedBehaviorSanitizer, LeakSanitizer),
//  - an exception other than mock3d::Error escaping (the commands would print an unclear line),
//  - a refusal (mock3d::Error) whose message is empty or more than one line,
//  - a property a harness checks (an accepted scene that does not read back, a non-finite light),
//  - under libFuzzer: an input taking over a second, or an allocation over the harness's limit.
// Findings abort(), so libFuzzer keeps the input; the replay driver (replay_main.cpp) stops there too.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"

namespace mock3d::fuzz {

/// Stops the run on a finding, with the reason on stderr.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "mock3d fuzz: finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Runs `body` on one input: mock3d::Error is a reader's documented refusal and passes when its
/// message is one non-empty line; any other exception is a finding.
template <class Body>
void refusals_only(Body&& body) {
  try {
    body();
  } catch (const mock3d::Error& e) {
    const std::string m = e.what();
    if (m.empty()) finding("a refusal with an empty message");
    if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos) finding("a refusal of more than one line: " + m);
  } catch (const std::exception& e) {
    finding(std::string("an exception other than mock3d::Error escaped: ") + e.what());
  }
}

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}
inline std::vector<std::uint8_t> bytes_of(const std::uint8_t* data, std::size_t size) {
  return std::vector<std::uint8_t>(data, data + size);
}

/// For readers that take a path: the input written to a scratch file of this process (named
/// with `ext`, which picks the reader), rewritten for every input.
inline std::string scratch_file(const std::string& ext, const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path shm("/dev/shm");
    return std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path();
  }();
  const std::string path = (dir / ("mock3d-fuzz-" + std::to_string(::getpid()) + ext)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  out.close();
  if (!out) finding("cannot write the scratch file " + path);
  return path;
}

/// Image limits of the harnesses, far below the readers' defaults (the same checks, smaller
/// numbers): 512 per side, 64K pixels, 8 channels, so that a float RGBA image or a layer placed
/// on a canvas is at most 1 MB. With larger limits every input that claims a large canvas costs
/// the harness (and OpenImageIO's conversion buffers) the clearing of megabytes of fresh pages,
/// and the fuzzer most of its speed.
inline ImageLimits fuzz_image_limits() {
  ImageLimits l;
  l.max_side = 512;
  l.max_pixels = 1u << 16;
  l.max_channels = 8;
  return l;
}

/// The image format an input's first bytes say, as an extension (the readers pick by name);
/// inputs no signature matches get one of the formats by their size.
inline std::string image_extension(const std::uint8_t* d, std::size_t n) {
  auto starts = [&](const char* magic, std::size_t len) { return n >= len && std::equal(d, d + len, reinterpret_cast<const std::uint8_t*>(magic)); };
  if (starts("\x89PNG", 4)) return ".png";
  if (starts("\x76\x2f\x31\x01", 4)) return ".exr";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return ".tif";
  if (starts("\xff\xd8\xff", 3)) return ".jpg";
  if (starts("8BPS", 4)) return ".psd";
  static const char* const kAny[] = {".png", ".exr", ".tif", ".jpg", ".psd"};
  return kAny[n % 5];
}

}  // namespace mock3d::fuzz
