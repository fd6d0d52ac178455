// The data directories: $LPVFE_DATA_DIR, the executable's share/lpvfe, name resolution. See data_directory.h.
#include "lpvfe/io/data_directory.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <system_error>

#include "lpvfe/error.h"

namespace lpvfe::io {
namespace {

namespace fs = std::filesystem;

std::mutex& dataDirectoryMutex() {
  static std::mutex mutex;
  return mutex;
}
std::string& defaultDataDirectory() {
  static std::string directory;
  return directory;
}

// The candidates beside the executable, build-tree layout first (a build tree's binary sits in <build>/).
std::vector<fs::path> executableCandidates() {
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  if (error || executable.empty()) return {};
  const fs::path directory = executable.parent_path();
  return {(directory / "share" / "lpvfe").lexically_normal(), (directory / ".." / "share" / "lpvfe").lexically_normal()};
}

std::string joined(const std::vector<std::string>& words, std::string_view separator) {
  std::ostringstream text;
  for (std::size_t i = 0; i < words.size(); ++i) text << (i == 0 ? "" : separator) << words[i];
  return text.str();
}

bool isPath(const std::string& name_or_path) {
  return name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".toml");
}

// True if `path` lies inside `directory` (lexically, both normalised); `relative` gets the rest.
bool inside(const fs::path& path, const fs::path& directory, fs::path& relative) {
  relative = path.lexically_normal().lexically_relative(directory.lexically_normal());
  return !relative.empty() && *relative.begin() != ".." && *relative.begin() != ".";
}

}  // namespace

void setDataDirectory(std::string directory) {
  const std::lock_guard lock(dataDirectoryMutex());
  defaultDataDirectory() = std::move(directory);
}

std::vector<std::string> dataDirectories() {
  std::vector<std::string> directories;
  if (const char* environment = std::getenv("LPVFE_DATA_DIR")) {
    std::string_view list(environment);
    while (!list.empty()) {
      const std::size_t colon = list.find(':');
      const std::string_view entry = list.substr(0, colon);
      if (!entry.empty()) directories.emplace_back(entry);
      if (colon == std::string_view::npos) break;
      list.remove_prefix(colon + 1);
    }
  }
  const std::lock_guard lock(dataDirectoryMutex());
  if (!defaultDataDirectory().empty()) directories.push_back(defaultDataDirectory());
  return directories;
}

std::string executableDataDirectory() {
  for (const fs::path& candidate : executableCandidates()) {
    std::error_code error;
    if (fs::is_directory(candidate / "vehicles", error)) return candidate.string();
  }
  return {};
}

std::string dataDirectorySearchText() {
  std::vector<std::string> beside;
  for (const fs::path& candidate : executableCandidates()) beside.push_back(candidate.string());
  std::ostringstream text;
  const char* environment = std::getenv("LPVFE_DATA_DIR");
  text << "LPVFE_DATA_DIR is ";
  if (environment == nullptr) {
    text << "unset";
  } else {
    text << "'" << environment << "'";
  }
  {
    const std::lock_guard lock(dataDirectoryMutex());
    if (!defaultDataDirectory().empty()) text << ", the default data directory is " << defaultDataDirectory();
  }
  if (!beside.empty()) text << ", the executable's data directory would be " << joined(beside, " or ");
  text << "; set LPVFE_DATA_DIR to a directory holding vehicles/, designs/, scenarios/ and campaigns/ (an install's "
          "<prefix>/share/lpvfe)";
  return text.str();
}

std::string resolveDataFile(std::string_view folder, const std::string& name_or_path, std::string_view what) {
  if (name_or_path.empty()) {
    throw InputError(std::string("the ") + std::string(what) + " name is empty; give a built-in name or a path");
  }
  if (isPath(name_or_path)) return name_or_path;
  const std::vector<std::string> directories = dataDirectories();
  std::vector<std::string> available;
  for (const std::string& directory : directories) {
    const fs::path candidate = fs::path(directory) / folder / (name_or_path + ".toml");
    std::error_code error;
    if (fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
    for (const auto& entry : fs::directory_iterator(fs::path(directory) / folder, error)) {
      if (entry.path().extension() == ".toml") available.push_back(entry.path().stem().string());
    }
  }
  std::sort(available.begin(), available.end());
  available.erase(std::unique(available.begin(), available.end()), available.end());
  std::ostringstream message;
  message << "unknown " << what << " '" << name_or_path << "': ";
  if (directories.empty()) {
    message << "no data directory was found (" << dataDirectorySearchText() << ")";
  } else {
    message << "no " << folder << "/" << name_or_path << ".toml in " << joined(directories, ", ")
            << " (LPVFE_DATA_DIR puts other data directories first)";
  }
  if (!available.empty()) message << "; built-in: " << joined(available, ", ");
  message << "; or give the path of a file";
  throw InputError(message.str());
}

std::string dataFileLabel(const std::string& path) {
  if (path.empty()) return path;
  for (const std::string& directory : dataDirectories()) {
    for (const char* folder : {"vehicles", "scenarios", "designs", "campaigns"}) {
      fs::path relative;
      if (!inside(fs::path(path), fs::path(directory) / folder, relative)) continue;
      if (std::distance(relative.begin(), relative.end()) == 1 && relative.extension() == ".toml") {
        return relative.stem().string();
      }
      return (fs::path(folder) / relative).string();
    }
  }
  return path;
}

}  // namespace lpvfe::io
