#include "lmi/csdp_backend.h"

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <mutex>
#include <new>

// CSDP is C with K&R-era habits (unprototyped BLAS declarations); keep its warnings out of our build.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
extern "C" {
#include <csdp/declarations.h>
}
#pragma GCC diagnostic pop

namespace lpvfe::lmi::detail {
namespace {

// CSDP keeps global state and is not re-entrant; one solve at a time in the whole process. The iteration
// counter below is guarded by the same mutex.
std::mutex& csdpMutex() {
  static std::mutex mutex;
  return mutex;
}

// Set while sdp() runs: user_exit() counts the calls made with the solver's own X (CSDP also calls it
// with trial points of its affine step, which are not iterations).
struct IterationCounter {
  const blockrec* x_blocks = nullptr;
  int count = 0;
};
IterationCounter iteration_counter;

template <typename T>
T* allocate(std::size_t count) {
  // CSDP frees these with free(), so they must come from malloc.
  void* memory = std::malloc(sizeof(T) * count);
  if (memory == nullptr) {
    throw std::bad_alloc();
  }
  return static_cast<T*>(memory);
}

// Owns every CSDP allocation of one solve; frees it even if something throws half-way.
struct CsdpProblem {
  int n = 0;  // total size of the block-diagonal matrices
  int k = 0;  // number of SDP variables (CSDP's constraints)
  blockmatrix C{0, nullptr};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  blockmatrix X{0, nullptr};
  blockmatrix Z{0, nullptr};
  double* y = nullptr;

  CsdpProblem() = default;
  CsdpProblem(const CsdpProblem&) = delete;
  CsdpProblem& operator=(const CsdpProblem&) = delete;
  ~CsdpProblem() {
    if (X.blocks != nullptr) {
      // free_prob releases C, a, the constraint lists, X, y and Z together.
      free_prob(n, k, C, a, constraints, X, y, Z);
      return;
    }
    // initsoln() never ran: release what was built so far.
    std::free(a);
    if (C.blocks != nullptr) {
      for (int block = 1; block <= C.nblocks; ++block) std::free(C.blocks[block].data.mat);
      std::free(C.blocks);
    }
    if (constraints != nullptr) {
      for (int i = 1; i <= k; ++i) {
        sparseblock* entry = constraints[i].blocks;
        while (entry != nullptr) {
          sparseblock* next = entry->next;
          std::free(entry->entries);
          std::free(entry->iindices);
          std::free(entry->jindices);
          std::free(entry);
          entry = next;
        }
      }
      std::free(constraints);
    }
  }
};

// The work storage easy_sdp() would allocate.
struct CsdpWorkspace {
  blockmatrix work1{0, nullptr}, work2{0, nullptr}, work3{0, nullptr};
  blockmatrix bestx{0, nullptr}, bestz{0, nullptr}, cholxinv{0, nullptr}, cholzinv{0, nullptr};
  blockmatrix Zi{0, nullptr}, dZ{0, nullptr}, dX{0, nullptr};
  constraintmatrix fill{nullptr};
  bool fill_made = false;

