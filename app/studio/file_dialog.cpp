#include "studio/file_dialog.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include <imgui.h>
#include <imgui_stdlib.h>

namespace fs = std::filesystem;

namespace mock3d::studio {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

void FileDialog::open(const std::string& title, Mode mode, const std::vector<std::string>& extensions, const std::string& start) {
  title_ = title;
  mode_ = mode;
  extensions_ = extensions;
  std::error_code ec;
  fs::path p = start.empty() ? fs::current_path(ec) : fs::absolute(start, ec);
  if (!fs::is_directory(p, ec)) {
    name_ = mode == Mode::Save ? p.filename().string() : "";
    p = p.parent_path();
  } else {
    name_.clear();
  }
  if (!fs::is_directory(p, ec)) p = fs::current_path(ec);
  folder_ = p.lexically_normal().string();
  error_.clear();
  open_ = opened_now_ = true;
  cancelled_ = false;
  list_folder();
}

void FileDialog::list_folder() {
  entries_.clear();
  std::error_code ec;
  for (fs::directory_iterator it(folder_, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // hidden files (autosaves among them)
    std::error_code e2;
    const bool folder = it->is_directory(e2);
    if (!folder && !extensions_.empty() &&
        std::find(extensions_.begin(), extensions_.end(), lower(it->path().extension().string())) == extensions_.end())
      continue;
    entries_.push_back({name, folder});
  }
  if (ec) error_ = folder_ + ": " + ec.message();
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return a.folder != b.folder ? a.folder : lower(a.name) < lower(b.name);
  });
}

std::optional<std::string> FileDialog::draw() {
  if (!open_) return std::nullopt;
  if (opened_now_) {
    ImGui::OpenPopup(title_.c_str());
    opened_now_ = false;
  }
  std::optional<std::string> chosen;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowSize(ImVec2(std::min(640.0f, vp->Size.x - 40), std::min(480.0f, vp->Size.y - 40)), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  bool keep = true;
  if (ImGui::BeginPopupModal(title_.c_str(), &keep)) {
    if (ImGui::Button("Up")) {
      folder_ = fs::path(folder_).parent_path().string();
      list_folder();
    }
    ImGui::SameLine();
    ImGui::TextUnformatted(folder_.c_str());
    const float footer = ImGui::GetFrameHeightWithSpacing() * 2 + 8;
    ImGui::BeginChild("entries", ImVec2(0, -footer), true);
    std::string enter;
    for (const Entry& e : entries_) {
      const std::string label = e.folder ? e.name + "/" : e.name;
      if (ImGui::Selectable(label.c_str(), !e.folder && e.name == name_, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (e.folder) {
          if (ImGui::IsMouseDoubleClicked(0)) enter = e.name;
        } else {
          name_ = e.name;
          if (ImGui::IsMouseDoubleClicked(0)) chosen = (fs::path(folder_) / e.name).string();
        }
      }
    }
    ImGui::EndChild();
    if (!enter.empty()) {
      folder_ = (fs::path(folder_) / enter).lexically_normal().string();
      list_folder();
    }
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    ImGui::SetNextItemWidth(-120);
    const bool entered = ImGui::InputText("##path", &name_, ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    ImGui::SameLine();
    const bool ok = ImGui::Button(mode_ == Mode::Save ? "Save" : "Open", ImVec2(50, 0));
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(60, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) keep = false;
    if ((entered || ok) && !name_.empty()) {
      const fs::path typed(name_);
      const fs::path full = typed.is_absolute() ? typed : fs::path(folder_) / typed;
      std::error_code ec;
      if (fs::is_directory(full, ec)) {
        folder_ = full.lexically_normal().string();
        name_.clear();
        list_folder();
      } else if (mode_ == Mode::Open && !fs::exists(full, ec)) {
        error_ = full.string() + ": no such file";
      } else {
        chosen = full.lexically_normal().string();
      }
    }
    if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
    if (chosen || !keep) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (chosen || !keep) {
    open_ = false;
    cancelled_ = !chosen;
  }
  return chosen;
}

}  // namespace mock3d::studio
