// pgcd-run --html: the animated page of a run (pgcd/runtime/html_report.h), through the command line as a
// user writes it, and the recorder's choice of frames on its own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pgcd/runtime/html_report.h"
#include "pgcd/cli/run_simulator.h"

namespace pgcd::runtime {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pgcd-html-test-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Page {
  int status = -1;
  std::string out, err, html;
  nlohmann::json result;  // --json
  nlohmann::json data;    // the page's D
};

// The page's data: `var D = {...};` before the script's program.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "var D = ";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = html.find("};\n", a);
  if (b == std::string::npos) return nullptr;
  return nlohmann::json::parse(html.substr(a + open.size(), b + 1 - a - open.size()), nullptr, false);
}

Page run_html(const std::string& name, const std::string& model_path, std::vector<std::string> extra = {}) {
  const fs::path dir = temp_dir(name);
  const fs::path html = dir / "run.html";
  std::vector<std::string> args{model_path, "--json", "--html", html.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::ostringstream out, err;
  Page p;
  p.status = cli::run_simulator(args, out, err);
  p.out = out.str();
  p.err = err.str();
  if (!p.out.empty()) p.result = nlohmann::json::parse(p.out, nullptr, false);
  if (fs::exists(html)) p.html = read(html);
  p.data = page_data(p.html);
  fs::remove_all(dir);
  return p;
}

Page run_model_html(const std::string& name, const std::string& model, std::vector<std::string> extra = {}) {
  const fs::path dir = temp_dir(name + "-model");
  std::ofstream(dir / "model.pgcdm") << model;
  Page p = run_html(name, (dir / "model.pgcdm").string(), std::move(extra));
  fs::remove_all(dir);
  return p;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + what.size())) ++n;
  return n;
}

std::string fetch() { return std::string(PGCD_SOURCE_ROOT) + "/models/fetch/as-intended.pgcdm"; }

// The block and wall of simulator_test.cpp: the block meets the wall at t = 0.53.
const char* const kWall = R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; post x == t; }
}
process A : Block on world program { A0: Go(5); }
initial A { x = 0; }
obstacle wall = box(world, point(3, 0, 0.25), vector(0.1, 1, 0.25));
)";

// [min x, max x, min v, max v] of the polygons of a component's view (v: y in the top view, z in the side view).
std::array<double, 4> extent(const nlohmann::json& polygons) {
  std::array<double, 4> e{1e300, -1e300, 1e300, -1e300};
  for (const auto& p : polygons)
    for (std::size_t k = 0; k + 1 < p.size(); k += 2) {
      e[0] = std::min(e[0], p[k].get<double>());
      e[1] = std::max(e[1], p[k].get<double>());
      e[2] = std::min(e[2], p[k + 1].get<double>());
      e[3] = std::max(e[3], p[k + 1].get<double>());
    }
  return e;
}

int component_index(const nlohmann::json& data, const std::string& name) {
  for (std::size_t c = 0; c < data["comps"].size(); ++c)
    if (data["comps"][c]["n"] == name) return static_cast<int>(c);
  return -1;
}

