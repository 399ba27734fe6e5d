#include "ros_wiring.h"

#include "pgcd/frontend/ast.h"

namespace pgcd::runtime {

namespace {

void walk(const frontend::Stmt& s, const std::string& process, RosWiring& w) {
  switch (s.kind) {
    case frontend::StmtKind::Send:
      w.sends[process].insert({s.name, s.message});
      w.senders[s.name].insert(process);
      break;
    case frontend::StmtKind::Receive:
      for (const frontend::ReceiveCase& c : s.cases) {
        w.receives[process].insert(c.message);
        if (c.body) walk(*c.body, process, w);
      }
      break;
    default: break;
  }
  if (s.body) walk(*s.body, process, w);
  if (s.else_body) walk(*s.else_body, process, w);
  for (const frontend::StmtPtr& t : s.stmts)
    if (t) walk(*t, process, w);
}

}  // namespace

RosWiring ros_wiring(const checker::SystemSpec& system) {
  RosWiring w;
  for (const checker::ProcessSpec& p : system) {
    if (!p.program) continue;
    for (const frontend::StmtPtr& s : p.program->body)
      if (s) walk(*s, p.name, w);
  }
  return w;
}

std::string label_topic(const std::string& receiver, const std::string& label) { return "/" + receiver + "/" + label; }
std::string ready_topic(const std::string& receiver) { return "/" + receiver + "/pgcd/ready"; }
std::string ack_topic(const std::string& sender) { return "/" + sender + "/pgcd/ack"; }
std::string joint_states_topic(const std::string& process) { return "/" + process + "/joint_states"; }

}  // namespace pgcd::runtime
