#include "lpvfe/lti/norms.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "lti/slicot.h"
#include "lti/text.h"

namespace lpvfe::lti {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Fortran INTEGER is 32-bit: sizes and workspace lengths must fit.
int fortranInt(long long value, const char* what) {
  if (value < 0 || value > INT_MAX) {
    throw std::invalid_argument(std::string("lti: ") + what + " = " + std::to_string(value) +
                                " does not fit SLICOT's 32-bit INTEGER; the system is too large.");
  }
  return static_cast<int>(value);
}

// A column-major copy with leading dimension max(1, rows): SLICOT requires LD >= 1 even for empty
// matrices and overwrites some of its inputs, so it never gets the caller's storage.
struct FortranMatrix {
  std::vector<double> values;
  int leading_dimension = 1;

  explicit FortranMatrix(const Eigen::MatrixXd& matrix)
      : values(static_cast<std::size_t>(std::max<Eigen::Index>(1, matrix.rows()) *
                                        std::max<Eigen::Index>(1, matrix.cols())),
               0.0),
        leading_dimension(fortranInt(std::max<Eigen::Index>(1, matrix.rows()), "a leading dimension")) {
    for (Eigen::Index column = 0; column < matrix.cols(); ++column) {
      for (Eigen::Index row = 0; row < matrix.rows(); ++row) {
        values[static_cast<std::size_t>(column * leading_dimension + row)] = matrix(row, column);
      }
    }
  }
  double* data() { return values.data(); }
  const int* ld() const { return &leading_dimension; }
};

void requireStable(const StateSpace& system, const char* function) {
  const double abscissa = system.spectralAbscissa();
  if (!(abscissa < 0.0)) {
    throw std::invalid_argument(std::string(function) +
                                ": the system is not asymptotically stable (spectral abscissa max Re(eig(A)) = " +
                                detail::number(abscissa) + " >= 0); it is defined for stable systems only.");
  }
}

std::string ab13ddFailure(int info) {
  switch (info) {
    case 1:
      return "the matrix E or a pencil built by the algorithm is numerically singular";
    case 2:
      return "the QR/QZ iteration for the Hamiltonian eigenvalues did not converge";
    case 3:
      return "the SVD for the singular values did not converge";
    case 4:
      return "the tolerance is too small and the iteration did not converge; increase it";
    default:
      return info < 0 ? "argument " + std::to_string(-info) + " had an illegal value (a bug in lpvfe)"
                      : "unknown failure";
  }
}

std::string ab13bdFailure(int info) {
  switch (info) {
    case 1:
      return "the reduction of A to real Schur form failed";
    case 2:
      return "reordering the real Schur form failed";
    case 3:
      return "A has a controllable eigenvalue on the imaginary axis";
    case 4:
      return "the Lyapunov equation is singular";
    case 5:
      return "D is not zero";
    case 6:
      return "the system is unstable";
    default:
      return info < 0 ? "argument " + std::to_string(-info) + " had an illegal value (a bug in lpvfe)"
                      : "unknown failure";
  }
}

}  // namespace

