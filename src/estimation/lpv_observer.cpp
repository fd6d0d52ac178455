#include "lpvfe/estimation/lpv_observer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <list>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::estimation {

// The gains file's tables in the kernel's layout (row-major per grid point), and the design pointing into them.
struct LpvObserver::Tables {
  std::vector<double> grid, phi, gamma, gamma_ramp;
  std::vector<lpvfe_segment> segments;
  // the compact schedule (kernel layout): per block its constants and quadratics
  std::vector<std::vector<double>> constants, varying;
  std::vector<lpvfe_smooth_block> blocks;
  std::vector<lpvfe_smooth_segment> smooth_segments;
  std::vector<unsigned char> column_order, column_position, row_varying;
  ScheduleReport report;
  lpvfe_lpv_design design{};
  Tables() = default;
  Tables(const Tables&) = delete;  // the design points into the vectors
  Tables& operator=(const Tables&) = delete;
};

namespace {

void appendRowMajor(const Eigen::MatrixXd& m, std::vector<double>& out) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out.push_back(m(i, j));
  }
}

lpvfe_spring_design springDesign(const vehicle::VehicleParameters& vehicle, bool compensate) {
  const vehicle::SpringNonlinearity& spring = vehicle.spring;
  lpvfe_spring_design d{};
  d.k_s = vehicle.corner.k_s;
  d.k_s3 = spring.k_s3;
  d.bump = spring.bump_stop_gap > 0.0 && spring.bump_stop_k > 0.0 ? 1 : 0;  // as vehicle::springForce
  d.bump_stop_gap = spring.bump_stop_gap;
  d.bump_stop_k = spring.bump_stop_k;
  d.nonlinear = spring.k_s3 != 0.0 || d.bump ? 1 : 0;
  // A linear spring's F_s - k_s z_def is exactly 0: the kernel skips it.
  d.compensate = compensate && d.nonlinear ? 1 : 0;
  return d;
}

// Spectral radius of Phi, the alpha mode left out where alpha is held (an identity row or column), as the
// gains file's check (io/gains_checks.cpp) computes it.
double radiusOfMovingModes(const Eigen::MatrixXd& phi, Eigen::Index alpha) {
  const auto unit = [alpha](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (std::abs(v(i) - (i == alpha ? 1.0 : 0.0)) > 1e-12) return false;
    }
    return true;
  };
  const Eigen::Index n = phi.rows();
  if (!unit(phi.row(alpha).transpose()) && !unit(phi.col(alpha))) return phi.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::MatrixXd reduced(n - 1, n - 1);
  for (Eigen::Index i = 0, r = 0; i < n; ++i) {
    if (i == alpha) continue;
    for (Eigen::Index j = 0, c = 0; j < n; ++j) {
      if (j != alpha) reduced(r, c++) = phi(i, j);
    }
    ++r;
  }
  return reduced.eigenvalues().cwiseAbs().maxCoeff();
}

// The design's matrices at a rho of segment k (either schedule) as one n x (n + 6) matrix [Phi Gamma GammaRamp].
Eigen::MatrixXd scheduleMatrix(const lpvfe_lpv_design& d, unsigned k, double rho) {
  const Eigen::Index n = d.states;
  std::vector<double> phi(n * n), gamma(n * 3), ramp(n * 3);
  lpvfe_lpv_schedule(&d, k, rho, phi.data(), gamma.data(), ramp.data());
  Eigen::MatrixXd m(n, n + 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) m(i, j) = phi[i * n + j];
    for (Eigen::Index j = 0; j < 3; ++j) {
      m(i, n + j) = gamma[i * 3 + j];
      m(i, n + 3 + j) = ramp[i * 3 + j];
    }
  }
  return m;
}

// The built tables of the last few distinct gains: a campaign builds an observer per case from the design it
// shares with many cases, a coupled full vehicle four from one gains file, `estimate` one per corner; the
// compact schedule's fit and checks (two spectral radii at every grid point and interval midpoint) cost
// about 0.5 ms a build (bench/estimator_bench BM_LpvObserverFirstBuild), five times the steps of a
// 1 s drive. A hit needs every input of the build bit for bit equal: the tables and segments, the kernel
// design before the fit (its pointers aside), the bound's decay rate and sample time, the fit's tolerance
// and whether it was asked for. So it returns exactly the tables a new build would make, and sharing them
// is what copies of an observer already do (the tables are immutable once built). Thread-safe.
class TablesMemo {
 public:
  struct Inputs {
    const LpvObserver::Tables* unfitted;  // the tables before the fit
    double decay_rate, sample_time, tolerance;
    bool smooth;
  };