TEST(HtmlReport, TheFetchPageIsSelfContainedAndHasOneFramePerSample) {
  const Page p = run_html("fetch", fetch());
  ASSERT_EQ(p.status, 0) << p.err;
  ASSERT_FALSE(p.html.empty()) << "no page written";
  EXPECT_EQ(p.html.rfind("<!DOCTYPE html>", 0), 0u);
  // Nothing fetched: no address, no external script, style, image or font.
  EXPECT_EQ(p.html.find("http://"), std::string::npos);
  EXPECT_EQ(p.html.find("https://"), std::string::npos);
  EXPECT_EQ(p.html.find("src="), std::string::npos);
  EXPECT_EQ(p.html.find("<link"), std::string::npos);
  EXPECT_EQ(p.html.find("url("), std::string::npos);
  EXPECT_NE(p.html.find("<canvas id=\"view\""), std::string::npos);
  EXPECT_NE(p.html.find("<input id=\"slider\" type=\"range\""), std::string::npos);
  EXPECT_NE(p.html.find("<button id=\"play\">play</button>"), std::string::npos);
  EXPECT_NE(p.html.find("<span id=\"time\">"), std::string::npos);
  // Every process (Fetch has no obstacle) in the legend and in the data.
  ASSERT_TRUE(p.data.is_object()) << "the page's data is no JSON object";
  for (const std::string name : {"A", "C"}) {
    EXPECT_NE(p.html.find("</span> " + name + " (own footprint)</td>"), std::string::npos) << name;
    EXPECT_GE(component_index(p.data, name), 0) << name;
  }
  EXPECT_EQ(p.data["comps"].size(), 2u);
  // One frame per sample (506 <= kMaxFrames), as the body says and the data has.
  const std::size_t samples = p.result["samples"].get<std::size_t>();
  EXPECT_EQ(samples, 506u);
  EXPECT_EQ(p.data["frames"].size(), samples);
  EXPECT_EQ(count(p.html, "{\"t\":"), samples);
  EXPECT_NE(p.html.find("data-frames=\"" + std::to_string(samples) + "\""), std::string::npos);
  EXPECT_TRUE(p.data["viol"].empty());
  // The cart (C) drives from x = 0 to 2 and back: its top view moves by 2 m.
  const int c = component_index(p.data, "C");
  ASSERT_GE(c, 0);
  double lo = 1e300, hi = -1e300;
  nlohmann::json last;
  for (const auto& f : p.data["frames"]) {
    if (f["p"][c] != 0) last = f["p"][c];
    ASSERT_TRUE(last.is_array());
    const auto e = extent(last[0]);
    lo = std::min(lo, e[0]);
    hi = std::max(hi, e[0]);
  }
  EXPECT_NEAR(hi - lo, 2.0, 1e-3);
  EXPECT_LT(p.html.size(), 600000u) << "the page grew";
}

TEST(HtmlReport, CoordinatesHaveAtMostFourDecimals) {
  const Page p = run_html("decimals", fetch(), {"--until", "1.5"});
  ASSERT_EQ(p.status, 0) << p.err;
  const std::size_t a = p.html.find("\"frames\":[");
  ASSERT_NE(a, std::string::npos);
  const std::string frames = p.html.substr(a, p.html.find("]};\n", a) - a);
  EXPECT_FALSE(std::regex_search(frames, std::regex("[0-9]\\.[0-9]{5}"))) << "a coordinate with more than 4 decimals";
  EXPECT_TRUE(std::regex_search(frames, std::regex("[0-9]\\.[0-9]{4}"))) << "no coordinate rounded to 4 decimals";
}

TEST(HtmlReport, AWallCollisionIsInThePageAtItsFrame) {
  const Page p = run_model_html("wall", kWall);
  ASSERT_EQ(p.status, 1) << p.out << p.err;
  ASSERT_TRUE(p.data.is_object());
  EXPECT_NE(p.html.find("</span> obstacle wall</td>"), std::string::npos);
  EXPECT_NE(p.html.find("</span> A (own footprint)</td>"), std::string::npos);
  ASSERT_EQ(p.data["viol"].size(), 1u) << p.data["viol"];
  const auto& v = p.data["viol"][0];
  EXPECT_EQ(v["check"], "collision");
  EXPECT_EQ(v["comps"], (std::vector<std::string>{"A", "wall"}));
  const std::string message = p.result["violations"][0]["message"];
  EXPECT_EQ(v["msg"], message);
  EXPECT_EQ(message.rfind("A and obstacle wall ", 0), 0u) << message;  // touch (the first sample there) or overlap
  // The violation's line in the page's list, with its time.
  EXPECT_NE(p.html.find("<li data-k=\"0\">t=" + p.result["violations"][0]["time"].get<std::string>() + ": collision: " + message + "</li>"),
            std::string::npos);
  // Its frame is the sample at its time, where the block reaches the wall (x + 0.25 >= 2.9).
  const std::size_t f = v["f"].get<std::size_t>();
  ASSERT_LT(f, p.data["frames"].size());
  EXPECT_NEAR(p.data["frames"][f]["t"].get<double>(), p.result["violations"][0]["t"].get<double>(), 1e-4);
  EXPECT_NEAR(v["t"].get<double>(), 0.53, 0.011);
  const int a = component_index(p.data, "A"), w = component_index(p.data, "wall");
  ASSERT_GE(a, 0);
  ASSERT_GE(w, 0);
  nlohmann::json block;
  for (std::size_t i = 0; i <= f; ++i)
    if (p.data["frames"][i]["p"][a] != 0) block = p.data["frames"][i]["p"][a];
  ASSERT_TRUE(block.is_array());
  EXPECT_GE(extent(block[0])[1], 2.9 - 1e-4);
  EXPECT_LT(extent(block[0])[1], 2.9 + 0.06);
  // The wall does not move: drawn once, as box(point(3, 0, 0.25), vector(0.1, 1, 0.25)) says.
  const auto& wall = p.data["comps"][w]["s"];
  ASSERT_TRUE(wall.is_array()) << "the wall is not drawn once";
  EXPECT_TRUE(p.data["comps"][a]["s"].is_null()) << "the moving block is drawn once";
  const auto top = extent(wall[0]), side = extent(wall[1]);
  EXPECT_NEAR(top[0], 2.9, 1e-9);
  EXPECT_NEAR(top[1], 3.1, 1e-9);
  EXPECT_NEAR(top[2], -1, 1e-9);
  EXPECT_NEAR(top[3], 1, 1e-9);
  EXPECT_NEAR(side[2], 0, 1e-9);
  EXPECT_NEAR(side[3], 0.5, 1e-9);
}

