// Strata's one exception type: thrown at the core's boundary (scene validation,
// commit, session set-up) with a message that names the object and the problem.
// The bindings turn it into a Python ValueError.
#pragma once

#include <stdexcept>
#include <string>

namespace strata {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace strata