  std::shared_ptr<const LpvObserver::Tables> find(const Inputs& in) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto entry = entries_.begin(); entry != entries_.end(); ++entry) {
      if (!matches(*entry, in)) continue;
      entries_.splice(entries_.begin(), entries_, entry);  // most recently used first
      return entries_.front().tables;
    }
    return nullptr;
  }

  void insert(const Inputs& in, std::shared_ptr<const LpvObserver::Tables> tables, const lpvfe_lpv_design& unfitted) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_.push_front(Entry{std::move(tables), withoutPointers(unfitted), in.decay_rate, in.sample_time, in.tolerance, in.smooth});
    if (entries_.size() > kCapacity) entries_.pop_back();
  }

  // The design's values, its pointers into the tables cleared (the tables are compared on their own).
  static lpvfe_lpv_design withoutPointers(lpvfe_lpv_design d) {
    d.grid = d.phi = d.gamma = d.gamma_ramp = nullptr;
    d.segments = nullptr;
    d.column_position = d.row_varying = nullptr;
    d.smooth_segments = nullptr;
    d.smooth_blocks = nullptr;
    return d;
  }

 private:
  // A few designs at once (robustness.toml has 3); an entry holds at most the tables of a 65,535-point grid.
  static constexpr std::size_t kCapacity = 8;
  struct Entry {
    std::shared_ptr<const LpvObserver::Tables> tables;
    lpvfe_lpv_design unfitted;  // withoutPointers
    double decay_rate, sample_time, tolerance;
    bool smooth;
  };

  template <class T>
  static bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
  }
  static bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

  static bool matches(const Entry& e, const Inputs& in) {
    const LpvObserver::Tables& t = *e.tables;
    const LpvObserver::Tables& u = *in.unfitted;
    if (e.smooth != in.smooth || !sameBits(e.decay_rate, in.decay_rate) || !sameBits(e.sample_time, in.sample_time) ||
        !sameBits(e.tolerance, in.tolerance) || !sameBits(t.grid, u.grid) || !sameBits(t.phi, u.phi) ||
        !sameBits(t.gamma, u.gamma) || !sameBits(t.gamma_ramp, u.gamma_ramp) || t.segments.size() != u.segments.size()) {
      return false;
    }
    for (std::size_t k = 0; k < t.segments.size(); ++k) {
      const lpvfe_segment &a = t.segments[k], &b = u.segments[k];
      if (a.first != b.first || a.last != b.last || a.frozen != b.frozen) return false;
    }
    // Byte for byte: the design is a C struct of numbers (padding can only make a miss, never a false hit).
    const lpvfe_lpv_design unfitted = withoutPointers(u.design);
    return std::memcmp(&e.unfitted, &unfitted, sizeof unfitted) == 0;
  }

  std::mutex mutex_;
  std::list<Entry> entries_;
};

TablesMemo& tablesMemo() {
  static TablesMemo memo;
  return memo;
}

}  // namespace

