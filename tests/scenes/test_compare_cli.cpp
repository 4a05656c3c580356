// `wcsph compare`: scenes::run_compare / add_compare_options directly, and through the wcsph
// binary (exit codes and JSON as a CI step sees them).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "render/image.h"
#include "scenes/compare_command.h"

namespace wcsph::scenes {
namespace {
namespace fs = std::filesystem;
using render::Image8;

Image8 noise(int w = 64, int h = 36, std::uint32_t seed = 7u) {
  Image8 image(w, h);
  std::uint32_t s = seed;
  for (auto& v : image.rgb) {
    s = s * 1664525u + 1013904223u;
    v = static_cast<std::uint8_t>(s >> 24);
  }
  return image;
}

Image8 shift_right(const Image8& in) {
  Image8 out(in.width, in.height);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y)[c] = in.at(x > 0 ? x - 1 : 0, y)[c];
  return out;
}

struct Outcome {
  int code;
  std::string out, err;
};

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(WCSPH_TEST_WORK_DIR) / "compare_cli" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string png(const std::string& name, const Image8& image) const {
    render::write_png(path(name), image);
    return path(name);
  }
  Outcome run(CompareArgs args) const {
    std::ostringstream out, err;
    const int code = run_compare(args, out, err);
    return {code, out.str(), err.str()};
  }
  static CompareArgs args(const std::string& ref, const std::string& cand) {
    CompareArgs a;
    a.reference = ref;
    a.candidate = cand;
    return a;
  }
  fs::path dir_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(CompareCli, IdenticalPassesWithInfinitePsnr) {
  const Image8 a = noise();
  const Outcome r = run(args(png("ref.png", a), png("new.png", a)));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "PSNR inf")) << r.out;
  EXPECT_TRUE(contains(r.out, "PASS")) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(CompareCli, ShiftedImageDiffersWithExitOne) {
  const Image8 a = noise();
  const Outcome r = run(args(png("ref.png", a), png("new.png", shift_right(a))));
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "FAIL")) << r.out;
  EXPECT_TRUE(contains(r.out, "mean ") && contains(r.out, "max ") && contains(r.out, "PSNR ") &&
              contains(r.out, "failing "))
      << r.out;
}

TEST_F(CompareCli, DifferentSizesExitTwoNamingBothFiles) {
  const std::string ref = png("ref.png", noise(64, 36)), cand = png("new.png", noise(64, 37));
  const Outcome r = run(args(ref, cand));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, ref) && contains(r.err, cand) && contains(r.err, "64x36") &&
              contains(r.err, "64x37"))
      << r.err;
}

TEST_F(CompareCli, CorruptOrNonPngExitsTwoNamingTheFile) {
  const std::string good = png("good.png", noise());
  // truncated PNG: valid signature and header, data cut off
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 200u);
  const std::string truncated = path("truncated.png");
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string text = path("text.png");
  std::ofstream(text) << "not an image\n";
  for (const std::string& bad : {truncated, text}) {
    const Outcome as_candidate = run(args(good, bad));
    EXPECT_EQ(as_candidate.code, 2) << bad;
    EXPECT_TRUE(contains(as_candidate.err, bad)) << as_candidate.err;
    const Outcome as_reference = run(args(bad, good));
    EXPECT_EQ(as_reference.code, 2) << bad;
    EXPECT_TRUE(contains(as_reference.err, bad)) << as_reference.err;
  }
}

TEST_F(CompareCli, MissingFileExitsTwoNamingIt) {
  const std::string good = png("good.png", noise());
  const Outcome no_candidate = run(args(good, path("absent.png")));
  EXPECT_EQ(no_candidate.code, 2);
  EXPECT_TRUE(contains(no_candidate.err, path("absent.png"))) << no_candidate.err;
  const Outcome no_reference = run(args(path("absent_ref.png"), good));
  EXPECT_EQ(no_reference.code, 2);
  EXPECT_TRUE(contains(no_reference.err, path("absent_ref.png"))) << no_reference.err;
}

TEST_F(CompareCli, AlternateBaselineMatches) {
  const Image8 a = noise(), b = shift_right(a);
  const std::string ref = png("ref.png", a);
  png("ref_1.png", noise(64, 36, 99));
  const std::string alt = png("ref_2.png", b);
  const std::string cand = png("new.png", b);
  const Outcome r = run(args(ref, cand));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "matches " + alt)) << r.out;

  CompareArgs j = args(ref, cand);
  j.json = true;
  const nlohmann::json parsed = nlohmann::json::parse(run(j).out);
  EXPECT_EQ(parsed.at("matched"), alt);
  EXPECT_EQ(parsed.at("baselines").size(), 3u);
  EXPECT_FALSE(parsed.at("baselines")[0].at("pass").get<bool>());
  EXPECT_TRUE(parsed.at("baselines")[2].at("pass").get<bool>());

  // without the matching alternate it differs, and reports the closest one
  fs::remove(alt);
  const Outcome r2 = run(args(ref, cand));
  EXPECT_EQ(r2.code, 1);
  EXPECT_TRUE(contains(r2.out, "every baseline")) << r2.out;
}

