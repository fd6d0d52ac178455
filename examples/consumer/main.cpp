// lpvfe_consumer GAINS LOG.csv OUT.csv: the run-time LPV observer of an installed lpvfe on a logged drive.
// Loads and checks the gains file (a design from `lpvfe design`), runs the estimator over the log sample by
// sample in constant memory (workflow/estimate.h: the same code as `lpvfe estimate`), writes the log's
// columns with alpha_hat_lpv (the estimated loss of effectiveness, 1 = healthy) to OUT.csv and prints the
// final estimate. Exit codes as the CLI's: 2 for bad input, 1 for another failure.
#include <exception>
#include <iostream>
#include <string>

#include "lpvfe/error.h"
#include "lpvfe/workflow/estimate.h"
#include "lpvfe/workflow/gains_loading.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: lpvfe_consumer GAINS LOG.csv OUT.csv\n";
    return 2;
  }
  try {
    const lpvfe::io::GainsFile gains = lpvfe::workflow::loadGains(argv[1], false, "lpvfe_consumer", std::cerr);
    lpvfe::workflow::EstimateOptions options;
    options.data = argv[2];
    options.output = argv[3];
    options.estimators = {"lpv"};
    const lpvfe::workflow::EstimateResult result = lpvfe::workflow::estimate(gains, options, std::cerr);
    for (const auto& estimator : result.run.estimators) {
      std::cout << "alpha_hat_" << estimator.label << " at the end of " << argv[2] << ": " << estimator.alpha_hat_end
                << " (" << result.run.report.rows << " samples; written to " << result.output << ")\n";
    }
    return 0;
  } catch (const lpvfe::InputError& error) {
    std::cerr << "lpvfe_consumer: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "lpvfe_consumer: " << error.what() << "\n";
    return 1;
  }
}
