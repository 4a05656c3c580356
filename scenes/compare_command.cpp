#include "scenes/compare_command.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "render/image.h"

namespace wcsph::scenes {

namespace {
using render::CompareOptions;
using render::CompareResult;
using render::Image8;

struct Baseline {
  std::string path;
  CompareResult result;
};

std::string fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

std::string psnr_text(double psnr) {
  return std::isinf(psnr) ? std::string("inf") : fmt("%.2f", psnr) + " dB";
}

std::string size_text(const Image8& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

// Empty when valid; NaN fails every range.
std::string validate(const CompareOptions& o) {
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!in(o.threshold, 0.0, 1.0))
    return "--threshold must be in [0, 1], got " + fmt("%g", o.threshold);
  if (!in(o.fail_percent, 0.0, 100.0))
    return "--fail-percent must be in [0, 100], got " + fmt("%g", o.fail_percent);
  if (!in(o.hard_fail, 0.0, 1.0))
    return "--hard-fail must be in [0, 1], got " + fmt("%g", o.hard_fail);
  return {};
}

nlohmann::json psnr_json(double psnr) {
  return std::isinf(psnr) ? nlohmann::json(nullptr) : nlohmann::json(psnr);
}

nlohmann::json stats_json(const CompareResult& r) {
  return {{"pass", r.pass},
          {"mean_error", r.mean_error},
          {"max_error", r.max_error},
          {"psnr_db", psnr_json(r.psnr_db)},
          {"identical", std::isinf(r.psnr_db)},
          {"failing_percent", r.failing_percent},
          {"failing_pixels", r.failing_pixels},
          {"pixels", r.pixels}};
}

// Why a result does not pass, e.g. "3.20 % of pixels > 0.016 (limit 1 %); max 0.45 > hard-fail 0.3"
std::string why_not(const CompareResult& r, const CompareOptions& o) {
  std::string why;
  if (100.0 * static_cast<double>(r.failing_pixels) >
      o.fail_percent * static_cast<double>(r.pixels))
    why = fmt("%.2f", r.failing_percent) + " % of pixels > " + fmt("%g", o.threshold) + " (limit " +
          fmt("%g", o.fail_percent) + " %)";
  if (r.max_error > o.hard_fail)
    why += (why.empty() ? "" : "; ") + std::string("max ") + fmt("%.4f", r.max_error) +
           " > hard-fail " + fmt("%g", o.hard_fail);
  return why;
}

int fail_input(const CompareArgs& args, const std::string& message, std::ostream& out,
               std::ostream& err) {
  err << "wcsph compare: " << message << "\n";
  if (args.json)
    out << nlohmann::json{{"result", "error"}, {"exit_code", 2}, {"error", message}}.dump(
               2, ' ', false, nlohmann::json::error_handler_t::replace)
        << "\n";
  return 2;
}
}  // namespace

void add_compare_options(CLI::App& sub, CompareArgs& args) {
  sub.add_option("REF", args.reference,
                 "Baseline PNG; REF_1.png, REF_2.png, ... next to it are alternates, any may match")
      ->required();
  sub.add_option("NEW", args.candidate, "Candidate PNG to check")->required();
  sub.add_option("--diff", args.diff_path,
                 "Write the amplified difference image (against the matched or closest baseline)");
  sub.add_option("--threshold", args.options.threshold,
                 "Per-pixel error (max over channels of |a-b|/255) above which a pixel fails")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub.add_option("--fail-percent", args.options.fail_percent,
                 "Largest share of failing pixels, in %, that still passes")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  sub.add_option("--hard-fail", args.options.hard_fail,
                 "Any pixel whose error exceeds this fails the comparison")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub.add_flag("--json", args.json, "Print one JSON object instead of text");
}

namespace {

// The diff image may not overwrite an input: the same file under another name (a link, "./",
// "a/../") counts, so compare files, not strings. Empty when --diff names a new file.
std::string diff_overwrites_input(const CompareArgs& args, const std::vector<std::string>& paths) {
  if (args.diff_path.empty()) return {};
  std::vector<std::string> inputs = paths;
  inputs.push_back(args.candidate);
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (std::filesystem::equivalent(args.diff_path, input, ec))
      return "--diff " + args.diff_path + ": is the input " + input +
             "; name a new file for the difference image";
  }
  return {};
}

// First matching baseline wins (later ones are not compared); otherwise the closest (fewest
// failing pixels, then max error). Returns the index into `results`.
std::size_t choose_baseline(const std::vector<std::string>& paths,
                            const std::vector<Image8>& references, const Image8& candidate,
                            const CompareOptions& opt, std::vector<Baseline>& results,
                            std::optional<std::size_t>& matched) {
  for (std::size_t i = 0; i < paths.size() && !matched; ++i) {
    results.push_back({paths[i], render::compare_images(references[i], candidate, opt)});
    if (results.back().result.pass) matched = i;
  }
  std::size_t chosen = matched.value_or(0);
  if (!matched)
    for (std::size_t i = 1; i < results.size(); ++i) {
      const CompareResult &a = results[i].result, &b = results[chosen].result;
      if (a.failing_pixels < b.failing_pixels ||
          (a.failing_pixels == b.failing_pixels && a.max_error < b.max_error))
        chosen = i;
    }
  return chosen;
}

void write_json_report(const CompareArgs& args, const Image8& candidate,
                       const std::vector<Baseline>& results, const Baseline& best, bool matched,
                       int code, std::ostream& out) {
  const CompareOptions& opt = args.options;
  nlohmann::json j = stats_json(best.result);
  j["result"] = matched ? "pass" : "differ";
  j["exit_code"] = code;
  j["candidate"] = args.candidate;
  j["reference"] = args.reference;
  j["matched"] = matched ? nlohmann::json(best.path) : nlohmann::json(nullptr);
  j["closest"] = best.path;
  j["width"] = candidate.width;
  j["height"] = candidate.height;
  j["options"] = {{"threshold", opt.threshold},
                  {"fail_percent", opt.fail_percent},
                  {"hard_fail", opt.hard_fail}};
  j["diff"] = args.diff_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.diff_path);
  nlohmann::json list = nlohmann::json::array();
  for (const Baseline& b : results) {
    nlohmann::json entry = stats_json(b.result);
    entry["path"] = b.path;
    list.push_back(std::move(entry));
  }
  j["baselines"] = std::move(list);
  out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

void write_text_report(const CompareArgs& args, const Image8& candidate,
                       const std::vector<Baseline>& results, const Baseline& best, bool matched,
                       std::ostream& out) {
  const CompareOptions& opt = args.options;
  out << "candidate " << args.candidate << " (" << size_text(candidate) << ")\n";
  for (const Baseline& b : results) {
    const CompareResult& r = b.result;
    out << "baseline  " << b.path << ": mean " << fmt("%.6f", r.mean_error) << "  max "
        << fmt("%.4f", r.max_error) << "  PSNR " << psnr_text(r.psnr_db) << "  failing "
        << fmt("%.3f", r.failing_percent) << " % (" << r.failing_pixels << " of " << r.pixels
        << " px > " << fmt("%g", opt.threshold) << ")  -> "
        << (r.pass ? std::string("match") : "differs: " + why_not(r, opt)) << "\n";
  }
  if (matched)
    out << "PASS " << args.candidate << " matches " << best.path << "\n";
  else
    out << "FAIL " << args.candidate << " differs from "
        << (results.size() > 1 ? "every baseline (closest: " + best.path + ")" : best.path) << "\n";
  if (!args.diff_path.empty()) out << "diff      " << args.diff_path << "\n";
}

}  // namespace

