// monosl: one command line program, a table of subcommands.
#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>
#include <iostream>

#include "cli_util.h"
#include "monosl/core/error.h"
#include "monosl/core/version.h"

namespace {

struct CommandEntry {
  void (*add)(CLI::App&);
};

// The subcommands, in the order `monosl --help` lists them.
const CommandEntry kCommands[] = {
    {monosl::cli::AddSensorCommand},
    {monosl::cli::AddTriangulateCommand},
    {monosl::cli::AddGapFlushCommand},
    {monosl::cli::AddSurfaceCommand},
    {monosl::cli::AddStripesCommand},
    {monosl::cli::AddSlipCommand},
    {monosl::cli::AddCirclesCommand},
    {monosl::cli::AddTrackCommand},
    {monosl::cli::AddCalibrateCommand},
    {monosl::cli::AddSimulateCommand},
};

constexpr int kBadInput = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"monosl — 3D measurement with one camera and a (multi-)line laser"};
  app.set_version_flag("--version", std::string("monosl ") + monosl::kVersion);
  app.require_subcommand(1);
  for (const CommandEntry& command : kCommands) command.add(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (const monosl::Error& e) {
    std::cerr << "monosl: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const cv::Exception& e) {
    std::cerr << "monosl: error: " << e.err << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "monosl: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
