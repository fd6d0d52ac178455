// DesignCache with an exchange (src/campaign/design_exchange.h, what the MPI ranks share their designs
// through), against a scripted exchange: a design that another rank reports failed is this rank's error
// too, without a local solve; an exchange that itself fails (MPI) becomes the design's error instead of
// leaving the entry unfinished, so the next case of that design gets the error and does not wait forever.
#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/design_exchange.h"
#include "lpvfe/campaign/campaign_runner.h"
#include "lpvfe/lpv/augmented_model.h"

namespace lpvfe::campaign {
namespace {

class ScriptedExchange final : public detail::DesignExchange {
 public:
  enum class Answer { kFailedElsewhere, kThrow };
  explicit ScriptedExchange(Answer answer) : answer_(answer) {}
  std::optional<detail::SharedDesign> fetch(const std::string& key) override {
    fetched.push_back(key);
    if (answer_ == Answer::kThrow) throw std::runtime_error("MPI: probe failed");
    return detail::SharedDesign{"", "observer synthesis: the other rank's message"};
  }
  void publish(const std::string& key, const detail::SharedDesign&) override { published.push_back(key); }
  std::vector<std::string> fetched, published;

 private:
  Answer answer_;
};

std::string errorOf(DesignCache& cache) {
  const vehicle::VehicleParameters vehicle;
  try {
    (void)cache.get(vehicle, "soben-car", lpv::sineRoadModel(2 * M_PI * 6.0), 0.001, lpv::SynthesisSettings{});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(DesignCacheExchange, ADesignThatFailedOnAnotherRankFailsHereWithItsMessage) {
  DesignCache cache;
  ScriptedExchange exchange(ScriptedExchange::Answer::kFailedElsewhere);
  cache.setExchange(&exchange);
  EXPECT_EQ(errorOf(cache), "observer synthesis: the other rank's message");
  EXPECT_EQ(errorOf(cache), "observer synthesis: the other rank's message");  // the same entry, asked once
  EXPECT_EQ(exchange.fetched.size(), 1u);
  EXPECT_TRUE(exchange.published.empty()) << "nothing was made here";
  EXPECT_EQ(cache.designs(), 1u);
  cache.setExchange(nullptr);
}

TEST(DesignCacheExchange, AFailingExchangeBecomesTheDesignsErrorAndNobodyWaitsForever) {
  DesignCache cache;
  ScriptedExchange exchange(ScriptedExchange::Answer::kThrow);
  cache.setExchange(&exchange);
  EXPECT_EQ(errorOf(cache), "MPI: probe failed");
  EXPECT_EQ(errorOf(cache), "MPI: probe failed");  // returns: the entry was finished with the error
  EXPECT_EQ(exchange.fetched.size(), 1u);
  cache.setExchange(nullptr);
}

}  // namespace
}  // namespace lpvfe::campaign
