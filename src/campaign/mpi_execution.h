#pragma once
// Internal to the campaign module: the MPI side of runCampaign (campaign_runner.h). Compiled to stubs
// without LPVFE_HAVE_MPI, so the rest of the module has no #ifdef.
//
// Protocol (dynamic load balancing, cases differ in length): rank 0 keeps every other rank two cases
// ahead (one running, one queued, so a rank never waits for rank 0 between cases), and more while it
// waits for a design and asks for them (WorkerPrefetch); it runs cases itself on a second thread while
// its main thread answers the ranks, and receives each record as a JSON string; a rank with nothing
// queued gets a stop message and answers it with its count of plants simulated ahead.
// Designs (design_exchange.h): a rank that needs a design asks rank 0, which answers "make it" to the
// first asker, the design to those asking after it was made, and keeps the others waiting until it is;
// the maker sends it to rank 0 when done. Rank 0's own cases go through the same registry.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lpvfe/campaign/campaign_runner.h"

namespace lpvfe::campaign::detail {

struct MpiWorld {
  int rank = 0;
  int size = 1;
};

// Initialises MPI (once) when the process was started by an MPI launcher and the build has MPI; finalises
// it in the destructor.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }
  MpiWorld world() const { return world_; }
  double initSeconds() const { return init_seconds_; }  // MPI_Init_thread's wall time (0 without MPI)

 private:
  bool active_ = false;
  MpiWorld world_;
  double init_seconds_ = 0.0;
};

bool mpiAvailable();         // the build has MPI
bool mpiLauncherPresent();   // the environment of mpirun / srun
int mpiLaunchRank();         // this process's rank as the launcher's environment gives it (0 when none)

using RunCase = std::function<std::string(std::size_t index)>;
using StoreCase = std::function<void(std::size_t index, const std::string& record)>;

// What rank 0 saw of the run: per rank, how many designs it made (the sum is the run's distinct designs),
// and how many cases the other ranks ran on a plant simulated ahead (WorkerPrefetch).
struct MpiRunCounts {
  std::vector<std::size_t> made_by_rank;
  std::size_t plants_ahead = 0;
};

// What a rank other than 0 does while it waits for a design another rank makes, instead of idling (the
// quick campaign's one design is a fifth to a third of its work, and every case waits for it): the plants of
// the cases it holds, simulated ahead, as the local threads' PlantPrefetch does. It holds the cases rank 0
// sent it, and while it waits it asks rank 0 for more, up to kLentCases.
// `received(index)`: each case as it comes, in order; `starting(slot)`: before the case of received slot
// `slot` runs; `prefetch()`: simulates one held case's plant (false: none left, or the store is full);
// `used()`: the cases that ran on a plant simulated ahead.
struct WorkerPrefetch {
  static constexpr std::size_t kLentCases = 16;
  std::function<void(std::size_t index)> received;
  std::function<void(std::size_t slot)> starting;
  std::function<bool()> prefetch;
  std::function<std::size_t()> used;
};

// `designs`: the rank's cache, which `run` uses; it takes the other ranks' designs for the call's duration.
MpiRunCounts mpiMaster(const MpiWorld& world, const std::vector<std::size_t>& todo, const RunCase& run, const StoreCase& store,
                       DesignCache& designs);
void mpiWorker(const RunCase& run, DesignCache& designs, const WorkerPrefetch& prefetch);
// Ends every rank (MPI_Abort) with `code`: rank 0 cannot go on (it cannot write), and the other ranks
// would otherwise wait for work forever.
[[noreturn]] void mpiAbort(int code);

}  // namespace lpvfe::campaign::detail
