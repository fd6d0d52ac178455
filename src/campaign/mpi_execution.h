#pragma once
// Internal to the campaign module: the MPI side of runCampaign (campaign_runner.h). Compiled to stubs
// without LPVFE_HAVE_MPI, so the rest of the module has no #ifdef.
//
// Protocol (dynamic load balancing, cases differ in length): rank 0 keeps every other rank two cases
// ahead (one running, one queued, so a rank never waits for rank 0 between cases), runs cases itself on a
// second thread while its main thread answers the ranks, and receives each record as a JSON string; a
// rank with nothing queued gets a stop message.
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

 private:
  bool active_ = false;
  MpiWorld world_;
};

bool mpiAvailable();         // the build has MPI
bool mpiLauncherPresent();   // the environment of mpirun / srun
int mpiLaunchRank();         // this process's rank as the launcher's environment gives it (0 when none)

using RunCase = std::function<std::string(std::size_t index)>;
using StoreCase = std::function<void(std::size_t index, const std::string& record)>;

// What rank 0 saw of the designs: per rank, how many it made (the sum is the run's distinct designs).
struct MpiDesignCount {
  std::vector<std::size_t> made_by_rank;
};

// `designs`: the rank's cache, which `run` uses; it takes the other ranks' designs for the call's duration.
MpiDesignCount mpiMaster(const MpiWorld& world, const std::vector<std::size_t>& todo, const RunCase& run, const StoreCase& store,
                         DesignCache& designs);
void mpiWorker(const RunCase& run, DesignCache& designs);
// Ends every rank (MPI_Abort) with `code`: rank 0 cannot go on (it cannot write), and the other ranks
// would otherwise wait for work forever.
[[noreturn]] void mpiAbort(int code);

}  // namespace lpvfe::campaign::detail