// The compact schedule of `t` (its table and segments filled, its design complete with smooth = 0): built,
// checked against the table, and switched on if it passes; the report says what happened.
void LpvObserver::buildSmoothSchedule(Tables& t, const io::GainsFile& g, double tolerance) {
  ScheduleReport& report = t.report;
  lpvfe_lpv_design& d = t.design;
  const Eigen::Index n = d.states, a = d.alpha_index;
  const Eigen::Index inputs = d.spring.compensate ? 3 : 2;
  const Eigen::Index m = n + 2 * inputs;
  const std::size_t points = t.grid.size();
  const std::size_t count = t.segments.size();
  // [Phi Gamma GammaRamp] of each grid point, the used input columns only, and each column's scale.
  std::vector<Eigen::MatrixXd> table(points, Eigen::MatrixXd(n, m));
  Eigen::VectorXd scale = Eigen::VectorXd::Zero(m);
  for (std::size_t i = 0; i < points; ++i) {
    table[i] << g.phi[i], g.gamma[i].leftCols(inputs), g.gamma_ramp[i].leftCols(inputs);
    scale = scale.cwiseMax(table[i].cwiseAbs().colwise().maxCoeff().transpose());
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    if (!(scale(j) > 0.0)) scale(j) = 1.0;  // a zero column: absolute errors
  }
  for (const Eigen::MatrixXd& entry : table) {
    if (!entry.allFinite()) {
      report.reason = "the table has an entry that is not finite";
      return;
    }
  }
  for (const lpvfe_segment& seg : t.segments) {
    if (!(t.grid[seg.last] > t.grid[seg.first])) {
      report.reason = "a segment of the table has a single point";
      return;
    }
  }
  const auto sign = [a](Eigen::Index i) { return i == a ? -1.0 : 1.0; };  // S on rows, diag(S, I) on columns
  const auto middle = [&t](const lpvfe_segment& s) { return 0.5 * (t.grid[s.first] + t.grid[s.last]); };

  // Mirror images: a segment of rho < 0 whose grid and matrices are those of a segment of rho > 0 reflected.
  std::vector<int> mirror_of(count, -1);
  for (std::size_t k = 0; k < count; ++k) {
    const lpvfe_segment& neg = t.segments[k];
    if (!(middle(neg) < 0.0)) continue;
    for (std::size_t j = 0; j < count && mirror_of[k] < 0; ++j) {
      const lpvfe_segment& pos = t.segments[j];
      if (pos.frozen != neg.frozen || pos.last - pos.first != neg.last - neg.first || !(middle(pos) > 0.0)) continue;
      bool same = true;
      double worst = 0.0;
      for (unsigned q = 0; same && q <= static_cast<unsigned>(neg.last - neg.first); ++q) {
        const std::size_t i = neg.first + q, i_mirror = pos.last - q;
        same = std::abs(t.grid[i] + t.grid[i_mirror]) <= 1e-12 * std::max(1.0, std::abs(t.grid[i]));
        for (Eigen::Index r = 0; same && r < n; ++r) {
          for (Eigen::Index c = 0; c < m; ++c) {
            const double reflected = sign(r) * (c < n ? sign(c) : 1.0) * table[i_mirror](r, c);
            worst = std::max(worst, std::abs(table[i](r, c) - reflected) / scale(c));
          }
        }
        same = same && worst <= kMirrorTolerance;
      }
      if (same) {
        mirror_of[k] = static_cast<int>(j);
        report.mirror_error = std::max(report.mirror_error, worst);
      }
    }
  }

  // Per stored segment and entry: constant (its mean), or the least-squares line if it fits to rounding, else
  // the least-squares quadratic; in t = (rho - centre) scale in [-1, 1].
  struct Fit {
    double centre = 0.0, scale = 0.0;
    std::vector<Eigen::Vector3d> coefficients;  // per entry, row-major n x m
    std::vector<bool> constant;
    unsigned degree = 1;
  };
  std::vector<Fit> fits;
  std::vector<int> block_of(count, -1);
  for (std::size_t k = 0; k < count; ++k) {
    if (mirror_of[k] >= 0) continue;
    const lpvfe_segment& seg = t.segments[k];
    const Eigen::Index q = seg.last - seg.first + 1;
    Fit f;
    f.centre = middle(seg);
    f.scale = 2.0 / (t.grid[seg.last] - t.grid[seg.first]);
    Eigen::MatrixXd V(q, 3);
    for (Eigen::Index i = 0; i < q; ++i) {
      const double x = (t.grid[seg.first + i] - f.centre) * f.scale;
      V.row(i) << 1.0, x, x * x;
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> line(V.leftCols(2)), quadratic(V);
    for (Eigen::Index r = 0; r < n; ++r) {
      for (Eigen::Index c = 0; c < m; ++c) {
        Eigen::VectorXd y(q);
        for (Eigen::Index i = 0; i < q; ++i) y(i) = table[seg.first + i](r, c);
        const double mean = y.mean();
        Eigen::Vector3d coefficient(mean, 0.0, 0.0);
        const bool constant = (y.array() - mean).abs().maxCoeff() <= kConstantTolerance * scale(c);
        if (!constant) {
          const Eigen::Vector2d l = line.solve(y);
          if ((V.leftCols(2) * l - y).cwiseAbs().maxCoeff() <= 1e-10 * scale(c) || q < 3) {
            coefficient << l(0), l(1), 0.0;
            report.max_degree = std::max(report.max_degree, 1);
          } else {
            coefficient = quadratic.solve(y);
            report.max_degree = 2;
            f.degree = 2;
          }
        }
        f.coefficients.push_back(coefficient);
        f.constant.push_back(constant);
      }
    }
    block_of[k] = static_cast<int>(fits.size());
    fits.push_back(std::move(f));
  }

  // One layout for every block: rows with more than half their entries varying hold only quadratics; in the
  // other rows the columns that vary anywhere are quadratics and the rest constants.
  std::vector<bool> varies(static_cast<std::size_t>(n * m), false);
  for (const Fit& f : fits) {
    for (std::size_t e = 0; e < varies.size(); ++e) varies[e] = varies[e] || !f.constant[e];
  }
  t.row_varying.assign(static_cast<std::size_t>(n), 0);
  for (Eigen::Index r = 0; r < n; ++r) {
    int varying = 0;
    for (Eigen::Index c = 0; c < m; ++c) varying += varies[r * m + c] ? 1 : 0;
    t.row_varying[r] = 2 * varying > m ? 1 : 0;
  }
  std::vector<bool> column_varies(static_cast<std::size_t>(m), false);
  for (Eigen::Index r = 0; r < n; ++r) {
    if (t.row_varying[r]) continue;
    for (Eigen::Index c = 0; c < m; ++c) column_varies[c] = column_varies[c] || varies[r * m + c];
  }
  t.column_order.clear();
  for (const bool second : {false, true}) {
    for (Eigen::Index c = 0; c < m; ++c) {
      if (column_varies[c] == second) t.column_order.push_back(static_cast<unsigned char>(c));
    }
  }
  t.column_position.assign(t.column_order.size(), 0);
  for (std::size_t j = 0; j < t.column_order.size(); ++j) t.column_position[t.column_order[j]] = static_cast<unsigned char>(j);
  const Eigen::Index constant_columns =
      static_cast<Eigen::Index>(std::count(column_varies.begin(), column_varies.end(), false));
  t.constants.clear();
  t.varying.clear();
  for (const Fit& f : fits) {
    std::vector<double> constants, varying;
    for (Eigen::Index r = 0; r < n; ++r) {
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Vector3d& c = f.coefficients[r * m + t.column_order[j]];
        if (!t.row_varying[r] && j < constant_columns) {
          constants.push_back(c(0));
        } else {
          varying.insert(varying.end(), {c(0), c(1)});
          if (f.degree == 2) varying.push_back(c(2));
        }
      }
    }
    t.constants.push_back(std::move(constants));
    t.varying.push_back(std::move(varying));
  }
  // The constants stored once if every block has the same to a tenth of the tolerance (of the column's scale);
  // the check against the table below covers the difference.
  bool shared = true;
  for (std::size_t b = 1; b < fits.size() && shared; ++b) {
    std::size_t e = 0;
    for (Eigen::Index r = 0; r < n; ++r) {
      if (t.row_varying[r]) continue;
      for (Eigen::Index j = 0; j < constant_columns; ++j, ++e) {
        shared = shared && std::abs(t.constants[b][e] - t.constants[0][e]) <= 0.1 * tolerance * scale(t.column_order[j]);
      }
    }
  }
  report.shared_constants = shared;
  t.blocks.clear();
  for (std::size_t b = 0; b < fits.size(); ++b) {
    t.blocks.push_back({t.constants[shared ? 0 : b].data(), t.varying[b].data(), fits[b].degree});
  }
  t.smooth_segments.clear();
  for (std::size_t k = 0; k < count; ++k) {
    const int b = mirror_of[k] >= 0 ? block_of[mirror_of[k]] : block_of[k];
    t.smooth_segments.push_back({static_cast<unsigned char>(b), static_cast<unsigned char>(mirror_of[k] >= 0 ? 1 : 0),
                                 fits[b].centre, fits[b].scale});
  }
  report.blocks = static_cast<int>(fits.size());
  report.mirrored = static_cast<int>(std::count_if(mirror_of.begin(), mirror_of.end(), [](int j) { return j >= 0; }));
  report.constant_entries = static_cast<int>(t.constants.empty() ? 0 : t.constants[0].size());
  report.varying_entries = static_cast<int>(n * m) - report.constant_entries;

  lpvfe_lpv_design smooth = d;
  smooth.smooth = 1;
  smooth.columns = static_cast<unsigned>(m);
  smooth.constant_columns = static_cast<unsigned>(constant_columns);
  smooth.column_position = t.column_position.data();
  smooth.row_varying = t.row_varying.data();
  smooth.smooth_segments = t.smooth_segments.data();
  smooth.smooth_blocks = t.blocks.data();

  // The checks: against the table at every grid point of every segment (mirrored ones included), and the
  // stability of the compact Phi at the grid points and the interval midpoints.
  const auto used = [n, inputs](const Eigen::MatrixXd& full) {
    Eigen::MatrixXd out(n, n + 2 * inputs);
    out << full.leftCols(n), full.middleCols(n, inputs), full.middleCols(n + 3, inputs);
    return out;
  };
  const double bound = std::exp(-g.decay_rate * g.sample_time);
  for (std::size_t k = 0; k < count; ++k) {
    const lpvfe_segment& seg = t.segments[k];
    for (unsigned i = seg.first; i <= seg.last; ++i) {
      const Eigen::MatrixXd compact = used(scheduleMatrix(smooth, static_cast<unsigned>(k), t.grid[i]));
      for (Eigen::Index c = 0; c < m; ++c) {
        report.fit_error = std::max(report.fit_error, (compact.col(c) - table[i].col(c)).cwiseAbs().maxCoeff() / scale(c));
      }
      for (const double rho : {t.grid[i], i < seg.last ? 0.5 * (t.grid[i] + t.grid[i + 1]) : t.grid[i]}) {
        const double compact_radius = radiusOfMovingModes(scheduleMatrix(smooth, static_cast<unsigned>(k), rho).leftCols(n), a);
        const double table_radius = radiusOfMovingModes(scheduleMatrix(d, static_cast<unsigned>(k), rho).leftCols(n), a);
        const double margin = compact_radius - std::max(bound, table_radius);
        report.radius_margin = std::max(report.radius_margin, margin);
      }
    }
  }
  std::ostringstream reason;
  if (!std::isfinite(report.fit_error) || report.fit_error > tolerance) {
    reason << "the compact schedule differs from the table by " << report.fit_error << " of a column's scale (tolerance "
           << tolerance << ")";
  } else if (!(report.radius_margin <= kRadiusTolerance)) {
    reason << "the compact schedule's Phi is less stable than the bound by " << report.radius_margin;
  }
  report.reason = reason.str();
  report.smooth = report.reason.empty();
  if (report.smooth) d = smooth;
}

