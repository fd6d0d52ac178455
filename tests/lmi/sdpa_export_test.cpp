// exportSdpa(): the file is parsed back here (an independent reader of the SDPA sparse format), its block
// structure and counts checked, its matrices compared with the caller's constraints at the solved point,
// and, when Debian's `csdp` command-line solver is installed (package coinor-csdp), solved again by it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lpvfe/lmi/problem.h"

namespace lpvfe::lmi {
namespace {

struct SdpaFile {
  std::vector<std::string> comments;
  int m = 0;
  std::vector<int> block_sizes;
  std::vector<double> c;
  // F[mat][block] as dense symmetric matrices, mat 0 = F_0.
  std::map<int, std::map<int, Eigen::MatrixXd>> F;
  int entries = 0;
};

SdpaFile readSdpa(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  SdpaFile file;
  std::string line;
  std::vector<std::string> data;
  while (std::getline(in, line)) {
    if (!line.empty() && (line[0] == '"' || line[0] == '*')) {
      file.comments.push_back(line);
    } else if (!line.empty()) {
      data.push_back(line);
    }
  }
  EXPECT_GE(data.size(), 4U);
  file.m = std::stoi(data[0]);
  const int nblocks = std::stoi(data[1]);
  std::istringstream sizes(data[2]);
  for (int j = 0; j < nblocks; ++j) {
    int size = 0;
    sizes >> size;
    file.block_sizes.push_back(size);
  }
  std::istringstream objective(data[3]);
  double value = 0.0;
  while (objective >> value) file.c.push_back(value);
  for (std::size_t row = 4; row < data.size(); ++row) {
    std::istringstream entry(data[row]);
    int mat = 0, block = 0, i = 0, j = 0;
    entry >> mat >> block >> i >> j >> value;
    EXPECT_FALSE(entry.fail()) << data[row];
    EXPECT_GE(mat, 0);
    EXPECT_LE(mat, file.m);
    EXPECT_GE(block, 1);
    EXPECT_LE(block, nblocks);
    const int size = file.block_sizes[static_cast<std::size_t>(block - 1)];
    EXPECT_GE(i, 1);
    EXPECT_LE(i, j) << "upper triangle only";
    EXPECT_LE(j, size);
    Eigen::MatrixXd& matrix = file.F[mat][block];
    if (matrix.size() == 0) matrix = Eigen::MatrixXd::Zero(size, size);
    matrix(i - 1, j - 1) = value;
    matrix(j - 1, i - 1) = value;
    ++file.entries;
  }
  return file;
}

Eigen::MatrixXd matrixOf(const SdpaFile& file, int mat, int block) {
  const auto size = file.block_sizes[static_cast<std::size_t>(block - 1)];
  const auto by_mat = file.F.find(mat);
  if (by_mat == file.F.end()) return Eigen::MatrixXd::Zero(size, size);
  const auto by_block = by_mat->second.find(block);
  return by_block == by_mat->second.end() ? Eigen::MatrixXd::Zero(size, size) : by_block->second;
}

// A second-order bounded-real-lemma problem with an extra, unrestricted variable and an objective offset.
struct TestProblem {
  Problem problem;
  SolveSummary summary;
};

TestProblem makeProblem() {
  TestProblem test;
  Problem& problem = test.problem;
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -4.0, -0.8;
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 4.0).finished();
  const Eigen::MatrixXd C = (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished();
  const MatrixVariable P = problem.symmetric(2, "P");
  const ScalarVariable g = problem.scalar("g");
  const ScalarVariable unused = problem.scalar("unused");
  problem.addPositiveDefinite(P, "P > 0");
  problem.addNegativeDefinite(block({{A.transpose() * P + P * A, P * B, C.transpose()},
                                     {transpose(P * B), -1.0 * g, Eigen::MatrixXd::Zero(1, 1)},
                                     {C, Eigen::MatrixXd::Zero(1, 1), -1.0 * g}}),
                              "bounded real lemma");
  problem.minimize(2.0 * g + Eigen::MatrixXd::Constant(1, 1, 0.5));
  (void)unused;
  test.summary = problem.solve();
  return test;
}

std::filesystem::path tempDirectory() {
  const std::filesystem::path directory = std::filesystem::temp_directory_path() / "lpvfe_lmi_sdpa_test";
  std::filesystem::create_directories(directory);
  return directory;
}

// Runs Debian's csdp on the file (in a directory without param.csdp) and returns its dual objective
// a^T y, or nullopt if the binary is not installed.
std::optional<double> csdpDualObjective(const std::filesystem::path& file) {
  const std::filesystem::path binary = "/usr/bin/csdp";
  if (!std::filesystem::exists(binary)) return std::nullopt;
  const std::filesystem::path output = file.string() + ".out";
  const std::string command = "cd '" + file.parent_path().string() + "' && " + binary.string() + " '" +
                              file.string() + "' > '" + output.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command;
  std::ifstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    const std::string key = "Dual objective value:";
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size()));
  }
  ADD_FAILURE() << "no dual objective in the csdp output " << output;
  return std::nullopt;
}

