#pragma once
// Internal to the campaign module: the MPI side of runCampaign (campaign_runner.h). Compiled to stubs
// without LPVFE_HAVE_MPI, so the rest of the module has no #ifdef.
//
// Protocol (dynamic load balancing, cases differ in length): rank 0 keeps every other rank two cases
// ahead (one running, one queued, so a rank never waits for rank 0 between cases), runs cases itself in
// between, and receives each record as a JSON string; a rank with nothing queued gets a stop message.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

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

using RunCase = std::function<std::string(std::size_t index)>;
using StoreCase = std::function<void(std::size_t index, const std::string& record)>;

void mpiMaster(const MpiWorld& world, const std::vector<std::size_t>& todo, const RunCase& run, const StoreCase& store);
void mpiWorker(const RunCase& run);
// Ends every rank (MPI_Abort) with `code`: rank 0 cannot go on (it cannot write), and the other ranks
// would otherwise wait for work forever.
[[noreturn]] void mpiAbort(int code);

}  // namespace lpvfe::campaign::detail
