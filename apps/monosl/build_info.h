#pragma once

namespace monosl::cli {

// The git commit the program was built from ("41b9582c1f2e", "… with
// changes" when the tree had uncommitted changes, or "unknown").
extern const char* const kGitCommit;

}  // namespace monosl::cli
