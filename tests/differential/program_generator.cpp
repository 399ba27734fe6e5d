#include "program_generator.h"

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace pgcd::differential {
namespace {

// splitmix64: fully specified, so a seed gives the same case on every platform and library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int below(int n) { return n <= 1 ? 0 : static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  int range(int lo, int hi) { return lo + below(hi - lo + 1); }
  bool chance(int percent) { return below(100) < percent; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<std::size_t>(below(static_cast<int>(v.size())))];
  }

 private:
  std::uint64_t state_;
};

// ------------------------------------------------------------------ projected programs

struct PStmt {
  enum class K { Simple, Send, Motion, If, While, Receive } k = K::Simple;
  std::string text;   // Simple: the statement without ';'; Motion: the call; If/While: the condition
  std::string label;  // the user's label, if any
  // Send
  std::string dest;
  std::string message;
  std::vector<std::string> args;
  // Receive
  std::string sender;  // empty: no filter
  std::string wait = "Idle";
  struct Case {
    std::string message;
    std::vector<std::string> params;
    std::vector<PStmt> body;
  };
  std::vector<Case> cases;
  // If / While
  std::vector<PStmt> body;
  std::vector<PStmt> else_body;
  bool has_else = false;
  // counted While: `counter < bound`
  std::string counter;
  int bound = 0;
};

using PList = std::vector<PStmt>;

PStmt simple(std::string text) {
  PStmt s;
  s.text = std::move(text);
  return s;
}

std::string indent(int n) { return std::string(static_cast<std::size_t>(n) * 2, ' '); }

void print_list(const PList& list, int ind, std::string& out);

void print_block(const PList& list, int ind, std::string& out) {
  out += "{\n";
  if (list.empty()) out += indent(ind + 1) + "skip;\n";
  print_list(list, ind + 1, out);
  out += indent(ind) + "}";
}

void print_stmt(const PStmt& s, int ind, std::string& out) {
  out += indent(ind);
  if (!s.label.empty()) out += s.label + ": ";
  switch (s.k) {
    case PStmt::K::Simple:
    case PStmt::K::Motion:
      out += s.text + ";\n";
      return;
    case PStmt::K::Send: {
      out += "send(" + s.dest + ", " + s.message;
      for (const auto& a : s.args) out += ", " + a;
      out += ");\n";
      return;
    }
    case PStmt::K::If:
      out += "if (" + s.text + ") ";
      print_block(s.body, ind, out);
      if (s.has_else) {
        out += " else ";
        print_block(s.else_body, ind, out);
      }
      out += "\n";
      return;
    case PStmt::K::While:
      out += "while (" + (s.counter.empty() ? s.text : s.counter + " < " + std::to_string(s.bound)) + ") ";
      print_block(s.body, ind, out);
      out += "\n";
      return;
    case PStmt::K::Receive: {
      out += "receive(" + (s.sender.empty() ? "" : s.sender + ", ") + s.wait + ") {\n";
      for (const auto& c : s.cases) {
        out += indent(ind + 1) + "case " + c.message + "(";
        for (std::size_t i = 0; i < c.params.size(); ++i) out += (i ? ", " : "") + c.params[i];
        out += ") => ";
        print_block(c.body, ind + 1, out);
        out += "\n";
      }
      out += indent(ind) + "}\n";
      return;
    }
  }
}

void print_list(const PList& list, int ind, std::string& out) {
  for (const auto& s : list) print_stmt(s, ind, out);
}

// ------------------------------------------------------------------ the choreography

struct Chor {
  enum class K { Msg, Motion, Noise, Loop, Choice, Server } k = K::Motion;
  int a = 0;  // Msg: sender; Motion/Noise: the process; Choice: decider; Server: client
  int b = 0;  // Msg: receiver; Server: server
  int label = 0;
  int bound = 2;
  std::vector<int> movers;  // Motion: every process that moves in this round (else just `a`)
  std::vector<Chor> body;
  std::vector<Chor> else_body;
};

void participants(const std::vector<Chor>& list, std::set<int>& out) {
  for (const auto& c : list) {
    switch (c.k) {
      case Chor::K::Msg:
      case Chor::K::Server:
        out.insert(c.a);
        out.insert(c.b);
        break;
      case Chor::K::Motion:
      case Chor::K::Noise:
      case Chor::K::Choice:
        out.insert(c.a);
        out.insert(c.movers.begin(), c.movers.end());
        break;
      case Chor::K::Loop:
        break;
    }
    participants(c.body, out);
    participants(c.else_body, out);
  }
}

