#include "campaign/mpi_execution.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "campaign/design_exchange.h"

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

int mpiLaunchRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* value = std::getenv(name)) return std::atoi(value);
  }
  return 0;
}

#ifdef LPVFE_HAVE_MPI

namespace {

constexpr int kTagWork = 1, kTagStop = 2, kTagResult = 3;
constexpr int kTagDesignAsk = 4;    // rank -> 0: the design's key
constexpr int kTagDesignMade = 5;   // rank -> 0: the key, then the design (as designMessage)
constexpr int kTagDesignReply = 6;  // 0 -> rank: kMakeItReply, or the design (as designMessage)
constexpr int kTagMoreWork = 7;     // rank -> 0 (empty): it waits for a design, a case more to simulate ahead
constexpr int kTagWorkerDone = 8;   // rank -> 0, after the stop: its plants simulated ahead (unsigned long long)
const std::string kMakeItReply = "M";  // "make it yourself, then send it"; a design message starts with G or E

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

void send(const std::string& message, int rank, int tag) {
  check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD), "send");
}

// Receives the message `status` announced (from MPI_Probe or MPI_Iprobe).
std::string receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string message(static_cast<std::size_t>(count), '\0');
  check(MPI_Recv(message.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
  return message;
}

// A length-prefixed field (an unsigned long long, then the bytes), so that keys and texts of any content
// travel in one message.
void putField(std::string& message, const std::string& field) {
  const unsigned long long n = field.size();
  message.append(reinterpret_cast<const char*>(&n), sizeof n);
  message += field;
}

std::string takeField(const std::string& message, std::size_t& at) {
  unsigned long long n = 0;
  if (message.size() < at + sizeof n) throw std::runtime_error("MPI: a truncated design message");
  std::memcpy(&n, message.data() + at, sizeof n);
  at += sizeof n;
  if (message.size() - at < n) throw std::runtime_error("MPI: a truncated design message");
  std::string field = message.substr(at, static_cast<std::size_t>(n));
  at += static_cast<std::size_t>(n);
  return field;
}

// "G" + the gains text, or "E" + the error.
std::string designMessage(const SharedDesign& d) {
  std::string message = d.error.empty() ? "G" : "E";
  putField(message, d.error.empty() ? d.gains_text : d.error);
  return message;
}

SharedDesign readDesign(const std::string& message, std::size_t at) {
  if (at >= message.size()) throw std::runtime_error("MPI: a truncated design message");
  const char kind = message[at++];
  std::string body = takeField(message, at);
  return kind == 'G' ? SharedDesign{std::move(body), ""} : SharedDesign{"", std::move(body)};
}

// A record: the case index (as an unsigned long long) then the JSON text.
void sendRecord(std::size_t index, const std::string& record) {
  std::string message(sizeof(unsigned long long), '\0');
  const unsigned long long i = index;
  std::memcpy(message.data(), &i, sizeof i);
  message += record;
  send(message, 0, kTagResult);
}

// Rank 0: hands out cases, collects records and keeps the design registry on its main thread, which does
// all of rank 0's MPI (FUNNELED), while its own cases run on a second thread. So rank 0 answers within a
// couple of milliseconds, not after its own current case: a rank asking for a design no longer waits for
// that case on top of the design, and the ranks' queues are refilled as soon as a record comes (a record
// is about 2.5 KB, sent eagerly; one above MPI's eager limit would otherwise hold its sender too).
class Master final : public DesignExchange {
 public:
  Master(const MpiWorld& world, const std::vector<std::size_t>& todo, const StoreCase& store)
      : ranks_(world.size),
        store_(store),
        pending_(todo.begin(), todo.end()),
        holding_(static_cast<std::size_t>(world.size), 0),
        made_by_rank_(static_cast<std::size_t>(world.size), 0) {
    for (std::size_t depth = 0; depth < kAhead; ++depth) {
      for (int rank = 1; rank < world.size; ++rank) give(rank);
    }
  }

  void run(const RunCase& run_case) {
    std::exception_ptr own_failure, main_failure;
    bool own_done = false;
    // Rank 0's own cases: taken from the same queue as the other ranks' (dynamic load balancing).
    std::thread own([&] {
      try {
        for (;;) {
          std::size_t index = 0;
          {
            const std::lock_guard<std::mutex> lock(mutex_);
            if (pending_.empty()) break;
            index = pending_.front();
            pending_.pop_front();
          }
          store_(index, run_case(index));
        }
      } catch (...) {  // a write failure (a full disk) stops the run (a failing case does not get here)
        own_failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex_);
      own_done = true;
      changed_.notify_all();
    });
    try {
      for (;;) {
        bool handled = false;
        while (serviceOne()) handled = true;
        handled = flushOutbox() || handled;
        std::unique_lock<std::mutex> lock(mutex_);
        if (own_done && (own_failure || (noneOutstanding() && outbox_.empty()))) break;
        // Nothing came: wait a little (a publish of rank 0's own case wakes it at once), without spinning
        // the core rank 0's cases run on. 2 ms is far below a case (tens of ms), and every rank has one
        // case queued behind the one it runs, so the wait never idles a rank.
        if (!handled) changed_.wait_for(lock, std::chrono::milliseconds(2));
      }
    } catch (...) {
      main_failure = std::current_exception();
      const std::lock_guard<std::mutex> lock(mutex_);
      pending_.clear();  // rank 0's case thread ends after its case
      stopping_ = true;  // and does not wait for a design no rank will send now
      changed_.notify_all();
    }
    own.join();
    if (own_failure) std::rethrow_exception(own_failure);
    if (main_failure) std::rethrow_exception(main_failure);
    for (int rank = 1; rank < ranks_; ++rank) {
      check(MPI_Send(nullptr, 0, MPI_UNSIGNED_LONG_LONG, rank, kTagStop, MPI_COMM_WORLD), "send");
    }
    for (int rank = 1; rank < ranks_; ++rank) {
      unsigned long long ahead = 0;
      check(MPI_Recv(&ahead, 1, MPI_UNSIGNED_LONG_LONG, rank, kTagWorkerDone, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
      plants_ahead_ += static_cast<std::size_t>(ahead);
    }
  }

  std::size_t plantsAhead() const { return plants_ahead_; }

  // Rank 0's own designs (called on its case thread).
  std::optional<SharedDesign> fetch(const std::string& key) override {
    std::unique_lock<std::mutex> lock(mutex_);
    Slot& slot = slots_[key];  // std::map: the slot stays where it is while others are added
    if (slot.maker < 0) {
      slot.maker = 0;
      ++made_by_rank_[0];
      return std::nullopt;
    }
    changed_.wait(lock, [&] { return slot.ready || stopping_; });  // another rank makes it
    if (!slot.ready) return SharedDesign{"", "the campaign stopped before this design came from the rank making it"};
    return slot.design;
  }

  void publish(const std::string& key, const SharedDesign& design) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    ready(slots_[key], design);
    changed_.notify_all();
  }

  std::vector<std::size_t> madeByRank() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return made_by_rank_;
  }

 private:
  struct Slot {
    int maker = -1;  // the rank making it (-1: nobody asked yet)
    bool ready = false;
    SharedDesign design;
    std::vector<int> waiting;  // ranks that asked while it was being made
  };

  // With mutex_ held: every case handed to another rank has come back.
  bool noneOutstanding() const {
    return std::all_of(holding_.begin(), holding_.end(), [](std::size_t n) { return n == 0; });
  }

  // Main thread only (it sends).
  void give(int rank) {
    unsigned long long index = 0;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (pending_.empty()) return;
      index = pending_.front();
      pending_.pop_front();
      ++holding_[static_cast<std::size_t>(rank)];
    }
    check(MPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, rank, kTagWork, MPI_COMM_WORLD), "send");
  }

  // With mutex_ held: the design is ready; the ranks waiting for it get it (sent by the main thread).
  void ready(Slot& slot, const SharedDesign& design) {
    slot.ready = true;
    slot.design = design;
    for (const int rank : slot.waiting) outbox_.emplace_back(rank, designMessage(design));
    slot.waiting.clear();
  }

  // Main thread: sends the queued design replies; true if there were any.
  bool flushOutbox() {
    std::vector<std::pair<int, std::string>> out;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      out.swap(outbox_);
    }
    for (const auto& [rank, message] : out) send(message, rank, kTagDesignReply);
    return !out.empty();
  }

  // Main thread: handles one message from a rank; false when none was there.
  bool serviceOne() {
    MPI_Status status;
    int flag = 0;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "probe");
    if (!flag) return false;
    const int from = status.MPI_SOURCE;
    const std::string message = receive(status);
    if (status.MPI_TAG == kTagResult) {
      unsigned long long index = 0;
      std::memcpy(&index, message.data(), sizeof index);
      bool refill = false;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        // Back to two ahead, but not beyond: a rank holding cases lent while it waited for a design runs
        // them down first (refilling it for every record kept it that far ahead to the run's end, while
        // rank 0 ran out of cases: measured on quick.toml, rank 0 idle for the last 0.2 s).
        refill = --holding_[static_cast<std::size_t>(from)] < kAhead;
      }
      store_(static_cast<std::size_t>(index), message.substr(sizeof index));
      if (refill) give(from);
    } else if (status.MPI_TAG == kTagDesignAsk) {
      std::string reply;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        Slot& slot = slots_[message];
        if (slot.ready) {
          reply = designMessage(slot.design);
        } else if (slot.maker < 0) {
          slot.maker = from;
          ++made_by_rank_[static_cast<std::size_t>(from)];
          reply = kMakeItReply;
        } else {
          slot.waiting.push_back(from);
        }
      }
      if (!reply.empty()) send(reply, from, kTagDesignReply);
    } else if (status.MPI_TAG == kTagMoreWork) {
      give(from);  // nothing when the queue is empty: the rank asks once, and does not wait for an answer
    } else if (status.MPI_TAG == kTagDesignMade) {
      std::size_t at = 0;
      const std::string key = takeField(message, at);
      const SharedDesign design = readDesign(message, at);
      const std::lock_guard<std::mutex> lock(mutex_);
      ready(slots_[key], design);
      changed_.notify_all();  // rank 0's case thread may wait for it
    } else {
      throw std::runtime_error("MPI: rank 0 got a message of unknown tag " + std::to_string(status.MPI_TAG));
    }
    return true;
  }

  const int ranks_;
  const StoreCase& store_;
  mutable std::mutex mutex_;  // guards everything below (the main thread and rank 0's case thread share it)
  std::condition_variable changed_;
  std::deque<std::size_t> pending_;
  static constexpr std::size_t kAhead = 2;  // cases a rank holds: the one it runs and one queued
  std::vector<std::size_t> holding_;  // per rank: cases handed to it whose record has not come back
  std::map<std::string, Slot> slots_;
  std::vector<std::size_t> made_by_rank_;
  std::vector<std::pair<int, std::string>> outbox_;  // (rank, design reply) for the main thread to send
  bool stopping_ = false;  // the main thread failed: the run ends
  std::size_t plants_ahead_ = 0;  // main thread only: the other ranks' counts, after the stop
};

