// Fuzz harness: OpenRaster files (openraster.h over zip_archive.h) as `mock3d import-ora` reads
// them: the archive and stack.xml, every layer's PNG placed on the canvas, the layer names planned
// into a scene (layered_import.h), and a stored scene file parsed.
// Two kinds of input:
//  - a zip (starts with "PK"): read as it is, from memory, which fuzzes the archive's own checks;
//  - anything else: a list of members, each "--member NAME" on a line of its own and then its
//    bytes up to the next "\n--member ", zipped here in that order, every member stored (so the
//    mimetype is stored when it comes first), and read from a file as import-ora reads one. A
//    mutated zip mostly fails its CRCs before stack.xml is read; this way the mutations reach
//    stack.xml, the member names and the layers' PNGs.
// Property: every layer placed on the canvas has the canvas's size.
#include <cstring>
#include <string_view>

#include "fuzz_support.h"
#include "mock3d/core/layered_import.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/core/zip_archive.h"

namespace {

constexpr std::string_view kMember = "--member ";

// The zip of a member list (above), written to this process's scratch file; its path.
std::string zip_of_members(std::string_view in) {
  mock3d::ZipWriter zip;
  std::size_t at = in.rfind(kMember, 0) == 0 ? 0 : in.find("\n" + std::string(kMember));
  if (at == std::string_view::npos) mock3d::fail("fuzz input", "neither a zip nor a member list");
  if (at != 0) ++at;
  while (at != std::string_view::npos) {
    const std::size_t name_at = at + kMember.size();
    const std::size_t line_end = in.find('\n', name_at);
    const std::string name(in.substr(name_at, line_end == std::string_view::npos ? std::string_view::npos : line_end - name_at));
    const std::size_t body = line_end == std::string_view::npos ? in.size() : line_end + 1;
    const std::size_t next = in.find("\n" + std::string(kMember), body);
    const std::string_view bytes = in.substr(body, next == std::string_view::npos ? std::string_view::npos : next - body);
    zip.add(name, std::vector<std::uint8_t>(bytes.begin(), bytes.end()), false);
    at = next == std::string_view::npos ? next : next + 1;
  }
  const std::string path = mock3d::fuzz::scratch_file(".ora", nullptr, 0);
  zip.write(path);
  return path;
}

void read_ora(mock3d::OraReader& ora) {
  using namespace mock3d;
  const OraDocument& doc = ora.document();
  if (ora.has_member(kOraSceneMember)) {
    const std::vector<std::uint8_t> text = ora.member(kOraSceneMember, 1u << 20);
    fuzz::refusals_only([&] { parse_scene(std::string(text.begin(), text.end()), "fuzz.ora/scene.json", "."); });
  }
  std::vector<SourceLayerName> names;
  for (const OraLayer& l : doc.layers) {
    names.push_back({l.name, l.group});
    fuzz::refusals_only([&] {
      const Image placed = place_on_canvas(ora.image(l.src), l.x, l.y, doc.width, doc.height);
      if (placed.width != doc.width || placed.height != doc.height) fuzz::finding("a layer placed off the canvas's size");
    });
  }
  const NamingPlan plan = plan_by_names("fuzz.ora", names);
  (void)scene_to_json(scene_from_plan(plan, doc.width, doc.height));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  fuzz::refusals_only([&] {
    if (size >= 2 && std::memcmp(data, "PK", 2) == 0) {
      OraReader ora(fuzz::bytes_of(data, size), "fuzz.ora", fuzz::fuzz_image_limits());
      read_ora(ora);
    } else {
      OraReader ora(zip_of_members(std::string_view(reinterpret_cast<const char*>(data), size)), fuzz::fuzz_image_limits());
      read_ora(ora);
    }
  });
  return 0;
}
