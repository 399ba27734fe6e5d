#include "pgcd/frontend/model_printer.h"

#include "pgcd/frontend/printer.h"

namespace pgcd::frontend {
namespace {

// Strings in models are paths: the lexer's escapes are enough, and paths rarely need them.
std::string quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string names(const std::vector<Name>& list) {
  std::string out;
  for (std::size_t i = 0; i < list.size(); ++i) out += (i ? ", " : "") + list[i].text;
  return out;
}

std::string place(const Place& p) {
  if (!p.component) return p.mount ? "world." + p.mount->text : "world";
  return p.component->text + "." + p.mount->text;
}

std::string sort_keyword(Sort sort) { return sort == Sort::Point ? "point" : sort == Sort::Vector ? "vector" : "scalar"; }

void print_motion(std::string& out, const MotionDecl& m) {
  out += "  motion " + m.name.text + "(";
  for (std::size_t i = 0; i < m.params.size(); ++i) {
    const MotionParam& p = m.params[i];
    out += (i ? ", " : "") + p.name.text + ": " + sort_keyword(p.sort);
    if (p.frame) out += " in " + p.frame->text;
  }
  out += ") {\n";
  if (m.modifies) out += m.modifies->empty() ? "    modifies;\n" : "    modifies " + names(*m.modifies) + ";\n";
  if (m.pre) out += "    pre " + print_expr(*m.pre) + ";\n";
  if (m.inv) out += "    inv " + print_expr(*m.inv) + ";\n";
  if (m.post) out += "    post " + print_expr(*m.post) + ";\n";
  for (std::size_t i = 0; i < m.footprints.size(); ++i) {
    const FootprintDecl& fp = m.footprints[i];
    const bool all = m.footprint_all_roles && i == 0;
    out += std::string("    footprint") + (all ? "" : std::string(" ") + footprint_role_name(fp.role)) + " = " +
           print_expr(*fp.shape) + ";\n";
  }
  if (m.duration_min && m.duration_max) {
    out += "    duration between " + print_expr(*m.duration_min) + " and " + print_expr(*m.duration_max) + ";\n";
  } else if (m.duration_min) {
    out += "    duration " + print_expr(*m.duration_min) + ";\n";
  }
  for (const TrajectoryDecl& t : m.trajectories)
    out += "    trajectory " + t.var.text + "(" + t.time.text + ") = " + print_expr(*t.value) + ";\n";
  out += "  }\n";
}

void print_type(std::string& out, const TypeDecl& t) {
  out += "type " + t.name.text + (t.base ? " extends " + t.base->text : "") + " {\n";
  for (const ParamDecl& p : t.params) out += "  param " + p.name.text + " = " + print_expr(*p.value) + ";\n";
  for (const StateDecl& s : t.states) {
    out += "  state " + s.name.text;
    if (s.lower) out += " between " + print_expr(*s.lower) + " and " + print_expr(*s.upper);
    out += ";\n";
  }
  for (const Name& i : t.inputs) out += "  input " + i.text + ";\n";
  for (const ExprPtr& inv : t.invariants) out += "  invariant " + print_expr(*inv) + ";\n";
  for (const MacroDecl& m : t.macros) {
    out += std::string("  ") + (m.is_shape ? "shape " : "def ") + m.name.text;
    if (!m.params.empty()) out.append("(").append(names(m.params)).append(")");
    out += " = " + print_expr(*m.body) + ";\n";
  }
  for (const FrameDecl& f : t.frames) {
    out += std::string("  ") + (f.is_mount ? "mount " : "frame ") + f.name.text + " = " + print_expr(*f.value) + ";\n";
  }
  for (const FootprintDecl& fp : t.footprints) {
    out += std::string("  footprint ") + footprint_role_name(fp.role) + " = " + print_expr(*fp.shape) + ";\n";
  }
  for (const MotionDecl& m : t.motions) print_motion(out, m);
  out += "}\n";
}

}  // namespace

std::string print_model_file(const ModelFile& file) {
  std::string out;
  for (const ImportDecl& i : file.imports) out += "import " + quote(i.path.text) + ";\n";
  for (const TypeDecl& t : file.types) {
    if (!out.empty()) out += "\n";
    print_type(out, t);
  }
  if (file.has_world) {
    out += "\nworld {\n";
    for (const WorldMount& m : file.world_mounts) out += "  mount " + m.name.text + " = " + print_expr(*m.value) + ";\n";
    out += "}\n";
  }
  if (!file.processes.empty()) out += "\n";
  for (const ProcessDecl& p : file.processes) {
    out += "process " + p.name.text + " : " + p.type.text;
    if (!p.overrides.empty()) {
      out += "(";
      for (std::size_t i = 0; i < p.overrides.size(); ++i) {
        out += (i ? ", " : "") + p.overrides[i].name.text + " = " + print_expr(*p.overrides[i].value);
      }
      out += ")";
    }
    out += " on " + place(p.place);
    if (p.program_path) {
      out += " runs " + quote(p.program_path->text) + ";\n";
    } else {
      out += " program {\n";
      if (p.inline_program) {
        for (const StmtPtr& s : p.inline_program->body) out += print_stmt(*s, 1);
      }
      out += "}\n";
    }
  }
  if (!file.obstacles.empty()) out += "\n";
  for (const ObstacleDecl& o : file.obstacles) {
    out += "obstacle " + o.name.text;
    if (o.place.component || o.place.mount) out += " on " + place(o.place);
    out += " = " + print_expr(*o.shape) + ";\n";
  }
  if (!file.connects.empty() || !file.touchings.empty()) out += "\n";
  for (const ConnectDecl& c : file.connects) {
    out += "connect " + c.from_component.text + "." + c.from_var.text + " to " + c.to_component.text + "." +
           c.to_input.text + ";\n";
  }
  for (const TouchingDecl& t : file.touchings) out += "touching " + t.first.text + ", " + t.second.text + ";\n";
  for (const InitialDecl& i : file.initials) {
    out += "\ninitial " + i.process.text + " {\n";
    for (const Assignment& a : i.values) out += "  " + a.var.text + " = " + print_expr(*a.value) + ";\n";
    out += "}\n";
  }
  for (const AnnotateDecl& a : file.annotates) {
    out += "\nannotate " + a.process.text + " {\n";
    for (const Annotation& an : a.annotations) out += "  " + names(an.labels) + ": " + print_expr(*an.formula) + ";\n";
    out += "}\n";
  }
  return out;
}

}  // namespace pgcd::frontend