TEST_F(CompareCli, AlternateBaselineOfAnotherSizeIsBadInput) {
  const Image8 a = noise();
  const std::string ref = png("ref.png", a);
  const std::string alt = png("ref_1.png", noise(32, 18));
  const Outcome r = run(args(ref, png("new.png", a)));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, alt)) << r.err;
}

TEST_F(CompareCli, JsonOutputParsesAndHasTheFields) {
  const Image8 a = noise();
  Image8 b = a;
  b.at(3, 4)[0] ^= 0x80;  // one very different pixel: hard fail
  CompareArgs j = args(png("ref.png", a), png("new.png", b));
  j.json = true;
  j.diff_path = path("diff.png");
  const Outcome r = run(j);
  EXPECT_EQ(r.code, 1);
  const nlohmann::json p = nlohmann::json::parse(r.out);
  EXPECT_EQ(p.at("result"), "differ");
  EXPECT_EQ(p.at("exit_code"), 1);
  EXPECT_FALSE(p.at("pass").get<bool>());
  EXPECT_TRUE(p.at("matched").is_null());
  EXPECT_EQ(p.at("closest"), j.reference);
  EXPECT_EQ(p.at("failing_pixels"), 1);
  EXPECT_EQ(p.at("pixels"), 64 * 36);
  EXPECT_DOUBLE_EQ(p.at("max_error").get<double>(), 128.0 / 255.0);
  EXPECT_DOUBLE_EQ(p.at("mean_error").get<double>(), 128.0 / 255.0 / (64 * 36));
  EXPECT_DOUBLE_EQ(p.at("failing_percent").get<double>(), 100.0 / (64 * 36));
  EXPECT_TRUE(p.at("psnr_db").is_number());
  EXPECT_EQ(p.at("diff"), j.diff_path);
  EXPECT_EQ(p.at("width"), 64);
  EXPECT_EQ(p.at("height"), 36);
  EXPECT_DOUBLE_EQ(p.at("options").at("threshold").get<double>(), 0.016);
  EXPECT_DOUBLE_EQ(p.at("options").at("fail_percent").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p.at("options").at("hard_fail").get<double>(), 0.3);

  // identical: PSNR is infinite, which JSON spells null (+ "identical": true)
  j.candidate = j.reference;
  const nlohmann::json same = nlohmann::json::parse(run(j).out);
  EXPECT_EQ(same.at("result"), "pass");
  EXPECT_TRUE(same.at("psnr_db").is_null());
  EXPECT_TRUE(same.at("identical").get<bool>());

  // bad input is still one JSON object
  j.candidate = path("absent.png");
  const Outcome bad = run(j);
  EXPECT_EQ(bad.code, 2);
  const nlohmann::json err = nlohmann::json::parse(bad.out);
  EXPECT_EQ(err.at("result"), "error");
  EXPECT_TRUE(contains(err.at("error").get<std::string>(), j.candidate));
}

TEST_F(CompareCli, DiffImageIsWritten) {
  const Image8 a = noise();
  Image8 b = a;
  b.at(10, 20)[1] ^= 0x80;
  CompareArgs d = args(png("ref.png", a), png("new.png", b));
  d.diff_path = path("sub/dir/diff.png");  // parent folders are created
  const Outcome r = run(d);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.out, d.diff_path)) << r.out;
  const Image8 diff = render::read_png(d.diff_path);
  ASSERT_EQ(diff.width, 64);
  ASSERT_EQ(diff.height, 36);
  const std::uint8_t* p = diff.at(10, 20);
  EXPECT_TRUE(p[0] == 255 && p[1] == 0 && p[2] == 255);  // above hard-fail: magenta
  const std::uint8_t* q = diff.at(11, 20);
  EXPECT_TRUE(q[0] == q[1] && q[1] == q[2]);  // unchanged: grey
  EXPECT_FALSE(fs::exists(d.diff_path + ".tmp"));

  // an unwritable diff path is bad input
  d.diff_path = path("new.png") + "/diff.png";  // a file as parent folder
  EXPECT_EQ(run(d).code, 2);
}

TEST_F(CompareCli, OutOfRangeOptionsExitTwo) {
  const Image8 a = noise();
  const CompareArgs base = args(png("ref.png", a), png("new.png", a));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double threshold, fail_percent, hard_fail;
    const char* name;
  };
  for (const Case& c : {Case{1.5, 1, 0.3, "--threshold"}, Case{-0.01, 1, 0.3, "--threshold"},
                        Case{nan, 1, 0.3, "--threshold"}, Case{0.016, 100.5, 0.3, "--fail-percent"},
                        Case{0.016, -1, 0.3, "--fail-percent"}, Case{0.016, 1, 1.01, "--hard-fail"},
                        Case{0.016, 1, nan, "--hard-fail"}}) {
    CompareArgs o = base;
    o.options = {c.threshold, c.fail_percent, c.hard_fail};
    const Outcome r = run(o);
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_TRUE(contains(r.err, c.name)) << r.err;
  }
  CompareArgs edges = base;
  edges.options = {0.0, 100.0, 1.0};
  EXPECT_EQ(run(edges).code, 0);
}

