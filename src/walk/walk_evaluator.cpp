/// \file walk_evaluator.cpp
/// The double-precision walk, compiled once here rather than in every translation unit that
/// includes walk_evaluator.hpp (its generated dynamics take most of a compile).
#include "biped7/walk/walk_evaluator.hpp"

namespace biped7 {

template class WalkEvaluator<double>;

}  // namespace biped7
