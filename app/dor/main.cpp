// dor: dynamic object removal for pairs of LiDAR frames, on the command line.
#include <pcl/console/print.h>

#include <csignal>
#include <iostream>

#include "Commands.hpp"
#include "Interrupt.hpp"

int main(int argc, char** argv) {
  watchInterrupts();
  // PCL's console messages (RANSAC's "sample points too similar") are not the user's business;
  // DOR reports problems itself.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  CLI::App app{"DOR: removes moving objects from a pair of LiDAR frames"};
  app.require_subcommand(1);
  addRunCommand(app);
  addCleanCommand(app);
  addEvalCommand(app);
  addParamsCommand(app);
#ifdef DOR_HAVE_DEMO
  addDemoCommand(app);
  addMatrixCommand(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dor: " << e.what() << "\n";
    return 2;
  } catch (const dor::Cancelled&) {
    const int sig = interruptSignal();
    std::cerr << "dor: interrupted by " << (sig == SIGINT ? "SIGINT" : "SIGTERM")
              << "; earlier outputs are as they were\n";
    return 128 + sig;
  }
  return 0;
}
