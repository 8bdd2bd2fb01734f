#pragma once
// format_number: the shortest text that reads back to the same double ("1.4" for 7/5,
// "1e-06" style exponents for small values), for messages and text output. std::to_string
// prints 6 decimals, which turns an energy of 1e-7 into "0.000000".

#include <concepts>
#include <string>

namespace escape {

std::string format_number(double value);

// Integers (counts, indices, sizes) as they are, so one name serves every number in a message.
template <std::integral Integer>
std::string format_number(Integer value) {
  return std::to_string(value);
}

}  // namespace escape
