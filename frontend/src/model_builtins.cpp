#include "pgcd/frontend/model_builtins.h"

#include <map>
#include <string>

namespace pgcd::frontend {
namespace {

constexpr Sort S = Sort::Scalar;
constexpr Sort P = Sort::Point;
constexpr Sort V = Sort::Vector;
constexpr Sort F = Sort::Frame;
constexpr Sort H = Sort::Shape;
constexpr Sort B = Sort::Bool;

const std::map<std::string, std::vector<Signature>, std::less<>>& table() {
  static const std::map<std::string, std::vector<Signature>, std::less<>> kTable = {
      // shapes
      {"box", {{H, {F, P, V}}, {H, {F, P, V, S, S, S}}}},
      {"box_corners", {{H, {F, P, P}}, {H, {F, P, P, S, S, S}}}},
      {"cylinder", {{H, {F, S, S}}, {H, {F, S, S, S}}}},
      {"sphere", {{H, {F, S}}}},
      {"halfsphere", {{H, {F, S}}}},
      {"capsule", {{H, {F, S, S}}}},
      {"hexprism", {{H, {F, S, S, S}}}},
      {"prism", {{H, {F, S, P, P, P}, true}}},
      {"hull", {{H, {H}, true, true}}},
      {"union", {{H, {H}, true}}},
      {"ring", {{H, {F, S, S, S}}}},
      {"sector", {{H, {F, S, S, S, S, S}}}},
      // frame factors
      {"translate", {{F, {S, S, S}}, {F, {V}}}},
      {"rotx", {{F, {S}}}},
      {"roty", {{F, {S}}}},
      {"rotz", {{F, {S}}}},
      // scalar functions
      {"sin", {{S, {S}}}},
      {"cos", {{S, {S}}}},
      {"tan", {{S, {S}}}},
      {"abs", {{S, {S}}}},
      {"sqrt", {{S, {S}}}},
      {"atan2", {{S, {S, S}}}},
      {"min", {{S, {S, S}, true}}},
      {"max", {{S, {S, S}, true}}},
      {"dist", {{S, {P, P}}}},
      {"norm", {{S, {V}}}},
      {"dot", {{S, {V, V}}}},
      {"xcoord", {{S, {P}}, {S, {P, F}}}},
      {"ycoord", {{S, {P}}, {S, {P, F}}}},
      {"zcoord", {{S, {P}}, {S, {P, F}}}},
      // points, vectors, frames
      {"point", {{P, {S, S, S}}, {P, {F, S, S, S}}}},
      {"vector", {{V, {S, S, S}}, {V, {F, S, S, S}}}},
      {"origin", {{P, {F}}}},
      {"xaxis", {{V, {F}}}},
      {"yaxis", {{V, {F}}}},
      {"zaxis", {{V, {F}}}},
      {"inside", {{B, {P, H}}}},
      // the value of a state variable when the current motion started
      {"start", {{S, {S}}}},
  };
  return kTable;
}

}  // namespace

std::optional<ShapeKind> shape_kind(std::string_view callee) {
  static const std::map<std::string, ShapeKind, std::less<>> kShapes = {
      {"box", ShapeKind::Box},         {"box_corners", ShapeKind::BoxCorners}, {"cylinder", ShapeKind::Cylinder},
      {"sphere", ShapeKind::Sphere},   {"halfsphere", ShapeKind::HalfSphere},  {"capsule", ShapeKind::Capsule},
      {"hexprism", ShapeKind::HexPrism}, {"prism", ShapeKind::Prism},          {"hull", ShapeKind::Hull},
      {"union", ShapeKind::Union},     {"ring", ShapeKind::Ring},              {"sector", ShapeKind::Sector},
  };
  const auto it = kShapes.find(callee);
  if (it == kShapes.end()) return std::nullopt;
  return it->second;
}

const char* shape_name(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box: return "box";
    case ShapeKind::BoxCorners: return "box_corners";
    case ShapeKind::Cylinder: return "cylinder";
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::HalfSphere: return "halfsphere";
    case ShapeKind::Capsule: return "capsule";
    case ShapeKind::HexPrism: return "hexprism";
    case ShapeKind::Prism: return "prism";
    case ShapeKind::Hull: return "hull";
    case ShapeKind::Union: return "union";
    case ShapeKind::Ring: return "ring";
    case ShapeKind::Sector: return "sector";
  }
  return "shape";
}

std::optional<TransformKind> transform_kind(std::string_view callee) {
  if (callee == "translate") return TransformKind::Translate;
  if (callee == "rotx") return TransformKind::RotX;
  if (callee == "roty") return TransformKind::RotY;
  if (callee == "rotz") return TransformKind::RotZ;
  return std::nullopt;
}

const std::vector<Signature>& builtin_signatures(std::string_view callee) {
  static const std::vector<Signature> kNone;
  const auto it = table().find(callee);
  return it == table().end() ? kNone : it->second;
}

}  // namespace pgcd::frontend