LpvObserver::LpvObserver(const io::GainsFile& gains, const LpvObserverOptions& options)
    : vehicle_(gains.vehicle), sample_time_(gains.sample_time), delay_(0) {
  const OnlineDamperModel damper(gains.vehicle.damper, options.rate, gains.sample_time);
  delay_ = damper.delay();
  const std::vector<double>& grid = gains.rho_grid;
  const int n = gains.states();
  if (n > kMaxStates || gains.phi.size() != grid.size() || gains.gamma.size() != grid.size() ||
      gains.gamma_ramp.size() != grid.size() || grid.size() < 2 || grid.size() > 65535 || gains.alpha_index < 0 ||
      gains.alpha_index >= n) {
    throw std::invalid_argument("LPV observer: inconsistent gains table in " + gains.source);
  }
  static_assert(kMaxStates == LPVFE_MAX_STATES, "the kernel's state holds the largest model");
  auto tables = std::make_shared<Tables>();
  tables->grid = grid;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    appendRowMajor(gains.phi[i], tables->phi);
    appendRowMajor(gains.gamma[i], tables->gamma);
    appendRowMajor(gains.gamma_ramp[i], tables->gamma_ramp);
  }
  const bool banded = gains.schedulingKind() == io::Scheduling::kBanded;
  // Segments: runs of strictly ascending grid points (a repeated or reset point starts a new one).
  lpvfe_segment current{};
  for (std::size_t i = 1; i <= grid.size(); ++i) {
    if (i == grid.size() || !(grid[i] > grid[i - 1])) {
      current.last = static_cast<unsigned short>(i - 1);
      const double middle = 0.5 * (grid[current.first] + grid[current.last]);
      current.frozen = banded && std::abs(middle) < gains.rho_eps ? 1 : 0;
      tables->segments.push_back(current);
      current.first = static_cast<unsigned short>(i);
    }
  }
  const auto& segments = tables->segments;
  const bool has_frozen = std::any_of(segments.begin(), segments.end(), [](const lpvfe_segment& s) { return s.frozen != 0; });
  const bool has_active = std::any_of(segments.begin(), segments.end(), [](const lpvfe_segment& s) { return s.frozen == 0; });
  if (!has_active || (banded && !has_frozen)) {
    throw std::invalid_argument("LPV observer: the rho table of " + gains.source + " lacks a segment of its schedule");
  }
  lpvfe_lpv_design& d = tables->design;
  d.damper = damper.kernelDesign();
  d.spring = springDesign(gains.vehicle, options.compensate_spring);
  d.states = static_cast<unsigned>(n);
  d.alpha_index = static_cast<unsigned>(gains.alpha_index);
  d.grid_points = static_cast<unsigned>(grid.size());
  d.grid = tables->grid.data();
  d.segment_count = static_cast<unsigned>(segments.size());
  d.segments = segments.data();
  d.phi = tables->phi.data();
  d.gamma = tables->gamma.data();
  d.gamma_ramp = tables->gamma_ramp.data();
  d.rho_max = gains.rho_max;
  d.rho_eps = gains.rho_eps;
  d.banded = banded ? 1 : 0;
  d.rate_freeze = options.rate_uncertainty_factor * gains.noise_z_def * damper.rateNoiseGain();
  d.output_decay = options.output_time_constant > 0.0 ? std::exp(-gains.sample_time / options.output_time_constant) : 0.0;
  d.output_gain = 1.0 - d.output_decay;
  d.alpha_initial = options.alpha_initial;
  d.alpha_min = options.alpha_min;
  d.alpha_max = options.alpha_max;
  d.smooth = 0;
  const TablesMemo::Inputs inputs{tables.get(), gains.decay_rate, gains.sample_time, options.smooth_tolerance, options.smooth_schedule};
  if (std::shared_ptr<const Tables> built = tablesMemo().find(inputs)) {
    tables_ = std::move(built);
  } else {
    const lpvfe_lpv_design unfitted = d;
    if (options.smooth_schedule) {
      buildSmoothSchedule(*tables, gains, options.smooth_tolerance);
    } else {
      tables->report.reason = "off (LpvObserverOptions::smooth_schedule)";
    }
    tables_ = std::move(tables);
    tablesMemo().insert(inputs, tables_, unfitted);
  }
  reset();
}