TEST(HtmlReport, CurvedShapesAreOutlinedByTheirSilhouettes) {
  const Page p = run_model_html("curved", R"(
type Still {
  state x between -10 and 10;
  footprint own = sphere(root * translate(x, 0, 1), 0.5);
  motion Stay() { modifies; }
}
world { mount m = translate(2, 0, 0) * rotx(0.4); mount d = translate(-2, 0, 0); }
process A : Still on world program { Stay(); }
initial A { x = 0; }
obstacle pole = cylinder(world.m, 0.2, 1.5);
obstacle dome = halfsphere(world.d, 0.3);
)");
  ASSERT_EQ(p.status, 0) << p.out << p.err;
  ASSERT_TRUE(p.data.is_object());
  for (const std::string name : {"A", "pole", "dome"}) EXPECT_GE(component_index(p.data, name), 0) << name;
  // The ball at (0, 0, 1), r = 0.5: a circle in both views.
  const auto& ball = p.data["comps"][component_index(p.data, "A")]["s"];
  ASSERT_TRUE(ball.is_array());
  const auto top = extent(ball[0]), side = extent(ball[1]);
  EXPECT_NEAR(top[0], -0.5, 1e-4);
  EXPECT_NEAR(top[1], 0.5, 1e-4);
  EXPECT_NEAR(top[3], 0.5, 1e-4);
  EXPECT_NEAR(side[2], 0.5, 1e-4);
  EXPECT_NEAR(side[3], 1.5, 1e-4);
  EXPECT_GE(ball[0][0].size(), 2u * 2 * HtmlRecorder::kCircleSides) << "too few points on the ball's outline";
  // The dome at (-2, 0, 0), r = 0.3: a half disc in the side view (z from 0 to 0.3), a disc from above.
  const auto& dome = p.data["comps"][component_index(p.data, "dome")]["s"];
  ASSERT_TRUE(dome.is_array());
  EXPECT_NEAR(extent(dome[1])[2], 0, 1e-4);
  EXPECT_NEAR(extent(dome[1])[3], 0.3, 1e-4);
  EXPECT_NEAR(extent(dome[0])[2], -0.3, 1e-4);
  // The pole, tilted by 0.4 about x: its top end at y = -1.5 sin 0.4, z = 1.5 cos 0.4, radius 0.2 around it.
  const auto& post = p.data["comps"][component_index(p.data, "pole")]["s"];
  ASSERT_TRUE(post.is_array());
  EXPECT_NEAR(extent(post[0])[2], -1.5 * std::sin(0.4) - 0.2 * std::cos(0.4), 1e-3);
  EXPECT_NEAR(extent(post[1])[3], 1.5 * std::cos(0.4) + 0.2 * std::sin(0.4), 1e-3);
  EXPECT_NEAR(extent(post[1])[0], 1.8, 1e-3);
  EXPECT_NEAR(extent(post[1])[1], 2.2, 1e-3);
}

