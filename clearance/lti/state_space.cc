#include "clearance/lti/state_space.h"

#include <algorithm>

namespace clearance {
namespace {

void FillNames(std::vector<std::string>* names, int count, const char* prefix, const char* what) {
  if (names->empty()) {
    for (int i = 0; i < count; ++i) names->push_back(prefix + std::to_string(i));
  } else if (static_cast<int>(names->size()) != count) {
    throw std::invalid_argument(std::string("StateSpace: ") + what + " names: expected " +
                                std::to_string(count) + ", got " + std::to_string(names->size()));
  }
}

int Find(const std::vector<std::string>& names, const std::string& name, const char* what) {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::out_of_range(std::string("StateSpace: no ") + what + " named '" + name + "'");
  return static_cast<int>(it - names.begin());
}

}  // namespace

void StateSpace::Validate() {
  const auto n = a.rows();
  if (a.cols() != n) throw std::invalid_argument("StateSpace: A must be square");
  if (b.rows() != n) throw std::invalid_argument("StateSpace: B must have as many rows as A");
  if (c.cols() != n) throw std::invalid_argument("StateSpace: C must have as many columns as A");
  if (d.rows() != c.rows() || d.cols() != b.cols())
    throw std::invalid_argument("StateSpace: D must be (outputs x inputs)");
  if (!a.allFinite() || !b.allFinite() || !c.allFinite() || !d.allFinite())
    throw std::invalid_argument("StateSpace: matrices contain non-finite entries");
  FillNames(&state_names, num_states(), "x", "state");
  FillNames(&input_names, num_inputs(), "u", "input");
  FillNames(&output_names, num_outputs(), "y", "output");
}

int StateSpace::InputIndex(const std::string& name) const { return Find(input_names, name, "input"); }
int StateSpace::OutputIndex(const std::string& name) const { return Find(output_names, name, "output"); }
int StateSpace::StateIndex(const std::string& name) const { return Find(state_names, name, "state"); }

}  // namespace clearance