TEST(SdpaExport, AsSolvedFileHasTheSolvedStructureAndObjective) {
  const TestProblem test = makeProblem();
  ASSERT_TRUE(test.summary.ok()) << test.summary.FullReport();
  const std::filesystem::path path = tempDirectory() / "as_solved.dat-s";
  test.problem.exportSdpa(path.string(), SdpaForm::kAsSolved);
  const SdpaFile file = readSdpa(path.string());

  EXPECT_EQ(file.m, test.summary.num_sdp_variables);
  EXPECT_EQ(file.m, 4);  // P (3) and g; "unused" is removed
  ASSERT_EQ(file.block_sizes, (std::vector<int>{2, 4}));
  EXPECT_EQ(static_cast<int>(file.c.size()), file.m);
  for (int k = 1; k <= file.m; ++k) {
    EXPECT_TRUE(file.F.count(k)) << "SDP variable " << k << " occurs in no block (CSDP would exit)";
  }
  EXPECT_GT(file.entries, 0);
  bool mentions_label = false;
  for (const std::string& comment : file.comments) {
    mentions_label = mentions_label || comment.find("bounded real lemma") != std::string::npos;
  }
  EXPECT_TRUE(mentions_label);

  // The caller's objective = (file objective) / scale + offset, as the comment says.
  double scale = 0.0, offset = 0.0;
  for (const std::string& comment : file.comments) {
    const std::string key = "\"caller's objective = (c^T x) / ";
    if (comment.rfind(key, 0) == 0) {
      std::istringstream rest(comment.substr(key.size()));
      char plus = 0;
      rest >> scale >> plus >> offset;
    }
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_DOUBLE_EQ(offset, 0.5);
  if (const std::optional<double> csdp = csdpDualObjective(path)) {
    EXPECT_NEAR(*csdp / scale + offset, test.summary.primal_objective, 1e-6 * std::abs(test.summary.primal_objective));
  } else {
    GTEST_LOG_(INFO) << "csdp binary not installed (apt-get install coinor-csdp): solver cross-check skipped";
  }
}

TEST(SdpaExport, OriginalFileReproducesTheConstraintsAtTheSolvedPoint) {
  const TestProblem test = makeProblem();
  ASSERT_TRUE(test.summary.ok()) << test.summary.FullReport();
  const std::filesystem::path path = tempDirectory() / "original.dat-s";
  test.problem.exportSdpa(path.string(), SdpaForm::kOriginal);
  const SdpaFile file = readSdpa(path.string());
  EXPECT_EQ(file.m, test.problem.numVariables());
  ASSERT_EQ(file.block_sizes, (std::vector<int>{2, 4}));
  ASSERT_EQ(file.c.size(), 5U);
  EXPECT_DOUBLE_EQ(file.c[3], 2.0);  // g
  EXPECT_DOUBLE_EQ(file.c[4], 0.0);  // unused

  // sum_i x_i F_i - F_0 = M(x) - margin I for every block, with M the positive form.
  const Eigen::VectorXd& x = test.summary.x;
  for (int block = 1; block <= 2; ++block) {
    Eigen::MatrixXd from_file = -matrixOf(file, 0, block);
    for (int i = 1; i <= file.m; ++i) from_file += x(i - 1) * matrixOf(file, i, block);
    const LmiConstraint& constraint = test.problem.constraints()[static_cast<std::size_t>(block - 1)];
    const Eigen::MatrixXd M = constraint.positiveForm().value(x);
    const double margin = test.summary.constraints[static_cast<std::size_t>(block - 1)].margin;
    EXPECT_TRUE(from_file.isApprox(M - margin * Eigen::MatrixXd::Identity(M.rows(), M.cols()), 1e-12))
        << "block " << block << "\n" << from_file << "\nvs\n" << M;
  }
}

TEST(SdpaExport, UnwritablePathThrows) {
  const TestProblem test = makeProblem();
  EXPECT_THROW(test.problem.exportSdpa("/nonexistent-directory/x.dat-s"), std::runtime_error);
}

}  // namespace
}  // namespace lpvfe::lmi