TEST(CompareOptions, ParsesTheCommandLine) {
  CLI::App app("wcsph");
  CompareArgs a;
  add_compare_options(*app.add_subcommand("compare"), a);
  std::vector<std::string> argv = {"compare", "ref.png",     "new.png", "--diff",
                                   "d.png",   "--threshold", "0.05",    "--fail-percent",
                                   "2.5",     "--hard-fail", "0.5",     "--json"};
  std::reverse(argv.begin(), argv.end());  // CLI11 takes the vector last argument first
  app.parse(argv);
  EXPECT_EQ(a.reference, "ref.png");
  EXPECT_EQ(a.candidate, "new.png");
  EXPECT_EQ(a.diff_path, "d.png");
  EXPECT_DOUBLE_EQ(a.options.threshold, 0.05);
  EXPECT_DOUBLE_EQ(a.options.fail_percent, 2.5);
  EXPECT_DOUBLE_EQ(a.options.hard_fail, 0.5);
  EXPECT_TRUE(a.json);
}

TEST(CompareOptions, DefaultsAndErrors) {
  {
    CLI::App app("wcsph");
    CompareArgs a;
    add_compare_options(*app.add_subcommand("compare"), a);
    app.parse("compare r.png n.png");
    EXPECT_DOUBLE_EQ(a.options.threshold, 0.016);
    EXPECT_DOUBLE_EQ(a.options.fail_percent, 1.0);
    EXPECT_DOUBLE_EQ(a.options.hard_fail, 0.3);
    EXPECT_FALSE(a.json);
    EXPECT_TRUE(a.diff_path.empty());
  }
  for (const char* line :
       {"compare r.png", "compare r.png n.png --threshold 2",
        "compare r.png n.png --fail-percent 101", "compare r.png n.png --hard-fail -1",
        "compare r.png n.png --threshold x"}) {
    CLI::App app("wcsph");
    CompareArgs a;
    add_compare_options(*app.add_subcommand("compare"), a);
    EXPECT_THROW(app.parse(line), CLI::ParseError) << line;
  }
}

// --- the wcsph binary -------------------------------------------------------------------------

Outcome run_binary(const std::vector<std::string>& arguments, const fs::path& capture_dir) {
  const std::string out_file = (capture_dir / "stdout.txt").string();
  const std::string err_file = (capture_dir / "stderr.txt").string();
  std::vector<std::string> argv_storage = {WCSPH_BINARY};
  argv_storage.insert(argv_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& s : argv_storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out_file), slurp(err_file)};
}

class CompareBinary : public CompareCli {
 protected:
  Outcome bin(const std::vector<std::string>& arguments) const {
    return run_binary(arguments, dir_);
  }
};

TEST_F(CompareBinary, ExitCodesAndJson) {
  const Image8 a = noise();
  const std::string ref = png("ref.png", a), same = png("same.png", a);
  const std::string shifted = png("shifted.png", shift_right(a));
  const std::string other_size = png("small.png", noise(32, 18));
  const std::string text = path("text.png");
  std::ofstream(text) << "not an image\n";

  EXPECT_EQ(bin({"compare", ref, same}).code, 0);
  const Outcome differ = bin({"compare", ref, shifted, "--diff", path("diff.png")});
  EXPECT_EQ(differ.code, 1) << differ.out << differ.err;
  EXPECT_EQ(render::read_png(path("diff.png")).width, a.width);
  const Outcome sizes = bin({"compare", ref, other_size});
  EXPECT_EQ(sizes.code, 2);
  EXPECT_TRUE(contains(sizes.err, other_size)) << sizes.err;
  const Outcome corrupt = bin({"compare", ref, text});
  EXPECT_EQ(corrupt.code, 2);
  EXPECT_TRUE(contains(corrupt.err, text)) << corrupt.err;
  EXPECT_EQ(bin({"compare", ref, path("absent.png")}).code, 2);
  EXPECT_EQ(bin({"compare", ref, same, "--threshold", "2"}).code, 2);  // usage error

  const Outcome json = bin({"compare", ref, shifted, "--json", "--threshold", "0.5",
                            "--fail-percent", "100", "--hard-fail", "1"});
  EXPECT_EQ(json.code, 0) << json.out << json.err;  // everything tolerated
  const nlohmann::json p = nlohmann::json::parse(json.out);
  EXPECT_EQ(p.at("result"), "pass");
  EXPECT_EQ(p.at("matched"), ref);
  EXPECT_DOUBLE_EQ(p.at("options").at("threshold").get<double>(), 0.5);
}

}  // namespace
}  // namespace wcsph::scenes