const lpvfe_lpv_design& LpvObserver::kernelDesign() const { return tables_->design; }

const ScheduleReport& LpvObserver::schedule() const { return tables_->report; }

void LpvObserver::scheduleAt(double rho, Matrix& phi, InputMatrix& gamma, InputMatrix& gamma_ramp) const {
  const lpvfe_lpv_design& d = tables_->design;
  const double r = std::clamp(rho, -d.rho_max, d.rho_max);
  const Eigen::MatrixXd m = scheduleMatrix(d, d.segment_count, r);
  const Eigen::Index n = d.states;
  phi = m.leftCols(n);
  gamma = m.middleCols(n, 3);
  gamma_ramp = m.rightCols(3);
}

void LpvObserver::reset() {
  lpvfe_lpv_reset(&tables_->design, &state_);
  aligned_ = SensorSample{};
}

LpvObserver::Vector LpvObserver::state() const {
  Vector x(static_cast<Eigen::Index>(tables_->design.states));
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = state_.x[i];
  return x;
}

EstimatorOutput LpvObserver::step(const SensorSample& sample) { return finish(prepare(sample).zs_ddot); }

const SensorSample& LpvObserver::prepare(const SensorSample& raw) {
  checkDuty(raw.d_c);
  const lpvfe_input in = toKernel(raw);
  aligned_ = fromKernel(*lpvfe_lpv_prepare(&tables_->design, &state_, &in));
  return aligned_;
}

double LpvObserver::estimatedBodyForce() const { return -state_.spring_force - state_.alpha_filtered * state_.rho; }

EstimatorOutput LpvObserver::finish(double zs_ddot) {
  lpvfe_output kernel{};
  lpvfe_lpv_finish(&tables_->design, &state_, zs_ddot, &kernel);
  EstimatorOutput out;
  out.alpha_hat = kernel.alpha_hat;
  out.rho = kernel.rho;
  out.z_def_dot = kernel.z_def_dot;
  out.alpha_updating = kernel.alpha_updating != 0;
  out.outside_design_range = kernel.outside_design_range != 0;
  return out;
}

}  // namespace lpvfe::estimation
