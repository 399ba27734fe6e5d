// The model printer: its output parses back to the same declarations (printing again gives the same
// text), for a file using every construct and for every model in models/.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "model_test_support.h"
#include "pgcd/frontend/model_parser.h"
#include "pgcd/frontend/model_printer.h"

namespace pgcd::frontend::testing {
namespace {

std::string reprint(const std::string& text, const std::string& path) {
  Diagnostics diags;
  const auto file = parse_model_text(text, path, diags);
  EXPECT_TRUE(file) << path << ":\n" << all_diagnostics(diags);
  return file ? print_model_file(*file) : std::string();
}

constexpr const char* kCanonical = R"(import "robots/x.pgcdm";

type T extends U {
  param h = 0.1;
  state x between -pi and pi;
  state free;
  input w;
  invariant x <= h && -x <= h;
  def twice(v) = 2 * v;
  shape s(r) = sphere(root, r);
  frame f = root * translate(x, 0, h) * rotz(x);
  mount m = f * roty(1);
  footprint own = s(0.1);
  footprint abstract = union(s(0.2), capsule(f, 0.1, 0.2));
  motion M(a: scalar, p: point in world, v: vector) {
    modifies x;
    pre true;
    inv x >= 0 || !(x < -1);
    post x == a;
    footprint = s(0.3);
    footprint inv = hull(s(0.3), point(1, 2, 3));
    duration between 1 and 2;
  }
  motion N() {
    modifies;
    duration 3;
  }
}

world {
  mount m0 = translate(1, 0, 0) * rotz(pi);
}

process P : T(h = 0.2) on world.m0 runs "p.pgcd";
process Q : T on P.m program {
  Q0: N();
  send(P, ok, 1);
}

obstacle o = box(world, point(0, 0, 0), vector(1, 1, 1));

connect P.x to Q.w;
touching P, Q;

initial P {
  x = 0;
}

annotate Q {
  Q0: x == 0 && P.x >= 0;
}
)";

TEST(ModelPrinter, CanonicalTextIsAFixedPoint) {
  EXPECT_EQ(reprint(kCanonical, "canonical.pgcdm"), kCanonical);
}

TEST(ModelPrinter, EveryModelRoundTrips) {
  for (const auto& path : model_files()) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string once = reprint(text.str(), path.string());
    ASSERT_FALSE(once.empty()) << path;
    EXPECT_EQ(reprint(once, path.string()), once) << path;
    // The reprinted model still checks (imports resolve from the same directory).
    const auto checked = check_text(once, path.string());
    EXPECT_TRUE(checked->info) << path << ":\n" << all_diagnostics(checked->diags);
  }
}

}  // namespace
}  // namespace pgcd::frontend::testing