// The cases a rank other than 0 holds: those rank 0 sent, received as they come (main thread only).
class WorkerQueue {
 public:
  explicit WorkerQueue(const WorkerPrefetch& prefetch) : prefetch_(prefetch) {}

  // The next case to run, received slot and index; nullopt at rank 0's stop.
  std::optional<std::pair<std::size_t, std::size_t>> next() {
    if (held_.empty()) {
      MPI_Status status;
      unsigned long long index = 0;
      check(MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "receive");
      if (status.MPI_TAG == kTagStop) return std::nullopt;
      hold(static_cast<std::size_t>(index));
    }
    const std::size_t index = held_.front();
    held_.pop_front();
    return std::make_pair(started_++, index);
  }

  // While this rank waits for a design: takes the cases that came, simulates one held case's plant ahead,
  // or asks rank 0 for one more case; false when there is nothing to do but wait.
  bool workWhileWaiting() {
    for (int flag = 1; flag;) {
      MPI_Status status;
      check(MPI_Iprobe(0, kTagWork, MPI_COMM_WORLD, &flag, &status), "probe");
      if (!flag) break;
      unsigned long long index = 0;
      check(MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "receive");
      hold(static_cast<std::size_t>(index));
    }
    if (prefetch_.prefetch && prefetch_.prefetch()) return true;
    if (prefetch_.prefetch && !asked_ && held_.size() < WorkerPrefetch::kLentCases) {
      check(MPI_Send(nullptr, 0, MPI_CHAR, 0, kTagMoreWork, MPI_COMM_WORLD), "send");
      asked_ = true;  // until a case comes (rank 0 may have none left: then it does not answer)
    }
    return false;
  }

