#include "campaign/mpi_execution.h"

#include <cstdlib>
#include <cstring>
#include <deque>
#include <stdexcept>

#ifdef LPVFE_HAVE_MPI
#include <mpi.h>
#endif

namespace lpvfe::campaign::detail {

bool mpiAvailable() {
#ifdef LPVFE_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool mpiLauncherPresent() {
  // Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE; PMIx and PMI launchers (srun) set PMIX_RANK or PMI_RANK.
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}

#ifdef LPVFE_HAVE_MPI

namespace {

constexpr int kTagWork = 1, kTagStop = 2, kTagResult = 3;

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// A record: the case index (as an unsigned long long) then the JSON text.
void sendRecord(std::size_t index, const std::string& record) {
  std::string message(sizeof(unsigned long long), '\0');
  const unsigned long long i = index;
  std::memcpy(message.data(), &i, sizeof i);
  message += record;
  check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD), "send");
}

}  // namespace

MpiSession::MpiSession() {
  if (!mpiLauncherPresent()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    // Only the main thread calls MPI (FUNNELED): a rank's cases run on that thread.
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "init");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &world_.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_.size);
  active_ = true;
}

MpiSession::~MpiSession() {
  if (!active_) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void mpiMaster(const MpiWorld& world, const std::vector<std::size_t>& todo, const RunCase& run, const StoreCase& store) {
  std::deque<std::size_t> pending(todo.begin(), todo.end());
  std::vector<int> queued(static_cast<std::size_t>(world.size), 0);
  std::size_t outstanding = 0;
  const auto give = [&](int rank) {
    if (!pending.empty()) {
      const unsigned long long index = pending.front();
      pending.pop_front();
      check(MPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, rank, kTagWork, MPI_COMM_WORLD), "send");
      ++queued[static_cast<std::size_t>(rank)];
      ++outstanding;
    }
  };
  for (int depth = 0; depth < 2; ++depth) {
    for (int rank = 1; rank < world.size; ++rank) give(rank);
  }
  const auto receive = [&](bool wait) {
    MPI_Status status;
    int flag = 0;
    if (wait) {
      check(MPI_Probe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &status), "probe");
      flag = 1;
    } else {
      check(MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status), "probe");
    }
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string message(static_cast<std::size_t>(count), '\0');
    check(MPI_Recv(message.data(), count, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
    unsigned long long index = 0;
    std::memcpy(&index, message.data(), sizeof index);
    --queued[static_cast<std::size_t>(status.MPI_SOURCE)];
    --outstanding;
    store(static_cast<std::size_t>(index), message.substr(sizeof index));
    give(status.MPI_SOURCE);
    return true;
  };
  while (!pending.empty() || outstanding > 0) {
    while (receive(false)) {
    }
    if (!pending.empty()) {
      // Rank 0 works too: one case, then it answers the ranks again.
      const std::size_t index = pending.front();
      pending.pop_front();
      store(index, run(index));
    } else if (outstanding > 0) {
      receive(true);
    }
  }
  for (int rank = 1; rank < world.size; ++rank) {
    check(MPI_Send(nullptr, 0, MPI_UNSIGNED_LONG_LONG, rank, kTagStop, MPI_COMM_WORLD), "send");
  }
}

void mpiWorker(const RunCase& run) {
  for (;;) {
    MPI_Status status;
    unsigned long long index = 0;
    check(MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "receive");
    if (status.MPI_TAG == kTagStop) return;
    sendRecord(static_cast<std::size_t>(index), run(static_cast<std::size_t>(index)));
  }
}

void mpiAbort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);  // MPI_Abort does not return; this is for the compiler
}

#else  // no MPI in this build

MpiSession::MpiSession() {}
MpiSession::~MpiSession() {}
void mpiMaster(const MpiWorld&, const std::vector<std::size_t>&, const RunCase&, const StoreCase&) {
  throw std::logic_error("mpiMaster: built without MPI");
}
void mpiWorker(const RunCase&) { throw std::logic_error("mpiWorker: built without MPI"); }
void mpiAbort(int code) { std::exit(code); }

#endif

}  // namespace lpvfe::campaign::detail