TEST(HtmlReport, ManySamplesAreDecimatedToAboutTwoThousandFrames) {
  const Page p = run_html("decimate", fetch(), {"--dt", "0.002"});
  ASSERT_EQ(p.status, 0) << p.err;
  const std::size_t samples = p.result["samples"].get<std::size_t>();
  ASSERT_GT(samples, HtmlRecorder::kMaxFrames);
  // Every stride-th sample and the last one.
  const std::size_t stride = (samples + HtmlRecorder::kMaxFrames - 1) / HtmlRecorder::kMaxFrames;
  const std::size_t expected = (samples + stride - 1) / stride + ((samples - 1) % stride != 0 ? 1 : 0);
  EXPECT_EQ(p.data["frames"].size(), expected);
  EXPECT_EQ(count(p.html, "{\"t\":"), expected);
  EXPECT_NE(p.html.find("data-frames=\"" + std::to_string(expected) + "\""), std::string::npos);
  EXPECT_LE(expected, HtmlRecorder::kMaxFrames + 1);
  EXPECT_EQ(p.data["frames"].back()["t"], 5);
}

TEST(HtmlReport, DecimationKeepsEveryViolationTime) {
  frontend::ModelInfo info;  // no component: only the choice of frames is judged
  HtmlRecorder rec(info);
  for (int i = 0; i < 5000; ++i) rec.sample(i * 0.001, {{"A.x", i * 0.001}});
  SimulationResult r;
  r.violations.push_back(Violation{"0.004", 0.004, "collision", {"A", "wall"}, "A and obstacle wall overlap", {{"A.x", 0.004}}});
  r.violations.push_back(Violation{"5.5", 5.5, "post", {"A"}, "the post of Go(5) for A is false", {{"A.x", 5.5}}});
  const std::vector<std::size_t> kept = rec.kept_samples(r);
  // Stride 3: 0, 3, 6, ..., 4998, the last (4999), and sample 4 at the first violation.
  EXPECT_EQ(kept.size(), 1667u + 1 + 1);
  EXPECT_NE(std::find(kept.begin(), kept.end(), 4u), kept.end());
  EXPECT_EQ(std::find(kept.begin(), kept.end(), 5u), kept.end());
  EXPECT_EQ(kept.back(), 4999u);
  // The second violation comes after the last sample: a frame of its own, from its state, at the end.
  const auto frames = rec.frames(r);
  ASSERT_EQ(frames.size(), kept.size() + 1);
  ASSERT_NE(frames.back().violation, nullptr);
  EXPECT_EQ(frames.back().t, 5.5);
  const std::string page = rec.page(r, "synthetic");
  EXPECT_EQ(count(page, "{\"t\":"), frames.size());
  const nlohmann::json data = page_data(page);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["viol"][1]["f"], frames.size() - 1);
  EXPECT_EQ(data["frames"][data["viol"][0]["f"].get<std::size_t>()]["t"], 0.004);
}

TEST(HtmlReport, TraceAndHtmlAreWrittenTogether) {
  const fs::path dir = temp_dir("both");
  std::ostringstream out, err;
  const int status = cli::run_simulator({fetch(), "-q", "--until", "1", "--trace", (dir / "t.jsonl").string(), "--html",
                                         (dir / "p.html").string()}, out, err);
  EXPECT_EQ(status, 0) << err.str();
  const std::string trace = read(dir / "t.jsonl"), html = read(dir / "p.html");
  fs::remove_all(dir);
  EXPECT_EQ(count(trace, "\n"), count(html, "{\"t\":"));
  EXPECT_GT(count(trace, "\n"), 50u);
}

TEST(HtmlReport, AnUnwritableFileIsAUsageError) {
  std::ostringstream out, err;
  const int status = cli::run_simulator({fetch(), "--html", "/nonexistent-directory/page.html"}, out, err);
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.str().find("cannot write --html file '/nonexistent-directory/page.html'"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty()) << "the run went on";
}

}  // namespace
}  // namespace pgcd::runtime