  explicit CsdpWorkspace(blockmatrix C) {
    alloc_mat(C, &work1);
    alloc_mat(C, &work2);
    alloc_mat(C, &work3);
    alloc_mat_packed(C, &bestx);
    alloc_mat_packed(C, &bestz);
    alloc_mat_packed(C, &cholxinv);
    alloc_mat_packed(C, &cholzinv);
    alloc_mat(C, &Zi);
    alloc_mat(C, &dZ);
    alloc_mat(C, &dX);
  }
  CsdpWorkspace(const CsdpWorkspace&) = delete;
  CsdpWorkspace& operator=(const CsdpWorkspace&) = delete;
  ~CsdpWorkspace() {
    free_mat(work1);
    free_mat(work2);
    free_mat(work3);
    free_mat_packed(bestx);
    free_mat_packed(bestz);
    free_mat_packed(cholxinv);
    free_mat_packed(cholzinv);
    free_mat(Zi);
    free_mat(dZ);
    free_mat(dX);
    sparseblock* entry = fill.blocks;
    while (entry != nullptr) {
      sparseblock* next = entry->next;
      std::free(entry->entries);
      std::free(entry->iindices);
      std::free(entry->jindices);
      std::free(entry);
      entry = next;
    }
  }
};

// CSDP's documented defaults (CSDP 6.2 user's guide, "param.csdp"), with our tolerances and limit, and
// without the objective perturbation: it shifts C by ~1e-6 ||C|| / sqrt(n), the size of a typical margin,
// and on min t s.t. t > 2 + 1e-6 it returned t = 2 + 7.8e-7 with "reduced accuracy".
paramstruc parameters(const SolverOptions& options) {
  paramstruc params{};
  params.axtol = options.tolerance;
  params.atytol = options.tolerance;
  params.objtol = options.tolerance;
  params.pinftol = 1.0e8;
  params.dinftol = 1.0e8;
  params.maxiter = options.max_iterations;
  params.minstepfrac = 0.90;
  params.maxstepfrac = 0.97;
  params.minstepp = 1.0e-8;
  params.minstepd = 1.0e-8;
  params.usexzgap = 1;
  params.tweakgap = 0;
  params.affine = 0;
  params.perturbobj = 0.0;  // see above
  params.fastmode = 0;
  return params;
}

Eigen::MatrixXd blockToEigen(const blockrec& block) {
  assert(block.blockcategory == MATRIX);
  // CSDP stores blocks column-major with leading dimension blocksize, like Eigen.
  return Eigen::Map<const Eigen::MatrixXd>(block.data.mat, block.blocksize, block.blocksize);
}

}  // namespace

CsdpOutcome runCsdp(const StandardForm& form, const SolverOptions& options) {
  assert(form.numSdpVariables() >= 1 && !form.blocks.empty());
  CsdpProblem problem;
  problem.k = form.numSdpVariables();
  const int k = problem.k;
  const int num_blocks = static_cast<int>(form.blocks.size());

  // C: one dense (MATRIX) block per constraint; CSDP arrays are 1-based, blocks column-major.
  problem.C.nblocks = num_blocks;
  problem.C.blocks = allocate<blockrec>(static_cast<std::size_t>(num_blocks) + 1);
  for (int block = 1; block <= num_blocks; ++block) problem.C.blocks[block].data.mat = nullptr;
  for (int block = 1; block <= num_blocks; ++block) {
    const SdpBlock& source = form.blocks[static_cast<std::size_t>(block - 1)];
    blockrec& target = problem.C.blocks[block];
    target.blockcategory = MATRIX;
    target.blocksize = source.size;
    target.data.mat = allocate<double>(static_cast<std::size_t>(source.size) * static_cast<std::size_t>(source.size));
    Eigen::Map<Eigen::MatrixXd>(target.data.mat, source.size, source.size) = source.C;
    problem.n += source.size;
  }

  problem.a = allocate<double>(static_cast<std::size_t>(k) + 1);
  problem.a[0] = 0.0;
  for (int i = 1; i <= k; ++i) problem.a[i] = form.a(i - 1);

  // Constraint matrices A_i: per variable, a list of sparse upper-triangle blocks in increasing block order.
  problem.constraints = allocate<constraintmatrix>(static_cast<std::size_t>(k) + 1);
  for (int i = 0; i <= k; ++i) problem.constraints[i].blocks = nullptr;
  std::vector<sparseblock*> tails(static_cast<std::size_t>(k) + 1, nullptr);
  for (int block = 1; block <= num_blocks; ++block) {
    const SdpBlock& source = form.blocks[static_cast<std::size_t>(block - 1)];
    for (const auto& [variable, A] : source.A) {
      int nonzeros = 0;
      for (Eigen::Index c = 0; c < A.cols(); ++c)
        for (Eigen::Index r = 0; r <= c; ++r) nonzeros += A(r, c) != 0.0 ? 1 : 0;
      if (nonzeros == 0) continue;
      auto* entry = allocate<sparseblock>(1);
      entry->next = nullptr;
      entry->nextbyblock = nullptr;
      entry->entries = nullptr;
      entry->iindices = nullptr;
      entry->jindices = nullptr;
      // Link first, so the destructor frees it even if a later allocation throws.
      const int i = variable + 1;
      if (tails[static_cast<std::size_t>(i)] == nullptr) {
        problem.constraints[i].blocks = entry;
      } else {
        tails[static_cast<std::size_t>(i)]->next = entry;
      }
      tails[static_cast<std::size_t>(i)] = entry;
      entry->entries = allocate<double>(static_cast<std::size_t>(nonzeros) + 1);
      entry->iindices = allocate<int>(static_cast<std::size_t>(nonzeros) + 1);
      entry->jindices = allocate<int>(static_cast<std::size_t>(nonzeros) + 1);
      entry->numentries = nonzeros;
      entry->blocknum = block;
      entry->blocksize = source.size;
      entry->constraintnum = i;
      int position = 1;
      for (Eigen::Index c = 0; c < A.cols(); ++c) {
        for (Eigen::Index r = 0; r <= c; ++r) {
          if (A(r, c) != 0.0) {
            entry->entries[position] = A(r, c);
            entry->iindices[position] = static_cast<int>(r) + 1;
            entry->jindices[position] = static_cast<int>(c) + 1;
            ++position;
          }
        }
      }
      // easy_sdp()'s hand-tuned rule for when a block is worth treating as sparse.
      const double kk = static_cast<double>(k);
      const double nnz = static_cast<double>(nonzeros);
      const double size = static_cast<double>(source.size);
      entry->issparse = (kk * kk * nnz * nnz > 0.125 * kk * size * size * size && nonzeros > 5) ? 0 : 1;
    }
  }
  for (int i = 1; i <= k; ++i) {
    // buildStandardForm() keeps only variables that some constraint restricts; CSDP exit()s on an empty one.
    assert(problem.constraints[i].blocks != nullptr);
  }

  // Cross links: for each block, the chain of all constraints' entries for it, in constraint order.
  std::vector<sparseblock*> byblocks(static_cast<std::size_t>(num_blocks) + 1, nullptr);
  {
    std::vector<sparseblock*> last(static_cast<std::size_t>(num_blocks) + 1, nullptr);
    for (int i = 1; i <= k; ++i) {
      for (sparseblock* entry = problem.constraints[i].blocks; entry != nullptr; entry = entry->next) {
        const auto block = static_cast<std::size_t>(entry->blocknum);
        if (last[block] == nullptr) {
          byblocks[block] = entry;
        } else {
          last[block]->nextbyblock = entry;
        }
        last[block] = entry;
      }
    }
  }

  const paramstruc params = parameters(options);
  const int printlevel = options.verbose ? 1 : 0;
  const int n = problem.n;
  const std::size_t vector_size = static_cast<std::size_t>(std::max(n, k)) + 1;
  std::vector<double> workvec1(vector_size), workvec2(vector_size), workvec3(vector_size), workvec4(vector_size),
      workvec5(vector_size), workvec6(vector_size), workvec7(vector_size), workvec8(vector_size),
      diagO(vector_size);
  std::vector<double> besty(static_cast<std::size_t>(k) + 1), rhs(static_cast<std::size_t>(k) + 1),
      dy(static_cast<std::size_t>(k) + 1), dy1(static_cast<std::size_t>(k) + 1), Fp(static_cast<std::size_t>(k) + 1);
  const int ldam = (k % 2 == 0) ? k + 1 : k;  // easy_sdp()'s cache-friendly leading dimension
  std::vector<double> O(static_cast<std::size_t>(ldam) * static_cast<std::size_t>(ldam));

  CsdpOutcome outcome;
  {
    std::lock_guard<std::mutex> lock(csdpMutex());
    initsoln(n, k, problem.C, problem.a, problem.constraints, &problem.X, &problem.y, &problem.Z);
    CsdpWorkspace workspace(problem.C);
    makefill(k, problem.C, problem.constraints, &workspace.fill, workspace.work1, printlevel);
    sort_entries(k, problem.C, problem.constraints);

    iteration_counter = IterationCounter{problem.X.blocks, 0};
    outcome.return_code =
        sdp(n, k, problem.C, problem.a, 0.0, problem.constraints, byblocks.data(), workspace.fill, problem.X,
            problem.y, problem.Z, workspace.cholxinv, workspace.cholzinv, &outcome.primal_objective,
            &outcome.dual_objective, workspace.work1, workspace.work2, workspace.work3, workvec1.data(),
            workvec2.data(), workvec3.data(), workvec4.data(), workvec5.data(), workvec6.data(), workvec7.data(),
            workvec8.data(), diagO.data(), workspace.bestx, besty.data(), workspace.bestz, workspace.Zi, O.data(),
            rhs.data(), workspace.dZ, workspace.dX, dy.data(), dy1.data(), Fp.data(), printlevel, params);
    outcome.iterations = iteration_counter.count;
    iteration_counter = IterationCounter{};
  }

  outcome.y.resize(k);
  for (int i = 1; i <= k; ++i) outcome.y(i - 1) = problem.y[i];
  for (int block = 1; block <= num_blocks; ++block) {
    outcome.X.push_back(blockToEigen(problem.X.blocks[block]));
    outcome.Z.push_back(blockToEigen(problem.Z.blocks[block]));
  }
  return outcome;
}

}  // namespace lpvfe::lmi::detail

// CSDP's per-iteration hook (declared in csdp/declarations.h, documented in the CSDP user's guide as the
// routine a user may replace). This definition replaces the library's do-nothing one; it never stops the
// solver (returning 0), it only counts iterations.
extern "C" int user_exit(int, int, struct blockmatrix, double*, double, double, double, struct constraintmatrix*,
                         struct blockmatrix X, double*, struct blockmatrix, struct paramstruc) {
  // Called with the solver's X once per main-loop iteration, and with trial points otherwise.
  if (X.blocks == lpvfe::lmi::detail::iteration_counter.x_blocks) {
    ++lpvfe::lmi::detail::iteration_counter.count;
  }
  return 0;
}