struct Label {
  std::string name;
  int arity = 0;
};

// What a process can use at a program point.
struct Scope {
  std::vector<std::string> counters;  // counters of enclosing (or finished) counted loops
  std::vector<std::string> params;    // received values
  std::vector<std::string> flags;     // booleans
};

class Generator {
 public:
  Generator(std::uint64_t seed, const GeneratorOptions& o) : rng_(seed), opt_(o) {}
  GeneratedCase run(std::uint64_t seed);

 private:
  std::vector<Chor> gen_chor(const std::vector<int>& procs, int depth, int count);
  PList project(const std::vector<Chor>& list, int p, Scope& scope);
  PList noise(int p, Scope& scope, int depth);
  std::string cond(const Scope& scope);
  std::string value(const Scope& scope, bool for_payload);
  PStmt motion(const Scope& scope);
  void mutate(std::vector<PList>& progs);
  void add_labels(PList& list, int p);

  std::string fresh(int p, const std::string& stem) { return stem + std::to_string(fresh_[p]++); }

  Rng rng_;
  GeneratorOptions opt_;
  int n_ = 2;
  std::vector<std::string> names_;
  std::vector<Label> labels_;
  std::vector<int> fresh_;
  std::vector<int> label_counter_;
};

std::vector<Chor> Generator::gen_chor(const std::vector<int>& procs, int depth, int count) {
  std::vector<Chor> out;
  for (int i = 0; i < count; ++i) {
    Chor c;
    int roll = rng_.below(100);
    const bool deep = depth < opt_.max_depth;
    if (procs.size() >= 2 && roll < 40) {
      c.k = Chor::K::Msg;
      c.a = rng_.pick(procs);
      do c.b = rng_.pick(procs); while (c.b == c.a);
      c.label = rng_.below(static_cast<int>(labels_.size()));
    } else if (roll < 55) {
      // A round that every process of this scope takes part in (or, less often, one process alone).
      c.k = Chor::K::Motion;
      c.a = rng_.pick(procs);
      if (rng_.chance(80)) c.movers = procs;
    } else if (roll < 65) {
      c.k = Chor::K::Noise;
      c.a = rng_.pick(procs);
    } else if (deep && roll < 77) {
      c.k = Chor::K::Loop;
      c.bound = rng_.range(1, depth == 0 ? 3 : 2);
      c.body = gen_chor(procs, depth + 1, rng_.range(1, 3));
    } else if (deep && procs.size() >= 2 && roll < 90) {
      c.k = Chor::K::Choice;
      c.a = rng_.pick(procs);
      c.body = gen_chor(procs, depth + 1, rng_.range(1, 2));
      c.else_body = gen_chor(procs, depth + 1, rng_.range(0, 2));
    } else if (deep && procs.size() >= 2) {
      c.k = Chor::K::Server;
      c.a = rng_.pick(procs);
      do c.b = rng_.pick(procs); while (c.b == c.a);
      c.body = gen_chor({c.a, c.b}, depth + 1, rng_.range(0, 2));
    } else {
      c.k = Chor::K::Motion;
      c.a = rng_.pick(procs);
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string Generator::value(const Scope& scope, bool for_payload) {
  for (int tries = 0; tries < 4; ++tries) {
    switch (rng_.below(9)) {
      case 0:
      case 1:
        return std::to_string(rng_.range(0, 3));
      case 2:
        if (!scope.counters.empty()) return rng_.pick(scope.counters);
        break;
      case 3:
        if (!scope.counters.empty()) return rng_.pick(scope.counters) + " + 1";
        break;
      case 4:
      case 5:
        if (!scope.params.empty()) return rng_.pick(scope.params);
        break;
      case 6:
        return rng_.chance(50) ? "sensor" : "C_x";
      case 7:
        if (!for_payload) return rng_.chance(50) ? "-1" : "2.5";
        break;
      default:
        if (!for_payload && !scope.params.empty()) {
          return rng_.chance(50) ? rng_.pick(scope.params) + " * 2" : "-" + rng_.pick(scope.params);
        }
        if (!for_payload && !scope.flags.empty()) return rng_.pick(scope.flags);
        break;
    }
  }
  return std::to_string(rng_.range(0, 3));
}

std::string Generator::cond(const Scope& scope) {
  auto atom = [&]() -> std::string {
    for (int tries = 0; tries < 4; ++tries) {
      switch (rng_.below(8)) {
        case 0:
          return "sensor > 0";
        case 1:
          return "C_x < 1";
        case 2:
          if (!scope.counters.empty()) {
            return rng_.pick(scope.counters) + (rng_.chance(50) ? " == " : " < ") + std::to_string(rng_.range(0, 2));
          }
          break;
        case 3:
        case 4:
          if (!scope.params.empty()) {
            return rng_.pick(scope.params) + (rng_.chance(50) ? " > " : " == ") + std::to_string(rng_.range(0, 2));
          }
          break;
        case 5:
          if (!scope.flags.empty()) return rng_.pick(scope.flags);
          break;
        case 6:
          if (!scope.counters.empty() && rng_.chance(50)) return rng_.pick(scope.counters) + " % 2 == 1";
          return "never_set != 0";
        default:
          return rng_.chance(50) ? "true" : "false";
      }
    }
    return "sensor > 0";
  };
  std::string a = atom();
  switch (rng_.below(8)) {
    case 0:
      return "!(" + a + ")";
    case 1:
      if (a != "true" && a != "false") return a + " && " + atom();
      break;
    case 2:
      if (a != "true" && a != "false") return a + " || " + atom();
      break;
    default:
      break;
  }
  return a;
}

PStmt Generator::motion(const Scope& scope) {
  static const std::vector<std::string> kNames = {"Move", "Step", "Turn", "Grab", "Fold"};
  PStmt s;
  s.k = PStmt::K::Motion;
  std::string name = rng_.pick(kNames);
  int nargs = rng_.below(3);
  if (rng_.chance(8)) {
    s.text = name + "(Pnt(" + value(scope, false) + ", 0, " + std::to_string(rng_.range(0, 2)) + "))";
    return s;
  }
  std::string args;
  for (int i = 0; i < nargs; ++i) args += (i ? ", " : "") + value(scope, false);
  s.text = name + "(" + args + ")";
  return s;
}

PList Generator::noise(int p, Scope& scope, int depth) {
  PList out;
  switch (rng_.below(10)) {
    case 0:
    case 1: {
      PStmt s;
      s.k = PStmt::K::If;
      s.text = cond(scope);
      s.body.push_back(motion(scope));
      // Mostly one motion on both branches, so the branch keeps the processes in step; sometimes
      // not (a deadlock when another process then waits at a send).
      s.has_else = rng_.chance(80);
      if (s.has_else) {
        if (rng_.chance(80)) s.else_body.push_back(motion(scope));
        if (depth < 2 && rng_.chance(30)) {
          PList inner = noise(p, scope, depth + 1);
          s.else_body.insert(s.else_body.end(), inner.begin(), inner.end());
        }
      }
      out.push_back(std::move(s));
      break;
    }
    case 2: {
      if (rng_.chance(50)) {
        out.push_back(motion(scope));
        break;
      }
      PStmt s;
      s.k = PStmt::K::While;
      s.text = rng_.chance(50) ? "C_x < 1" : "sensor > 1";
      s.body.push_back(motion(scope));
      out.push_back(std::move(s));
      break;
    }
    case 3:
      out.push_back(simple("junk = junk + 1"));  // never read: neither tool keeps it
      break;
    case 4:
      out.push_back(simple("print(\"at\", " + value(scope, true) + ")"));
      break;
    case 5: {
      // A tracked local decided later: assigned, then tested.
      std::string v = fresh(p, "x");
      out.push_back(simple(v + " = " + std::to_string(rng_.range(0, 2))));
      PStmt s;
      s.k = PStmt::K::If;
      s.text = v + " == 1";
      s.body.push_back(motion(scope));
      s.has_else = true;
      s.else_body.push_back(motion(scope));
      out.push_back(std::move(s));
      break;
    }
    case 6: {
      std::string f = fresh(p, "f");
      out.push_back(simple(f + " = " + (rng_.chance(50) ? "true" : "false")));
      scope.flags.push_back(f);
      break;
    }
    case 7:
      if (rng_.chance(25)) {
        // A zero-time loop (Zeno when the condition can stay true).
        PStmt s;
        s.k = PStmt::K::While;
        s.text = rng_.chance(50) ? "sensor > 2" : cond(scope);
        s.body.push_back(simple("skip"));
        out.push_back(std::move(s));
      } else {
        out.push_back(simple("skip"));
      }
      break;
    default:
      out.push_back(motion(scope));
      break;
  }
  return out;
}

PList Generator::project(const std::vector<Chor>& list, int p, Scope& scope) {
  PList out;
  for (const auto& c : list) {
    switch (c.k) {
      case Chor::K::Msg: {
        const Label& l = labels_[static_cast<std::size_t>(c.label)];
        if (p == c.a) {
          PStmt s;
          s.k = PStmt::K::Send;
          s.dest = names_[static_cast<std::size_t>(c.b)];
          s.message = l.name;
          for (int i = 0; i < l.arity; ++i) s.args.push_back(value(scope, true));
          out.push_back(std::move(s));
        } else if (p == c.b) {
          PStmt s;
          s.k = PStmt::K::Receive;
          if (rng_.chance(50)) s.sender = names_[static_cast<std::size_t>(c.a)];
          if (rng_.chance(15)) s.wait = "Wait(" + value(scope, false) + ")";
          PStmt::Case k;
          k.message = l.name;
          for (int i = 0; i < l.arity; ++i) k.params.push_back(fresh(p, "v"));
          Scope inner = scope;
          for (const auto& v : k.params) inner.params.push_back(v);
          if (rng_.chance(40)) k.body = noise(p, inner, 1);
          s.cases.push_back(std::move(k));
          // Sometimes a second case that this message never takes.
          if (rng_.chance(25)) {
            const Label& o = rng_.pick(labels_);
            if (o.name != l.name) {
              PStmt::Case k2;
              k2.message = o.name;
              for (int i = 0; i < o.arity; ++i) k2.params.push_back(fresh(p, "v"));
              k2.body.push_back(motion(scope));
              s.cases.push_back(std::move(k2));
            }
          }
          for (const auto& v : s.cases[0].params) scope.params.push_back(v);
          out.push_back(std::move(s));
        }
        break;
      }
      case Chor::K::Motion:
        if (p == c.a || std::count(c.movers.begin(), c.movers.end(), p) > 0) out.push_back(motion(scope));
        break;
      case Chor::K::Noise:
        if (p == c.a) {
          PList n = noise(p, scope, 0);
          out.insert(out.end(), n.begin(), n.end());
        }
        break;
      case Chor::K::Loop: {
        std::set<int> who;
        participants(c.body, who);
        if (who.count(p) == 0) break;
        std::string i = "i" + std::to_string(scope.counters.size());
        out.push_back(simple(i + " = 0"));
        PStmt w;
        w.k = PStmt::K::While;
        w.counter = i;
        w.bound = c.bound;
        Scope inner = scope;
        inner.counters.push_back(i);
        w.body = project(c.body, p, inner);
        w.body.push_back(simple(i + " = " + i + " + 1"));
        out.push_back(std::move(w));
        break;
      }
      case Chor::K::Choice: {
        std::set<int> who;
        participants(c.body, who);
        participants(c.else_body, who);
        who.erase(c.a);
        if (p == c.a) {
          PStmt s;
          s.k = PStmt::K::If;
          s.text = cond(scope);
          s.has_else = true;
          for (int q : who) {
            PStmt yes;
            yes.k = PStmt::K::Send;
            yes.dest = names_[static_cast<std::size_t>(q)];
            yes.message = "yes";
            PStmt no = yes;
            no.message = "no";
            s.body.push_back(yes);
            s.else_body.push_back(no);
          }
          Scope t = scope;
          Scope e = scope;
          PList tb = project(c.body, p, t);
          PList eb = project(c.else_body, p, e);
          s.body.insert(s.body.end(), tb.begin(), tb.end());
          s.else_body.insert(s.else_body.end(), eb.begin(), eb.end());
          out.push_back(std::move(s));
        } else if (who.count(p) > 0) {
          PStmt s;
          s.k = PStmt::K::Receive;
          if (rng_.chance(50)) s.sender = names_[static_cast<std::size_t>(c.a)];
          Scope t = scope;
          Scope e = scope;
          PStmt::Case yes;
          yes.message = "yes";
          yes.body = project(c.body, p, t);
          PStmt::Case no;
          no.message = "no";
          no.body = project(c.else_body, p, e);
          if (rng_.chance(50)) {
            s.cases.push_back(std::move(yes));
            s.cases.push_back(std::move(no));
          } else {
            s.cases.push_back(std::move(no));
            s.cases.push_back(std::move(yes));
          }
          out.push_back(std::move(s));
        }
        break;
      }
      case Chor::K::Server: {
        const std::string server = names_[static_cast<std::size_t>(c.b)];
        const std::string client = names_[static_cast<std::size_t>(c.a)];
        if (p == c.a) {
          PStmt req;
          req.k = PStmt::K::Send;
          req.dest = server;
          req.message = "req";
          Scope inner = scope;
          PStmt w;
          w.k = PStmt::K::While;
          if (rng_.chance(50)) {
            w.text = rng_.chance(50) ? "sensor > 0" : "C_x < 2";
          } else {
            std::string j = "i" + std::to_string(scope.counters.size());
            out.push_back(simple(j + " = 0"));
            w.counter = j;
            w.bound = rng_.range(1, 2);
            inner.counters.push_back(j);
          }
          w.body.push_back(req);
          PList b = project(c.body, p, inner);
          w.body.insert(w.body.end(), b.begin(), b.end());
          if (!w.counter.empty()) w.body.push_back(simple(w.counter + " = " + w.counter + " + 1"));
          out.push_back(std::move(w));
          PStmt stop = req;
          stop.message = "stop";
          out.push_back(std::move(stop));
        } else if (p == c.b) {
          PStmt r;
          r.k = PStmt::K::Receive;
          if (rng_.chance(60)) r.sender = client;
          Scope inner = scope;
          PStmt::Case req;
          req.message = "req";
          req.body = project(c.body, p, inner);
          PStmt::Case stop;
          stop.message = "stop";
          PStmt w;
          w.k = PStmt::K::While;
          if (rng_.chance(10)) {
            // The Fetch pattern: serve forever, terminate on stop (later messages to it deadlock).
            w.text = "true";
            stop.body.push_back(simple("exit(0)"));
          } else {
            std::string g = fresh(p, "go");
            out.push_back(simple(g + " = true"));
            w.text = g;
            stop.body.push_back(simple(g + " = false"));
          }
          r.cases.push_back(std::move(req));
          r.cases.push_back(std::move(stop));
          w.body.push_back(std::move(r));
          out.push_back(std::move(w));
        }
        break;
      }
    }
  }
  return out;
}

// Every statement list of a program (for mutations), outermost first.
void lists_of(PList& list, std::vector<PList*>& out) {
  out.push_back(&list);
  for (auto& s : list) {
    if (s.k == PStmt::K::If || s.k == PStmt::K::While) {
      lists_of(s.body, out);
      if (s.has_else) lists_of(s.else_body, out);
    } else if (s.k == PStmt::K::Receive) {
      for (auto& c : s.cases) lists_of(c.body, out);
    }
  }
}

void Generator::mutate(std::vector<PList>& progs) {
  const int p = rng_.below(n_);
  std::vector<PList*> lists;
  lists_of(progs[static_cast<std::size_t>(p)], lists);
  std::vector<PStmt*> all;
  for (PList* l : lists) {
    for (auto& s : *l) all.push_back(&s);
  }
  auto pick_kind = [&](PStmt::K k) -> PStmt* {
    std::vector<PStmt*> c;
    for (PStmt* s : all) {
      if (s->k == k) c.push_back(s);
    }
    return c.empty() ? nullptr : c[static_cast<std::size_t>(rng_.below(static_cast<int>(c.size())))];
  };
  PList& target = *lists[static_cast<std::size_t>(rng_.below(static_cast<int>(lists.size())))];
  const int pos = rng_.below(static_cast<int>(target.size()) + 1);
  switch (rng_.below(9)) {
    case 0:
      if (PStmt* s = pick_kind(PStmt::K::Send)) {
        const Label& l = rng_.pick(labels_);
        s->message = rng_.chance(70) ? l.name : (s->message == "yes" ? "no" : "yes");
      }
      break;
    case 1:
      if (PStmt* s = pick_kind(PStmt::K::Receive)) {
        s->sender = rng_.chance(25) ? std::string() : names_[static_cast<std::size_t>(rng_.below(n_))];
      }
      break;
    case 2:
      if (!target.empty()) target.erase(target.begin() + std::min(pos, static_cast<int>(target.size()) - 1));
      break;
    case 3:
      target.insert(target.begin() + pos, simple("exit(0)"));
      break;
    case 4:
      if (PStmt* s = pick_kind(PStmt::K::While)) {
        if (!s->counter.empty()) s->bound = std::max(0, s->bound + (rng_.chance(50) ? 1 : -1));
      }
      break;
    case 5:
      if (!target.empty()) {
        PStmt copy = target[static_cast<std::size_t>(std::min(pos, static_cast<int>(target.size()) - 1))];
        target.insert(target.begin() + pos, std::move(copy));
      }
      break;
    case 6: {
      PStmt s;
      s.k = PStmt::K::Send;
      s.dest = names_[static_cast<std::size_t>(rng_.below(n_))];
      const Label& l = rng_.pick(labels_);
      s.message = l.name;
      for (int i = 0; i < l.arity; ++i) s.args.push_back(std::to_string(rng_.range(0, 3)));
      target.insert(target.begin() + pos, std::move(s));
      break;
    }
    case 7:
      if (target.size() >= 2) {
        std::size_t i = static_cast<std::size_t>(rng_.below(static_cast<int>(target.size()) - 1));
        std::swap(target[i], target[i + 1]);
      }
      break;
    default: {
      // A receive whose sender never sends it (or a process that waits forever).
      PStmt s;
      s.k = PStmt::K::Receive;
      PStmt::Case k;
      k.message = rng_.pick(labels_).name;
      for (int i = 0; i < 2 && i < rng_.pick(labels_).arity; ++i) k.params.push_back(fresh(p, "w"));
      s.cases.push_back(std::move(k));
      target.insert(target.begin() + pos, std::move(s));
      break;
    }
  }
}

void Generator::add_labels(PList& list, int p) {
  std::vector<PList*> lists;
  lists_of(list, lists);
  for (PList* l : lists) {
    for (auto& s : *l) {
      if ((s.k == PStmt::K::Motion || s.k == PStmt::K::Receive) && rng_.chance(30)) {
        s.label = names_[static_cast<std::size_t>(p)] + std::to_string(label_counter_[static_cast<std::size_t>(p)]++);
      }
    }
  }
}

GeneratedCase Generator::run(std::uint64_t seed) {
  GeneratedCase gc;
  gc.seed = seed;
  n_ = rng_.range(opt_.min_processes, opt_.max_processes);
  static const std::vector<std::string> kNames = {"A", "B", "C", "D", "E", "F", "G", "H"};
  for (int i = 0; i < n_; ++i) names_.push_back(kNames[static_cast<std::size_t>(i)]);
  fresh_.assign(static_cast<std::size_t>(n_), 0);
  label_counter_.assign(static_cast<std::size_t>(n_), 0);
  const int nlabels = rng_.range(2, 4);
  for (int i = 0; i < nlabels; ++i) labels_.push_back({"m" + std::to_string(i), rng_.range(0, 2)});

  std::vector<int> procs;
  for (int i = 0; i < n_; ++i) procs.push_back(i);
  std::vector<Chor> chor = gen_chor(procs, 0, rng_.range(2, opt_.max_top_level));

  std::vector<PList> progs;
  for (int p = 0; p < n_; ++p) {
    Scope scope;
    progs.push_back(project(chor, p, scope));
  }
  if (rng_.chance(opt_.mutation_percent)) {
    const int m = rng_.range(1, 2);
    for (int i = 0; i < m; ++i) mutate(progs);
  }
  for (int p = 0; p < n_; ++p) {
    add_labels(progs[static_cast<std::size_t>(p)], p);
    GeneratedProgram g;
    g.name = names_[static_cast<std::size_t>(p)];
    g.path = "seed" + std::to_string(seed) + "/" + g.name + ".pgcd";
    g.text = "# generated, seed " + std::to_string(seed) + ", process " + g.name + "\n";
    if (progs[static_cast<std::size_t>(p)].empty()) {
      g.text += "skip;\n";
    } else {
      print_list(progs[static_cast<std::size_t>(p)], 0, g.text);
    }
    gc.programs.push_back(std::move(g));
  }
  return gc;
}

}  // namespace

std::string GeneratedCase::describe() const {
  std::string out = "seed " + std::to_string(seed) + ":\n";
  for (const auto& p : programs) out += "---- " + p.name + " (" + p.path + ")\n" + p.text;
  return out;
}

GeneratedCase generate_case(std::uint64_t seed, const GeneratorOptions& options) {
  return Generator(seed, options).run(seed);
}

}  // namespace pgcd::differential