HinfResult hinfNorm(const StateSpace& system, double tolerance) {
  system.validate();
  if (!(tolerance >= 0.0 && tolerance < 1.0)) {
    throw std::invalid_argument("hinfNorm: the tolerance must lie in [0, 1), but it is " +
                                detail::number(tolerance) + ".");
  }
  requireStable(system, "hinfNorm");
  const int n = fortranInt(system.states(), "the number of states");
  const int m = fortranInt(system.inputs(), "the number of inputs");
  const int p = fortranInt(system.outputs(), "the number of outputs");
  if (m == 0 || p == 0) {
    return HinfResult{0.0, 0.0};
  }

  FortranMatrix A(system.A);
  FortranMatrix B(system.B);
  FortranMatrix C(system.C);
  FortranMatrix D(system.D);
  std::vector<double> E(1, 0.0);  // JOBE = 'I': E is not referenced, but LDE >= 1 is checked
  const int lde = 1;
  const char dico = 'C';
  const char jobe = 'I';
  const char equil = 'S';
  const char jobd = system.D.isZero(0.0) ? 'Z' : 'D';

  // No prior estimate of the peak frequency: FPEAK = (0, 1) per the SLICOT docs.
  double fpeak[2] = {0.0, 1.0};
  double gpeak[2] = {0.0, 0.0};

  // Workspace: SLICOT 5.0 documents the "easily computable upper bound" below for every option; the extra
  // (n + m + p) * 64 is room for LAPACK's blocked algorithms (block size ~ 32..64), which AB13DD uses when
  // it is there. It is a few tens of kilobytes for the systems this project handles.
  const long long N = n;
  const long long M = m;
  const long long P = p;
  const long long min_pm = std::min(P, M);
  const long long max_pm = std::max(P, M);
  const long long dwork_bound =
      15 * N * N + P * P + M * M + (6 * N + 3) * (P + M) + 4 * P * M + N * M + 22 * N + 7 * min_pm;
  const int ldwork = fortranInt(std::max(1LL, dwork_bound) + 64 * (N + M + P), "AB13DD's LDWORK");
  const long long cwork_bound = (N + M) * (N + P) + 2 * min_pm + max_pm;
  const int lcwork = fortranInt(std::max(1LL, cwork_bound) + 64 * (N + M + P), "AB13DD's LCWORK");
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<std::complex<double>> cwork(static_cast<std::size_t>(lcwork));
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1, n)));
  int info = 0;

  ab13dd_(&dico, &jobe, &equil, &jobd, &n, &m, &p, fpeak, A.data(), A.ld(), E.data(), &lde, B.data(), B.ld(),
          C.data(), C.ld(), D.data(), D.ld(), gpeak, &tolerance, iwork.data(), dwork.data(), &ldwork,
          cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  if (info != 0) {
    throw std::runtime_error("hinfNorm: SLICOT AB13DD failed with INFO = " + std::to_string(info) + ": " +
                             ab13ddFailure(info) + ".");
  }

  HinfResult result;
  // GPEAK and FPEAK are coded as value = X(1) / X(2), X(2) = 0 meaning infinite.
  result.norm = gpeak[1] == 0.0 ? kInfinity : gpeak[0];
  result.peak_frequency = fpeak[1] == 0.0 ? kInfinity : fpeak[0];
  return result;
}

double h2Norm(const StateSpace& system) {
  system.validate();
  requireStable(system, "h2Norm");
  // G(s) -> D as s -> inf, so ||G(jw)||_F^2 is not integrable unless D = 0.
  if (!system.D.isZero(0.0)) {
    return kInfinity;
  }
  const int n = fortranInt(system.states(), "the number of states");
  const int m = fortranInt(system.inputs(), "the number of inputs");
  const int p = fortranInt(system.outputs(), "the number of outputs");
  if (n == 0 || m == 0 || p == 0) {
    return 0.0;
  }

  FortranMatrix A(system.A);
  FortranMatrix B(system.B);
  FortranMatrix C(system.C);
  FortranMatrix D(system.D);
  const char dico = 'C';
  const char jobn = 'H';
  const double tol = 0.0;  // AB13BD then uses its default N * eps * ||B||_1 for the controllability tests
  int nq = 0;
  int iwarn = 0;
  int info = 0;

  // Documented minimum, plus the 4*M that its inner SB08DD call also lists, plus blocking room.
  const long long N = n;
  const long long M = m;
  const long long P = p;
  const long long minimum = std::max({1LL, M * (N + M) + std::max({N * (N + 5), M * (M + 2), 4 * M, 4 * P}),
                                      N * (std::max(N, P) + 4) + std::min(N, P)});
  const int ldwork = fortranInt(minimum + 64 * (N + M + P), "AB13BD's LDWORK");
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));

  const double norm = ab13bd_(&dico, &jobn, &n, &m, &p, A.data(), A.ld(), B.data(), B.ld(), C.data(), C.ld(),
                              D.data(), D.ld(), &nq, &tol, dwork.data(), &ldwork, &iwarn, &info, 1, 1);
  if (info != 0) {
    throw std::runtime_error("h2Norm: SLICOT AB13BD failed with INFO = " + std::to_string(info) + ": " +
                             ab13bdFailure(info) + ".");
  }
  return norm;
}

double h2NormFromGramian(const StateSpace& system) {
  system.validate();
  requireStable(system, "h2NormFromGramian");
  if (!system.D.isZero(0.0)) {
    return kInfinity;
  }
  if (system.states() == 0 || system.inputs() == 0 || system.outputs() == 0) {
    return 0.0;
  }
  const Eigen::MatrixXd gramian = controllabilityGramian(system);
  const double squared = (system.C * gramian * system.C.transpose()).trace();
  // Wc is positive semidefinite in exact arithmetic; round-off may leave a tiny negative trace for a
  // (nearly) zero system.
  return std::sqrt(std::max(0.0, squared));
}