  void starting(std::size_t slot) const {
    if (prefetch_.starting) prefetch_.starting(slot);
  }

 private:
  void hold(std::size_t index) {
    held_.push_back(index);
    asked_ = false;
    if (prefetch_.received) prefetch_.received(index);
  }

  const WorkerPrefetch& prefetch_;
  std::deque<std::size_t> held_;
  std::size_t started_ = 0;
  bool asked_ = false;  // a kTagMoreWork is unanswered
};

// A rank other than 0: asks rank 0 for each design it needs.
class WorkerExchange final : public DesignExchange {
 public:
  explicit WorkerExchange(WorkerQueue& queue) : queue_(queue) {}

  std::optional<SharedDesign> fetch(const std::string& key) override {
    send(key, 0, kTagDesignAsk);
    // The reply can take as long as the design rank 0 or another rank is making: work meanwhile, or poll
    // without spinning a core (Open MPI's blocking probe busy-waits), at a millisecond's latency.
    MPI_Status status;
    for (int flag = 0;;) {
      check(MPI_Iprobe(0, kTagDesignReply, MPI_COMM_WORLD, &flag, &status), "probe");
      if (flag) break;
      if (!queue_.workWhileWaiting()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const std::string reply = receive(status);
    if (reply == kMakeItReply) return std::nullopt;
    return readDesign(reply, 0);
  }

  void publish(const std::string& key, const SharedDesign& design) override {
    std::string message;
    putField(message, key);
    send(message + designMessage(design), 0, kTagDesignMade);
  }

 private:
  WorkerQueue& queue_;
};

// Sets a cache's exchange for a scope.
struct ExchangeScope {
  ExchangeScope(DesignCache& designs, DesignExchange& exchange) : designs_(designs) { designs_.setExchange(&exchange); }
  ~ExchangeScope() { designs_.setExchange(nullptr); }
  ExchangeScope(const ExchangeScope&) = delete;
  ExchangeScope& operator=(const ExchangeScope&) = delete;
  DesignCache& designs_;
};

}  // namespace

MpiSession::MpiSession() {
  if (!mpiLauncherPresent()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    // Only the main thread calls MPI (FUNNELED): the other ranks run their cases, and the design requests
    // in them, on that thread; rank 0 runs its own cases on a second thread that never calls MPI (Master).
    const auto start = std::chrono::steady_clock::now();
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "init");
    init_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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

MpiRunCounts mpiMaster(const MpiWorld& world, const std::vector<std::size_t>& todo, const RunCase& run, const StoreCase& store,
                       DesignCache& designs) {
  Master master(world, todo, store);
  const ExchangeScope scope(designs, master);
  master.run(run);
  return MpiRunCounts{master.madeByRank(), master.plantsAhead()};
}

void mpiWorker(const RunCase& run, DesignCache& designs, const WorkerPrefetch& prefetch) {
  WorkerQueue queue(prefetch);
  WorkerExchange exchange(queue);
  const ExchangeScope scope(designs, exchange);
  while (const auto next = queue.next()) {
    const auto [slot, index] = *next;
    queue.starting(slot);
    sendRecord(index, run(index));
  }
  const unsigned long long ahead = prefetch.used ? prefetch.used() : 0;
  check(MPI_Send(&ahead, 1, MPI_UNSIGNED_LONG_LONG, 0, kTagWorkerDone, MPI_COMM_WORLD), "send");
}

void mpiAbort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);  // MPI_Abort does not return; this is for the compiler
}

#else  // no MPI in this build

MpiSession::MpiSession() {}
MpiSession::~MpiSession() {}
MpiRunCounts mpiMaster(const MpiWorld&, const std::vector<std::size_t>&, const RunCase&, const StoreCase&, DesignCache&) {
  throw std::logic_error("mpiMaster: built without MPI");
}
void mpiWorker(const RunCase&, DesignCache&, const WorkerPrefetch&) { throw std::logic_error("mpiWorker: built without MPI"); }
void mpiAbort(int code) { std::exit(code); }

#endif

}  // namespace lpvfe::campaign::detail
