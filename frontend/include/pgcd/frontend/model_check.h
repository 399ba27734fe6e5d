// Semantic checks of a loaded model (docs/model-language.md §5, §7) and the resolved view that the
// checker and the geometry consume: each type flattened along `extends` (derived definitions win), each
// process with its type, parent, mount and program, every expression's sort.
//
// All pointers point into the Model given to check_model, which must outlive the ModelInfo.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_ast.h"

namespace pgcd::frontend {

struct ResolvedType {
  const TypeDecl* decl = nullptr;
  std::vector<const TypeDecl*> chain;                       // base first, decl last
  std::map<std::string, const ParamDecl*> params;           // the most derived definition of each
  std::vector<const StateDecl*> states;                     // base's first, in declaration order
  std::vector<const Name*> inputs;
  std::vector<const Expr*> invariants;                      // of every type in the chain
  std::map<std::string, const MacroDecl*> macros;           // defs and shapes, most derived
  std::vector<const FrameDecl*> frames;                     // frames and mounts, declaration order
  std::map<std::string, const FrameDecl*> frame_by_name;
  const FootprintDecl* own = nullptr;                       // most derived; null if none
  const FootprintDecl* abstract = nullptr;                  // most derived; null if none
  std::map<std::string, const MotionDecl*> motions;

  const StateDecl* state(std::string_view name) const;
  bool has_input(std::string_view name) const;
};

struct ResolvedProcess {
  const ProcessDecl* decl = nullptr;
  const ResolvedType* type = nullptr;
  std::map<std::string, const Expr*> param_values;  // every parameter, process overrides applied
  std::string parent;                               // a process name, or "" for the world
  std::string mount;                                // a mount of the parent; "" for the world frame
  const Program* program = nullptr;                 // null if the process has none
  const AnnotateDecl* annotations = nullptr;        // may be null
  const InitialDecl* initial = nullptr;             // may be null
};

struct ModelInfo {
  std::map<std::string, ResolvedType> types;
  std::vector<ResolvedProcess> processes;                    // every parent before its children
  std::map<std::string, const WorldMount*> world_mounts;
  std::vector<const ObstacleDecl*> obstacles;
  std::set<std::pair<std::string, std::string>> touching;    // both orders
  // `connect P.v to Q.w`: (Q, w) -> (P, v). Q's input w equals P's state v at every moment (SEMANTICS §1).
  std::map<std::pair<std::string, std::string>, std::pair<std::string, std::string>> connections;
  std::unordered_map<const Expr*, Sort> sorts;               // every checked expression
  // The file each checked expression (and every node below it) is written in: an expression of a type
  // lives in the file of that type, which may be an imported one, so the main file would be wrong.
  std::unordered_map<const Expr*, SourceFilePtr> files;

  const ResolvedProcess* process(std::string_view name) const;
  // The file `e` is written in; null for an expression the model check never saw (one built by a tool
  // or a test rather than read from a model file).
  SourceFilePtr file_of(const Expr& e) const;
};

// An error about expression `e` of the model, at its file and position: the errors that only evaluating
// the model finds (no symbolic form, definitions nested too deeply) are diagnostics like the checks'.
Diagnostic error_at(const ModelInfo& info, const Expr& e, std::string message);

// The footprint written for `role` (Pre, Inv or Post) of a motion: the role's own `footprint pre = S`,
// else the shared `footprint = S`; null when neither is written (the type's abstract footprint, else its
// own footprint, applies: docs/model-language.md §5).
const Expr* motion_footprint(const MotionDecl& motion, FootprintRole role);

// The formula `annotate P { L: f; }` attaches to label `label` of process `p`; null when it has none.
const Expr* annotation_at(const ResolvedProcess& p, std::string_view label);

// The state variables a motion may change: its `modifies` list, or every state variable of the type.
std::set<std::string> modified_states(const ResolvedType& type, const MotionDecl& motion);

// Checks everything semantic; reports each problem at its position. Returns nullopt if there was an
// error (warnings allowed).
std::optional<ModelInfo> check_model(const Model& model, Diagnostics& diags);

}  // namespace pgcd::frontend
