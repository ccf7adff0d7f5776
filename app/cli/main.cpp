// mock3d — relight mock-3D shape maps with qualitative global illumination.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "commands.h"
#include "mock3d/core/error.h"
#include "mock3d/core/memory.h"

int main(int argc, char** argv) {
  CLI::App app{"mock3d: author shape maps and relight them with qualitative global illumination"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mock3d 0.1.0");
  mock3d::app::register_render(app);
  mock3d::app::register_demo(app);
  mock3d::app::register_make_examples(app);
  mock3d::app::register_bake(app);
  mock3d::app::register_make_mesh(app);
  mock3d::app::register_diagnose(app);
  mock3d::app::register_sketch(app);
  mock3d::app::register_capture(app);
  mock3d::app::register_layered(app);
  mock3d::app::register_studio(app);
  try {
    // Renders re-allocate images and targets of the same sizes: keep freed memory. And let the
    // first render fault its memory in 2 MiB at a time, not 4 KiB (MOCK3D_HUGE_PAGES=0 leaves
    // the heap as it is): 960 MiB of address space, within half of what the machine has free.
    const bool huge_pages = mock3d::huge_pages_wanted();  // a bad value is refused wherever it would not apply
    if (mock3d::keep_freed_memory() && huge_pages) {
      const unsigned long long free_bytes = mock3d::available_memory_bytes();
      mock3d::back_heap_with_huge_pages(std::size_t(std::min<unsigned long long>(960ull << 20, free_bytes / 2)));
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Usage errors, like every other bad input: one line, status 2.
    std::fprintf(stderr, "mock3d: error: %s (see --help)\n", e.what());
    return 2;
  } catch (const mock3d::app::FramesFailed& e) {
    std::fprintf(stderr, "mock3d: %s\n", e.what());
    return 1;
  } catch (const mock3d::Error& e) {
    std::fprintf(stderr, "mock3d: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mock3d: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
