// The module graph has no cycle (issue 16: io once included sim/scenario.h while sim depends on io). A
// module is a folder of src/ and include/lpvfe/ (workflow/design, the GPL part of workflow, is its own); an
// edge A -> B is an #include of one of B's headers from one of A's files. The check is first shown to catch
// a cycle on a made-up graph.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The module a path relative to src/ or include/lpvfe/ belongs to ("" for a top-level file such as error.h).
std::string moduleOf(const std::string& relative) {
  const auto slash = relative.find('/');
  if (slash == std::string::npos) return "";
  const std::string first = relative.substr(0, slash);
  if (first == "workflow" && relative.compare(slash + 1, 7, "design/") == 0) return "workflow/design";
  return first;
}

// Edges: module -> included module -> one file that includes it (for the message).
using Graph = std::map<std::string, std::map<std::string, std::string>>;

// A cycle as "a -> b -> a" (each edge with its example file), or "" if the graph has none.
std::string findCycle(const Graph& graph) {
  std::map<std::string, int> state;  // 0 unseen, 1 on the current path, 2 done
  std::vector<std::string> path;
  std::string found;
  std::function<bool(const std::string&)> visit = [&](const std::string& node) {
    state[node] = 1;
    path.push_back(node);
    const auto edges = graph.find(node);
    if (edges != graph.end()) {
      for (const auto& [next, file] : edges->second) {
        if (state[next] == 1) {
          std::ostringstream text;
          auto it = std::find(path.begin(), path.end(), next);
          for (; it != path.end(); ++it) {
            const auto after = std::next(it) == path.end() ? next : *std::next(it);
            text << *it << " -> " << after << " (" << graph.at(*it).at(after) << ")" << (after == next ? "" : ", ");
          }
          found = text.str();
          return true;
        }
        if (state[next] == 0 && visit(next)) return true;
      }
    }
    path.pop_back();
    state[node] = 2;
    return false;
  };
  for (const auto& entry : graph) {
    if (state[entry.first] == 0 && visit(entry.first)) return found;
  }
  return "";
}

TEST(ModuleGraph, TheCheckerFindsACycle) {
  Graph graph;
  graph["io"]["vehicle"] = "src/io/vehicle_file.cpp";
  graph["sim"]["io"] = "src/sim/plant.cpp";
  EXPECT_EQ(findCycle(graph), "");
  graph["io"]["sim"] = "include/lpvfe/io/scenario_file.h";
  EXPECT_EQ(findCycle(graph), "io -> sim (include/lpvfe/io/scenario_file.h), sim -> io (src/sim/plant.cpp)");
  EXPECT_EQ(moduleOf("workflow/design/design.cpp"), "workflow/design");
  EXPECT_EQ(moduleOf("workflow/estimate.cpp"), "workflow");
  EXPECT_EQ(moduleOf("error.h"), "");
}

TEST(ModuleGraph, NoIncludeCycleBetweenModules) {
  const std::filesystem::path root = LPVFE_SOURCE_DIR;
  const std::vector<std::filesystem::path> bases = {root / "src", root / "include" / "lpvfe"};
  std::set<std::string> modules;
  for (const auto& base : bases) {
    for (const auto& entry : std::filesystem::directory_iterator(base)) {
      if (entry.is_directory()) modules.insert(entry.path().filename().string());
    }
  }
  modules.insert("workflow/design");
  const std::regex include(R"(^\s*#\s*include\s*[<"](lpvfe/)?([^>"]+)[>"])");
  Graph graph;
  int files = 0;
  for (const auto& base : bases) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(base)) {
      if (!entry.is_regular_file()) continue;
      const std::string relative = entry.path().lexically_relative(base).generic_string();
      const std::string from = moduleOf(relative);
      if (from.empty()) continue;
      ++files;
      std::ifstream file(entry.path());
      std::string line;
      while (std::getline(file, line)) {
        std::smatch match;
        if (!std::regex_search(line, match, include)) continue;
        const std::string to = moduleOf(match[2].str());
        if (to.empty() || to == from || modules.count(to) == 0) continue;
        std::string shown = entry.path().lexically_relative(root).generic_string();
        graph[from].emplace(to, shown);
      }
    }
  }
  EXPECT_GT(files, 100);  // the scan saw the modules' files
  EXPECT_GT(graph.size(), 5u);
  EXPECT_EQ(findCycle(graph), "") << "modules include each other in a cycle";
}

}  // namespace
