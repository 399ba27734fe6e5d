#include "pgcd/frontend/model_ast.h"

namespace pgcd::frontend {

const char* sort_name(Sort sort) {
  switch (sort) {
    case Sort::Bool: return "formula";
    case Sort::Scalar: return "scalar";
    case Sort::Point: return "point";
    case Sort::Vector: return "vector";
    case Sort::Frame: return "frame";
    case Sort::Shape: return "shape";
  }
  return "?";
}

const char* footprint_role_name(FootprintRole role) {
  switch (role) {
    case FootprintRole::Own: return "own";
    case FootprintRole::Abstract: return "abstract";
    case FootprintRole::Pre: return "pre";
    case FootprintRole::Inv: return "inv";
    case FootprintRole::Post: return "post";
  }
  return "?";
}

}  // namespace pgcd::frontend
