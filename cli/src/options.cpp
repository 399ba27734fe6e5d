#include "options.h"

#include <boost/program_options.hpp>
#include <charconv>
#include <sstream>

namespace pgcd::cli {

namespace po = boost::program_options;

namespace {

const checker::CheckOptions kCheck;           // the defaults the help text shows
const geometry::DischargeOptions kDischarge;

std::string shortest(double d) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, r.ptr);
}

po::options_description visible_options() {
  po::options_description commands("Commands (exactly one)");
  commands.add_options()
      ("help,h", "print this help and exit")
      ("version", "print the version and exit")
      ("parse", "parse FILE... and print the canonical form (or the diagnostics)")
      ("deadlock", "check NAME=FILE... (or the programs of MODEL) for deadlocks and Zeno cycles; list the "
                   "motion-primitive combinations")
      ("emit-promela", "print the Promela model of NAME=FILE... (for SPIN)")
      ("collisions", "check MODEL: the communication first, then every verification condition (SEMANTICS §5): "
                     "preconditions, annotations, footprints inside their motion footprints, no collisions")
      ("show", "print the component tree of MODEL with every frame and footprint in world coordinates");
  po::options_description opts("Options");
  opts.add_options()
      ("abstract-data", "every condition except literal true/false is nondeterministic (the paper's abstraction)")
      ("json", "print exactly one JSON object on stdout")
      ("max-states", po::value<std::string>()->value_name("N"),
       ("stop with verdict unknown after N states (default " + std::to_string(kCheck.max_states) + ")").c_str())
      ("max-memory", po::value<std::string>()->value_name("MiB"),
       ("stop with verdict unknown above this memory (default " + std::to_string(kCheck.max_memory_mib) + ")").c_str())
      ("time-limit", po::value<double>()->value_name("S"), "stop with verdict unknown after S seconds (default: none); "
                                                          "with --collisions the VCs not started by then are unknown")
      ("max-values", po::value<std::string>()->value_name("N"),
       ("a variable that decides no condition (a counter that only reaches motion arguments or payloads) is "
        "untracked after N distinct values, with a warning (default " + std::to_string(kCheck.max_distinct_values) +
        "; 0: never)").c_str())
      ("quiet,q", "no progress lines on stderr (by default one a second on a terminal, one every 5 s otherwise)")
      ("no-por", "no partial-order reduction: explore every interleaving of zero-time steps")
      ("jobs,j", po::value<std::string>()->value_name("N"), "threads for the search (default 1; the result is the same for every N). "
                                                          "On 2 vCPUs, -j 2 pays on large searches of wide states (turntable N=12 "
                                                          "without POR: 3.7 s -> 3.3-3.5 s) and costs on narrow ones (collect-deadlock "
                                                          "N=5: 8.1 s -> 9.4 s)")
      ("hash-compact", "store a 64-bit hash per state instead of the state: less memory, but not exhaustive "
                       "(the output gives the omission probability; exit 0 only says no violation was found)")
      ("store", po::value<std::string>()->value_name("KIND"),
       "how the visited states are kept, all lossless and giving the same result: flat (each state's bytes; "
       "the fastest), codes (a short code per process over its distinct parts), tree (an 8-byte key over "
       "shared parts, for wide states), or auto (default: flat, moving to codes at 1,024 states if that takes "
       "at most 78% of the bytes, to tree at 65,536 if that takes at most 85%)")
      ("eps", po::value<double>()->value_name("E"),
       ("with --collisions: tolerance of equalities in goals, and depth below which touching footprints do "
        "not collide (default " + shortest(kDischarge.eps) + ")").c_str())
      ("svg", po::value<std::string>()->value_name("DIR"), "with --collisions: a picture (top and side view) per refuted VC in DIR")
      ("svg-all", "with --svg: also a picture per combination")
      ("emit-smt2", po::value<std::string>()->value_name("DIR"), "with --collisions: every VC as an SMT-LIB2 file in DIR (the pairs the broad phase proves apart are not VCs: --json lists their bounds)")
      ("state", po::value<std::vector<std::string>>()->multitoken()->value_name("P.v=X"),
       "with --show: the value of state variable v of process P (default: the model's initial state)");
  po::options_description all;
  all.add(commands).add(opts);
  return all;
}

}  // namespace

