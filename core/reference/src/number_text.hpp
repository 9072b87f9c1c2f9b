#pragma once
// A number as the references' validation messages print it.

#include <sstream>
#include <string>

namespace furrow::reference {

inline std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace furrow::reference
