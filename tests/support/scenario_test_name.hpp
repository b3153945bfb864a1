#pragma once
// GoogleTest's name for a test parameterized by a scenario's file name: the name with '-' as '_'
// (GoogleTest allows only letters, digits and '_').
#include <string>

namespace biped7::testing {

struct ScenarioTestName {
  template <class ParamInfo>
  std::string operator()(const ParamInfo& info) const {
    std::string name = info.param;
    for (char& c : name)
      if (c == '-') c = '_';
    return name;
  }
};

}  // namespace biped7::testing
