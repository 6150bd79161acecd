// The message of the std::invalid_argument that f throws ("" when it throws none): the tests
// compare the errors of bad input word for word.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
