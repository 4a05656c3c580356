// `wcsph compare REF.png NEW.png [--diff DIFF.png] [--threshold T] [--fail-percent P]
//  [--hard-fail H] [--json]`: compares a rendered frame against a baseline (and its
// alternates REF_1.png, REF_2.png, ...) with render::compare_images.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "render/compare.h"

namespace wcsph::scenes {

struct CompareArgs {
  std::string reference, candidate, diff_path;
  render::CompareOptions options;
  bool json = false;
};

// Positional REF NEW, --diff, --threshold, --fail-percent, --hard-fail, --json.
void add_compare_options(CLI::App& subcommand, CompareArgs& args);

// Prints mean, max, PSNR and the failing share per baseline (or one JSON object on `out` with
// --json) and the verdict; writes the difference image of the matched (or closest) baseline to
// diff_path when set. Errors go to `err`. Returns 0 when any baseline matches, 1 when all differ,
// 2 on bad input (option out of range, missing file, not a PNG or corrupt, different sizes, diff
// not writable).
int run_compare(const CompareArgs& args, std::ostream& out, std::ostream& err);

}  // namespace wcsph::scenes
