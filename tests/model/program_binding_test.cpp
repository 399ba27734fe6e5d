// A program bound to a process may not write a physical variable (SEMANTICS §2):
// `P_v` names process P's state variable or input v, for every process of the model.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model_test_support.h"

namespace pgcd::frontend::testing {
namespace {

constexpr const char* kTypes = R"(type Bot {
  state x between -1 and 1;
  input load;
  frame pose = root * translate(x, 0, 0);
  footprint own = sphere(pose, 0.1);
  motion Idle() { modifies; }
}
)";

std::string with_types(const std::string& rest) { return std::string(kTypes) + rest; }

TEST(ProgramBindings, AssigningOwnStateIsAnInputError) {
  EXPECT_EQ(check_errors(with_types("process P : Bot on world program { P_x = 0.5; Idle; }\n")),
            "test.pgcdm:8:36: error: 'P_x' names the state variable 'x' of process 'P'; a program cannot assign it "
            "(only motion primitives change it)\n"
            "process P : Bot on world program { P_x = 0.5; Idle; }\n"
            "                                   ^\n");
}

TEST(ProgramBindings, AssigningAnotherProcessesStateOrAnInputIsAnInputError) {
  EXPECT_EQ(check_errors(with_types("process P : Bot on world program { if (1 > 0) { Q_x = 1; } Idle; }\n"
                                    "process Q : Bot on world program { while (true) { Q_load = 2; Idle; } }\n")),
            "test.pgcdm:8:49: error: 'Q_x' names the state variable 'x' of process 'Q'; a program cannot assign it "
            "(only motion primitives change it)\n"
            "process P : Bot on world program { if (1 > 0) { Q_x = 1; } Idle; }\n"
            "                                                ^\n"
            "test.pgcdm:9:51: error: 'Q_load' names the input 'load' of process 'Q'; a program cannot assign it (the "
            "process's environment sets it)\n"
            "process Q : Bot on world program { while (true) { Q_load = 2; Idle; } }\n"
            "                                                  ^\n");
}

TEST(ProgramBindings, ReceiveCaseBindingAPhysicalNameIsAnInputError) {
  EXPECT_EQ(check_errors(with_types("process P : Bot on world program { receive(Idle) { case go(d, P_x) => Idle; } }\n"
                                    "process Q : Bot on world program { send(P, go, 1, 2); Idle; }\n")),
            "test.pgcdm:8:52: error: 'P_x' names the state variable 'x' of process 'P'; a receive case cannot bind it "
            "to a payload (only motion primitives change it)\n"
            "process P : Bot on world program { receive(Idle) { case go(d, P_x) => Idle; } }\n"
            "                                                   ^\n");
}

TEST(ProgramBindings, ReadingPhysicalNamesAndOtherLocalsIsFine) {
  const auto checked = check_text(
      with_types("process P : Bot on world program { d = P_x + Q_load; P_y = d; R_x = 1; if (d > 0) { Idle; } }\n"
                 "process Q : Bot on world program { Idle; }\n"));
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
}

TEST(ProgramBindings, ProgramFileIsCheckedWhereItIsBound) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "pgcd_program_binding";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "p.pgcd") << "Idle;\nP_x = 1;\n";
  }
  const std::string model = (dir / "m.pgcdm").string();
  const auto checked = check_text(with_types("process P : Bot on world runs \"p.pgcd\";\n"), model);
  EXPECT_FALSE(checked->info);
  EXPECT_EQ(all_diagnostics(checked->diags),
            (dir / "p.pgcd").string() + ":2:1: error: 'P_x' names the state variable 'x' of process 'P'; a program "
                                        "cannot assign it (only motion primitives change it)\n"
                                        "P_x = 1;\n"
                                        "^\n");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pgcd::frontend::testing
