#include "monosl/core/file_checks.h"

#include <filesystem>
#include <system_error>

#include "monosl/core/error.h"

namespace monosl {
namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kMaxIndent = 256;

}  // namespace

void RequireInputFile(const std::string& path, const std::string& what, uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory) throw Error(path + ": cannot read the " + what + " (" + error.message() + ")");
  if (!fs::exists(status)) throw Error(path + ": cannot read the " + what + ": the file does not exist");
  if (fs::is_directory(status)) throw Error(path + ": is a folder; give the " + what + " as a file");
  if (!fs::is_regular_file(status)) throw Error(path + ": is not a regular file (a pipe or a device?); give the " + what + " as a file");
  const uintmax_t size = fs::file_size(path, error);
  if (error) throw Error(path + ": cannot read the " + what + " (" + error.message() + ")");
  if (size > max_bytes) {
    throw Error(path + ": the file is " + std::to_string(size >> 20) + " MB, more than a " + what + " can be (" +
                std::to_string(max_bytes >> 20) + " MB)");
  }
}

void RequireShallowText(const std::string& text, const std::string& where) {
  int depth = 0;
  size_t indent = 0;
  bool line_start = true;
  char quote = 0;
  for (char c : text) {
    if (c == '\n') {
      line_start = true;
      indent = 0;
      continue;
    }
    if (line_start && c == ' ') {
      if (++indent > kMaxIndent) throw Error(where + ": nested more than " + std::to_string(kMaxIndent) + " columns deep");
      continue;
    }
    line_start = false;
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') quote = c;
    if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) throw Error(where + ": nested more than " + std::to_string(kMaxDepth) + " levels deep");
    }
    if ((c == ']' || c == '}') && depth > 0) --depth;
  }
}

void RequireOutputPath(const std::string& output, const std::vector<std::string>& inputs, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code error;
  for (const std::string& input : inputs) {
    if (fs::exists(output, error) && fs::equivalent(output, input, error)) {
      throw Error(option + " " + output + " is one of the inputs; it would be overwritten — write elsewhere");
    }
  }
  if (fs::is_directory(output, error)) throw Error(option + " " + output + " is a folder; give a file name");
  const fs::path folder = fs::path(output).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, error)) throw Error(option + " " + output + ": the folder " + folder.string() + " does not exist");
}

void PrepareOutputFolder(const std::string& folder, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(folder, error) && !fs::is_directory(folder, error)) throw Error(option + " " + folder + " is a file, not a folder");
  fs::create_directories(folder, error);
  if (error) throw Error(option + " " + folder + ": cannot make the folder (" + error.message() + ")");
}

}  // namespace monosl