int run_compare(const CompareArgs& args, std::ostream& out, std::ostream& err) {
  const CompareOptions& opt = args.options;
  if (const std::string problem = validate(opt); !problem.empty())
    return fail_input(args, problem, out, err);
  if (args.reference.empty() || args.candidate.empty())
    return fail_input(args, "needs a reference and a candidate PNG", out, err);

  // Bad input first, before any verdict: every baseline and the candidate must read, same size.
  const std::vector<std::string> paths = render::baseline_variants(args.reference);
  if (paths.empty()) {
    const std::filesystem::path ref(args.reference);
    return fail_input(args,
                      args.reference + ": no such baseline (nor " + ref.stem().string() + "_N" +
                          ref.extension().string() + "); to create it, copy " + args.candidate +
                          " there",
                      out, err);
  }
  if (const std::string problem = diff_overwrites_input(args, paths); !problem.empty())
    return fail_input(args, problem, out, err);
  Image8 candidate;
  std::vector<Image8> references;
  try {
    candidate = render::read_png(args.candidate);
    for (const std::string& path : paths) references.push_back(render::read_png(path));
  } catch (const std::exception& e) {
    return fail_input(args, e.what(), out, err);
  }
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (references[i].width != candidate.width || references[i].height != candidate.height)
      return fail_input(args,
                        paths[i] + ": baseline is " + size_text(references[i]) + " but " +
                            args.candidate + " is " + size_text(candidate),
                        out, err);

  std::vector<Baseline> results;
  std::optional<std::size_t> matched;
  const std::size_t chosen = choose_baseline(paths, references, candidate, opt, results, matched);
  const Baseline& best = results[chosen];

  if (!args.diff_path.empty()) {
    try {
      const std::filesystem::path parent = std::filesystem::path(args.diff_path).parent_path();
      std::error_code ec;
      if (!parent.empty()) std::filesystem::create_directories(parent, ec);
      render::write_png(args.diff_path, best.result.diff);
    } catch (const std::exception& e) {
      return fail_input(args, e.what(), out, err);
    }
  }

  const int code = matched ? 0 : 1;
  if (args.json)
    write_json_report(args, candidate, results, best, matched.has_value(), code, out);
  else
    write_text_report(args, candidate, results, best, matched.has_value(), out);
  return code;
}

}  // namespace wcsph::scenes