std::string help_text() {
  std::ostringstream s;
  s << "usage: pgcd-mc --deadlock NAME=FILE [NAME=FILE...] [options]\n"
       "       pgcd-mc --deadlock MODEL [options]\n"
       "       pgcd-mc --collisions MODEL [--json] [--eps E] [--svg DIR [--svg-all]] [--emit-smt2 DIR]\n"
       "       pgcd-mc --show MODEL [--state P.v=X ...]\n"
       "       pgcd-mc --parse FILE...\n"
       "       pgcd-mc --emit-promela NAME=FILE... [--abstract-data]\n"
       "\n"
       "Verifies PGCD robot programs (ICCPS 2019): processes that exchange synchronous messages and run\n"
       "motion primitives. NAME is the process name that send(NAME, ...) refers to.\n"
       "\n"
    << visible_options()
    << "\nExit codes: 0 the property holds (--collisions: every VC proved), 1 a violation (a deadlock, a Zeno\n"
       "cycle, a refuted VC), 2 usage or input error, 3 inconclusive (a limit was hit, a VC is unknown).\n";
  return s.str();
}

std::optional<Options> parse_options(const std::vector<std::string>& args, std::string& error) {
  po::options_description all = visible_options();
  all.add_options()("input", po::value<std::vector<std::string>>(), "inputs");
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    error = e.what();
    return std::nullopt;
  }

  Options o;
  int commands = 0;
  auto pick = [&](const char* name, Command c) {
    if (vm.count(name)) {
      o.command = c;
      ++commands;
    }
  };
  pick("help", Command::Help);
  pick("version", Command::Version);
  pick("parse", Command::Parse);
  pick("deadlock", Command::Deadlock);
  pick("emit-promela", Command::EmitPromela);
  pick("collisions", Command::Collisions);
  pick("show", Command::Show);
  if (o.command == Command::Help || vm.count("help")) {
    o.command = Command::Help;
    return o;
  }
  if (vm.count("version")) {
    o.command = Command::Version;
    return o;
  }
  if (commands > 1) {
    error = "give only one of --parse, --deadlock, --emit-promela, --collisions, --show";
    return std::nullopt;
  }
  if (vm.count("input")) o.inputs = vm["input"].as<std::vector<std::string>>();
  if (vm.count("state")) o.state = vm["state"].as<std::vector<std::string>>();
  if (!o.state.empty() && o.command != Command::Show) {
    error = "--state is only meaningful with --show";
    return std::nullopt;
  }
  if (o.command == Command::Show && o.inputs.size() != 1) {
    error = "--show takes exactly one MODEL";
    return std::nullopt;
  }
  if (vm.count("eps")) o.discharge.eps = vm["eps"].as<double>();
  if (vm.count("svg")) o.svg_dir = vm["svg"].as<std::string>();
  o.svg_all = vm.count("svg-all") > 0;
  if (vm.count("emit-smt2")) o.smt2_dir = vm["emit-smt2"].as<std::string>();
  if ((o.svg_dir || o.svg_all || o.smt2_dir || vm.count("eps")) && o.command != Command::Collisions) {
    error = "--eps, --svg, --svg-all and --emit-smt2 are only meaningful with --collisions";
    return std::nullopt;
  }
  if (o.svg_all && !o.svg_dir) {
    error = "--svg-all needs --svg DIR";
    return std::nullopt;
  }
  if (o.command == Command::Collisions && o.inputs.size() != 1) {
    error = "--collisions takes exactly one MODEL";
    return std::nullopt;
  }
  if (vm.count("abstract-data")) o.check.data = checker::DataSemantics::Abstract;
  o.json = vm.count("json") > 0;
  o.quiet = vm.count("quiet") > 0;
  if (vm.count("no-por")) o.check.partial_order_reduction = false;
  if (vm.count("hash-compact")) o.check.hash_compact = true;
  if (vm.count("store")) {
    const std::string& k = vm["store"].as<std::string>();
    const auto store = checker::CheckOptions::store_named(k);
    if (!store) {
      error = "the argument ('" + k + "') for option '--store' is invalid: auto, flat, codes or tree";
      return std::nullopt;
    }
    o.check.store = *store;
    if (o.check.hash_compact && o.check.store != checker::CheckOptions::Store::Auto) {
      error = "--store and --hash-compact exclude each other (hash compaction keeps no state)";
      return std::nullopt;
    }
  }
  // Parsed by hand: lexical_cast would accept "-1" for an unsigned type and wrap it around.
  auto count = [&]<typename T>(const char* name, T& dst) {
    if (!vm.count(name)) return true;
    const std::string& t = vm[name].as<std::string>();
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), dst);
    if (ec != std::errc() || end != t.data() + t.size() || t.empty()) {
      error = std::string("the argument ('") + t + "') for option '--" + name + "' is invalid";
      return false;
    }
    return true;
  };
  if (!count("max-states", o.check.max_states) || !count("max-memory", o.check.max_memory_mib) ||
      !count("jobs", o.check.jobs) || !count("max-values", o.check.max_distinct_values))
    return std::nullopt;
  // The VCs are independent: without -j they are decided on every core.
  o.discharge.jobs = vm.count("jobs") ? o.check.jobs : 0;
  if (vm.count("time-limit")) o.check.time_limit_seconds = vm["time-limit"].as<double>();
  // The library says what is wrong in its own terms; the flag is named here: the first given flag
  // whose value alone makes the default options invalid.
  std::string why;
  if (!o.check.is_valid(&why) || !o.discharge.is_valid(&why)) {
    std::string flag;
    auto alone = [&](const char* name, auto set) {
      if (!flag.empty() || !vm.count(name)) return;
      checker::CheckOptions c;
      geometry::DischargeOptions d;
      set(c, d);
      if (!c.is_valid() || !d.is_valid()) flag = name;
    };
    alone("max-states", [&](auto& c, auto&) { c.max_states = o.check.max_states; });
    alone("max-memory", [&](auto& c, auto&) { c.max_memory_mib = o.check.max_memory_mib; });
    alone("time-limit", [&](auto& c, auto&) { c.time_limit_seconds = o.check.time_limit_seconds; });
    alone("jobs", [&](auto& c, auto&) { c.jobs = o.check.jobs; });
    alone("eps", [&](auto&, auto& d) { d.eps = o.discharge.eps; });
    error = (flag.empty() ? std::string("invalid options") : "--" + flag) + ": " + why;
    return std::nullopt;
  }
  if (o.command == Command::None && o.inputs.empty()) {
    error = "no command given";
    return std::nullopt;
  }
  if (o.command != Command::None && o.command != Command::Collisions && o.inputs.empty()) {
    error = "no input files";
    return std::nullopt;
  }
  return o;
}

std::string reason_with_flags(const checker::CheckResult& r) {
  std::string s = r.reason;
  std::vector<std::string> hints;
  switch (r.stopped_by) {
    case checker::Limit::None: break;
    case checker::Limit::States: hints.push_back("--max-states N raises the state limit"); break;
    case checker::Limit::Memory: hints.push_back("--max-memory MiB raises the memory limit"); break;
    case checker::Limit::Time: hints.push_back("--time-limit S raises the time limit"); break;
  }
  if (r.abstract_data_may_help) hints.push_back("--abstract-data selects the abstract data semantics");
  for (std::size_t i = 0; i < hints.size(); ++i) s += (i == 0 ? " (" : "; ") + hints[i];
  if (!hints.empty()) s += ")";
  return s;
}

}  // namespace pgcd::cli
