// dor: dynamic object removal for pairs of LiDAR frames, on the command line.
#include <iostream>

#include "Commands.hpp"

int main(int argc, char** argv) {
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
  }
  return 0;
}
