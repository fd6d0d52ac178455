// The licensing boundary (docs/licensing.md): the run-time modules (BSD) neither link nor include the
// synthesis side (lpvfe_lti links Debian's GPL SLICOT; lpvfe_lmi links CSDP, EPL; lpvfe_lpv and
// lpvfe_stress build on both). Two checks, each shown to catch a violation on a made-up input first:
//  - links: every BSD module's transitive link libraries, as CMake resolved them at configure time
//    (CMakeLists.txt writes them to generated/licensing_links.txt);
//  - includes: every source and header of a BSD module, for an #include of a synthesis-side header.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kBsdModules = {"kernel", "vehicle", "estimation", "io", "ident", "sim", "codegen", "report",
                                              "control", "workflow"};
const std::vector<std::string> kSynthesisModules = {"lti", "lmi", "lpv", "stress", "workflow_design"};
// The workflow layer's design part lives inside the BSD part's folders (src/workflow/design,
// include/lpvfe/workflow/design): it is the GPL module workflow_design, skipped by the BSD scan and
// forbidden to BSD includes.
const std::string kSynthesisSubfolder = "design";

// The link items of one module's line that cross the boundary: an lpvfe synthesis module, or a library
// whose name says SLICOT or CSDP (Debian's libslicot, libsdp).
std::vector<std::string> forbiddenLinks(const std::string& links) {
  std::vector<std::string> found;
  std::stringstream items(links);
  std::string item;
  const std::regex gpl_library(R"((^|/)lib(slicot|sdp)[^/]*$)");
  while (std::getline(items, item, ';')) {
    const auto first = item.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    item = item.substr(first);
    bool forbidden = std::regex_search(item, gpl_library) || item == "slicot" || item == "sdp";
    for (const std::string& module : kSynthesisModules) forbidden = forbidden || item == "lpvfe_" + module;
    if (forbidden) found.push_back(item);
  }
  return found;
}

// "line N: #include ..." for every include of a synthesis module's header in `text`.
std::vector<std::string> forbiddenIncludes(const std::string& text) {
  std::vector<std::string> found;
  const std::regex include(R"(^\s*#\s*include\s*[<"](lpvfe/)?(lti|lmi|lpv|stress|workflow/design)/[^>"]*[>"])");
  std::stringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (std::regex_search(line, include)) found.push_back("line " + std::to_string(number) + ": " + line);
  }
  return found;
}

TEST(LicensingBoundary, TheCheckersCatchAViolation) {
  EXPECT_EQ(forbiddenLinks("lpvfe_vehicle;Eigen3::Eigen;lpvfe_lti;/usr/lib/x86_64-linux-gnu/libslicot.so"),
            (std::vector<std::string>{"lpvfe_lti", "/usr/lib/x86_64-linux-gnu/libslicot.so"}));
  EXPECT_EQ(forbiddenLinks(" lpvfe_io;/usr/lib/libsdp.a;Ceres::ceres"), (std::vector<std::string>{"/usr/lib/libsdp.a"}));
  EXPECT_TRUE(forbiddenLinks("lpvfe_vehicle;lpvfe_io;Boost::headers").empty());
  EXPECT_EQ(forbiddenIncludes("#include <cmath>\n#include \"lpvfe/lti/state_space.h\"\n  # include <lpvfe/lmi/problem.h>\n")
                .size(),
            2u);
  EXPECT_EQ(forbiddenIncludes("#include \"lti/slicot.h\"\n").size(), 1u);  // a private header of src/lti
  EXPECT_EQ(forbiddenIncludes("#include \"lpvfe/workflow/design/design.h\"\n").size(), 1u);
  EXPECT_TRUE(forbiddenIncludes("#include \"lpvfe/workflow/estimate.h\"\n").empty());
  EXPECT_TRUE(forbiddenIncludes("#include \"lpvfe/io/gains_file.h\"\n// lpvfe/lti/ is not included here\n").empty());
}

TEST(LicensingBoundary, NoRunTimeModuleLinksTheSynthesisSide) {
  const std::filesystem::path listing = std::filesystem::path(LPVFE_BUILD_DIR) / "generated" / "licensing_links.txt";
  std::ifstream in(listing);
  ASSERT_TRUE(in) << listing << " is missing: CMakeLists.txt writes it at configure time";
  std::vector<std::string> modules;
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    ASSERT_NE(colon, std::string::npos) << line;
    const std::string module = line.substr(0, colon);
    modules.push_back(module);
    EXPECT_TRUE(forbiddenLinks(line.substr(colon + 1)).empty())
        << "lpvfe_" << module << " (BSD) links the synthesis side: " << line;
  }
  EXPECT_EQ(modules, kBsdModules) << "the list of BSD modules in CMakeLists.txt and in this test differ";
}

TEST(LicensingBoundary, NoRunTimeSourceIncludesASynthesisHeader) {
  const std::filesystem::path root = LPVFE_SOURCE_DIR;
  int files = 0;
  for (const std::string& module : kBsdModules) {
    for (const std::filesystem::path& folder : {root / "src" / module, root / "include" / "lpvfe" / module}) {
      if (!std::filesystem::exists(folder)) continue;
      for (auto it = std::filesystem::recursive_directory_iterator(folder); it != std::filesystem::recursive_directory_iterator(); ++it) {
        const auto& entry = *it;
        if (module == "workflow" && entry.is_directory() && entry.path().filename() == kSynthesisSubfolder) {
          it.disable_recursion_pending();
          continue;
        }
        if (!entry.is_regular_file()) continue;
        std::ifstream file(entry.path());
        std::stringstream text;
        text << file.rdbuf();
        ++files;
        for (const std::string& hit : forbiddenIncludes(text.str())) {
          ADD_FAILURE() << entry.path().string() << ", " << hit << ": a BSD module includes the synthesis side";
        }
      }
    }
  }
  EXPECT_GT(files, 50);  // the scan saw the modules' files
}

}  // namespace