Eigen::MatrixXd solveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  if (A.rows() != A.cols()) {
    throw std::invalid_argument("solveLyapunov: A must be square, but it is " + detail::sizeOf(A) + ".");
  }
  if (Q.rows() != A.rows() || Q.cols() != A.cols()) {
    throw std::invalid_argument("solveLyapunov: Q must be " + detail::sizeOf(A) + " like A, but it is " +
                                detail::sizeOf(Q) + ".");
  }
  if (!A.allFinite() || !Q.allFinite()) {
    throw std::invalid_argument("solveLyapunov: A or Q contains a NaN or infinite entry.");
  }
  const int n = fortranInt(A.rows(), "the order of A");
  if (n == 0) {
    return Eigen::MatrixXd(0, 0);
  }
  const double scale_of_q = std::max(1.0, Q.cwiseAbs().maxCoeff());
  const double asymmetry = (Q - Q.transpose()).cwiseAbs().maxCoeff();
  // Products such as B B^T are symmetric only to round-off; anything larger is a caller's mistake.
  if (asymmetry > 1e-10 * scale_of_q) {
    throw std::invalid_argument("solveLyapunov: Q must be symmetric, but max |Q - Q^T| = " +
                                detail::number(asymmetry) + ".");
  }

  FortranMatrix a(A);
  FortranMatrix schur_vectors(Eigen::MatrixXd::Zero(n, n));
  // SB03MD with TRANA = 'T' solves A X + X A^T = scale * C, so C = -Q.
  const Eigen::MatrixXd right_hand_side = -0.5 * (Q + Q.transpose());
  FortranMatrix c(right_hand_side);
  const char dico = 'C';
  const char job = 'X';
  const char fact = 'N';
  const char trana = 'T';
  double scale = 1.0;
  double sep = 0.0;   // not referenced for JOB = 'X'
  double ferr = 0.0;  // not referenced for JOB = 'X'
  std::vector<double> wr(static_cast<std::size_t>(n));
  std::vector<double> wi(static_cast<std::size_t>(n));
  const long long N = n;
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1LL, N * N)));  // not referenced for JOB = 'X'
  // Documented minimum max(N^2, 3N) for JOB = 'X', FACT = 'N', plus room for DGEES's blocking.
  const int ldwork = fortranInt(std::max({1LL, N * N, 3 * N}) + 64 * N, "SB03MD's LDWORK");
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  int info = 0;

  sb03md_(&dico, &job, &fact, &trana, &n, a.data(), a.ld(), schur_vectors.data(), schur_vectors.ld(), c.data(),
          c.ld(), &scale, &sep, &ferr, wr.data(), wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1,
          1);
  if (info == n + 1) {
    throw std::runtime_error(
        "solveLyapunov: SLICOT SB03MD returned INFO = " + std::to_string(info) +
        ": A and -A^T have (nearly) common eigenvalues, so A X + X A^T + Q = 0 has no unique solution.");
  }
  if (info != 0) {
    throw std::runtime_error("solveLyapunov: SLICOT SB03MD failed with INFO = " + std::to_string(info) + ": " +
                             (info < 0 ? "argument " + std::to_string(-info) + " had an illegal value (a bug in lpvfe)"
                                       : std::string("the QR iteration for the real Schur form of A did not converge")) +
                             ".");
  }
  if (!(scale > 0.0)) {
    throw std::runtime_error("solveLyapunov: SLICOT SB03MD returned scale = " + detail::number(scale) +
                             ": the solution overflows.");
  }
  Eigen::MatrixXd solution(n, n);
  for (int column = 0; column < n; ++column) {
    for (int row = 0; row < n; ++row) {
      solution(row, column) = c.values[static_cast<std::size_t>(column * n + row)] / scale;
    }
  }
  // SB03MD's X is symmetric up to round-off; make it exactly so for the Cholesky-minded callers.
  return 0.5 * (solution + solution.transpose());
}

Eigen::MatrixXd controllabilityGramian(const StateSpace& system) {
  system.validate();
  requireStable(system, "controllabilityGramian");
  return solveLyapunov(system.A, system.B * system.B.transpose());
}

Eigen::MatrixXd observabilityGramian(const StateSpace& system) {
  system.validate();
  requireStable(system, "observabilityGramian");
  const Eigen::MatrixXd transposed = system.A.transpose();
  return solveLyapunov(transposed, system.C.transpose() * system.C);
}

}  // namespace lpvfe::lti
