// The built-in vocabulary of model expressions (docs/model-language.md §2-§4): shape constructors,
// frame transforms and functions, with their signatures. The checker uses it to compute sorts; the
// geometry uses the same kinds to evaluate, so the two cannot disagree on a name.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "pgcd/frontend/model_ast.h"

namespace pgcd::frontend {

enum class ShapeKind { Box, BoxCorners, Cylinder, Sphere, HalfSphere, Capsule, HexPrism, Prism, Hull, Union, Ring, Sector };
std::optional<ShapeKind> shape_kind(std::string_view callee);
const char* shape_name(ShapeKind kind);

// Factors of a frame product: `root * translate(x, y, z) * rotz(theta)`.
enum class TransformKind { Translate, RotX, RotY, RotZ };
std::optional<TransformKind> transform_kind(std::string_view callee);

// One overload of a built-in: fixed parameter sorts; when `repeat` is set, the last parameter may
// repeat (at least `params.size()` arguments in all). Hull's arguments are points or shapes and are
// marked with Sort::Shape plus `points_allowed`.
struct Signature {
  Sort result = Sort::Scalar;
  std::vector<Sort> params;
  bool repeat = false;
  bool points_allowed = false;
};

// Every overload of `callee` (empty if it is no built-in). Overloads differ in their argument count.
const std::vector<Signature>& builtin_signatures(std::string_view callee);

// Names with a fixed meaning in every scope: `pi`, `root`, `world`.
inline constexpr std::string_view kPi = "pi";
inline constexpr std::string_view kRootFrame = "root";
inline constexpr std::string_view kWorldFrame = "world";

}  // namespace pgcd::frontend
