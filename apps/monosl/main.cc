// monosl: one command line program, a table of subcommands.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include "build_info.h"
#include "cli_util.h"
#include "monosl/core/build_parts.h"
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
    {monosl::cli::AddCameraCommand},
    {monosl::cli::AddServeCommand},
};

constexpr int kBadInput = 2;

// `monosl --version`: the version, the git commit, and which optional parts
// this build has and why the others are not in it.
std::string VersionText() {
  std::string with, without;
  for (const monosl::build::Part& part : monosl::build::kParts) {
    if (part.built) {
      with += (with.empty() ? "" : ", ") + std::string(part.title);
    } else {
      without += (without.empty() ? "" : ", ") + std::string(part.title) + " (" + part.why_not + ")";
    }
  }
  return std::string("monosl ") + monosl::kVersion + " (commit " + monosl::cli::kGitCommit + ")\n" +
         "built with: " + (with.empty() ? "none of the optional parts" : with) + "\n" +
         "built without: " + (without.empty() ? "nothing left out" : without);
}

int BadInput(const std::string& message) {
  std::cerr << "monosl: error: " << message << "\n";
  return kBadInput;
}

// "unknown command …" for the first word that should have been a
// (sub)command but is none, naming the commands of its level; "" if none.
std::string UnknownCommand(const CLI::App& app, int argc, char** argv) {
  const CLI::App* level = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";
    const auto subcommands = level->get_subcommands([](const CLI::App*) { return true; });
    if (subcommands.empty() || level->get_require_subcommand_min() == 0) return "";  // a positional, not a command
    const CLI::App* next = nullptr;
    std::string names;
    for (const CLI::App* s : subcommands) {
      next = s->get_name() == word ? s : next;
      names += (names.empty() ? "" : ", ") + s->get_name();
    }
    if (!next) return "unknown command '" + word + "'; the commands are " + names + " (monosl --help)";
    level = next;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"monosl — 3D measurement with one camera and a (multi-)line laser"};
  app.set_version_flag("--version", VersionText());
  app.require_subcommand(1);
  for (const CommandEntry& command : kCommands) command.add(app);

  // One line on stderr for the user: the libraries' own logging stays quiet.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string unknown = UnknownCommand(app, argc, argv);
    return BadInput(unknown.empty() ? e.what() : unknown);
  } catch (const monosl::Error& e) {
    return BadInput(e.what());
  } catch (const cv::Exception& e) {
    return BadInput(e.err);
  } catch (const std::filesystem::filesystem_error& e) {
    return BadInput(e.path1().string() + ": " + e.code().message());
  } catch (const nlohmann::json::exception& e) {
    return BadInput(std::string("a JSON file holds a value of the wrong kind (") + e.what() + ")");
  } catch (const std::bad_alloc&) {
    return BadInput("out of memory: the input asks for more than this machine has");
  } catch (const std::exception& e) {
    std::cerr << "monosl: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
