// The abstract syntax of model files (docs/model-language.md).
//
// Formulas, terms, frames and shapes are all program expressions (ast.h Expr): a frame is a product of
// translate/rotx/roty/rotz calls after an optional frame name, a shape is a call of a shape constructor
// whose first argument is its frame. model_builtins.h names the constructors and their sorts, and
// model_check.h computes the sort of every expression. Keeping one expression type means the model
// printer and the solver read the same trees as the program tools.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/source.h"

namespace pgcd::frontend {

// A name as written, with its position (for diagnostics).
struct Name {
  std::string text;
  SourceRange range;
};

enum class Sort { Bool, Scalar, Point, Vector, Frame, Shape };
const char* sort_name(Sort sort);  // "bool", "scalar", ...

// `param h = 0.08;`
struct ParamDecl {
  Name name;
  ExprPtr value;
};

// `state theta between -pi and pi;` (lower and upper are both set or both null).
struct StateDecl {
  Name name;
  ExprPtr lower;
  ExprPtr upper;
};

// `def r1 = ...;`, `def folded = ...;`, `shape absCart(dxy, dxyz) = cylinder(...);`
struct MacroDecl {
  Name name;
  bool is_shape = false;
  std::vector<Name> params;
  ExprPtr body;
};

// `frame pose = root * translate(x, y, 0) * rotz(theta);` and `mount bed = ...;` (is_mount).
struct FrameDecl {
  Name name;
  bool is_mount = false;
  ExprPtr value;
};

enum class FootprintRole { Own, Abstract, Pre, Inv, Post };
const char* footprint_role_name(FootprintRole role);  // "own", "abstract", "pre", "inv", "post"

struct FootprintDecl {
  SourceRange range;
  FootprintRole role = FootprintRole::Own;
  ExprPtr shape;
};

// `trajectory x(s) = e;`: the concrete behaviour of a modified variable for the runtime, e a function
// of the normalised time s in [0, 1] (its name is the user's), the start values, the arguments and
// constants. The verifier does not use it: its VCs cover every behaviour within inv and post.
struct TrajectoryDecl {
  SourceRange range;
  Name var;
  Name time;
  ExprPtr value;
};

struct MotionParam {
  Name name;
  Sort sort = Sort::Scalar;      // Scalar, Point or Vector
  std::optional<Name> frame;     // `in world`; default: the type's root frame (points and vectors only)
};

struct MotionDecl {
  Name name;
  std::vector<MotionParam> params;
  std::optional<std::vector<Name>> modifies;  // nullopt: not written (every state variable)
  SourceRange modifies_range;
  ExprPtr pre, inv, post;                     // null: not written (true)
  // Written footprints by role (Pre, Inv, Post); `footprint = S` writes all three from one shape,
  // recorded once with `all_roles` set so that the printer gives back what was written.
  std::vector<FootprintDecl> footprints;
  bool footprint_all_roles = false;           // footprints[0] is the shared one
  ExprPtr duration_min, duration_max;         // `duration d`: max null; null/null: one round
  SourceRange duration_range;                 // of the `duration` item, when written
  std::vector<TrajectoryDecl> trajectories;   // at most one per variable
};

struct TypeDecl {
  Name name;
  std::optional<Name> base;  // `extends`
  std::vector<ParamDecl> params;
  std::vector<StateDecl> states;
  std::vector<Name> inputs;
  std::vector<ExprPtr> invariants;
  std::vector<MacroDecl> macros;
  std::vector<FrameDecl> frames;           // frames and mounts, in order
  std::vector<FootprintDecl> footprints;   // Own and Abstract
  std::vector<MotionDecl> motions;
};

// Where a component is attached: `world`, `world.m1` or `Cart.bed`.
struct Place {
  SourceRange range;
  std::optional<Name> component;  // nullopt: the world
  std::optional<Name> mount;      // nullopt: the component's frame itself (only for the world)
};

struct ProcessDecl {
  Name name;
  Name type;
  std::vector<ParamDecl> overrides;  // `: Cart(h = 0.1)`
  Place place;
  std::optional<Name> program_path;  // `runs "arm.pgcd"` (text is the path as written)
  std::optional<Program> inline_program;
};

struct ObstacleDecl {
  Name name;
  Place place;
  ExprPtr shape;
};

struct WorldMount {
  Name name;
  ExprPtr value;
};

struct ConnectDecl {
  SourceRange range;
  Name from_component, from_var, to_component, to_input;
};

struct TouchingDecl {
  SourceRange range;
  Name first, second;
};

struct Assignment {
  Name var;
  ExprPtr value;
};

struct InitialDecl {
  Name process;
  std::vector<Assignment> values;
};

struct Annotation {
  std::vector<Name> labels;
  ExprPtr formula;
};

struct AnnotateDecl {
  Name process;
  std::vector<Annotation> annotations;
};

struct ImportDecl {
  Name path;  // as written, relative to the importing file
};

// One parsed model file, in source order within each kind.
struct ModelFile {
  SourceFilePtr file;
  std::vector<ImportDecl> imports;
  std::vector<TypeDecl> types;
  std::vector<WorldMount> world_mounts;
  SourceRange world_range;  // of the first `world` block, if any
  bool has_world = false;
  std::vector<ProcessDecl> processes;
  std::vector<ObstacleDecl> obstacles;
  std::vector<ConnectDecl> connects;
  std::vector<TouchingDecl> touchings;
  std::vector<InitialDecl> initials;
  std::vector<AnnotateDecl> annotates;
};

// A model with its imports resolved: the given file and every file it imports (transitively, each once,
// imported files before their importers), plus the programs of its processes.
struct Model {
  std::vector<std::unique_ptr<ModelFile>> files;  // files.back() is the main file
  // The programs read from files (`runs`), by process name; inline programs stay in their ProcessDecl.
  std::map<std::string, Program> program_files;

  // The program process `p` of the main file runs (null if it could not be loaded).
  const Program* program(const ProcessDecl& p) const {
    if (p.inline_program) return &*p.inline_program;
    const auto it = program_files.find(p.name.text);
    return it == program_files.end() ? nullptr : &it->second;
  }
};

}  // namespace pgcd::frontend
