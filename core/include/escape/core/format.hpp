#pragma once
// format_number: the shortest text that reads back to the same double ("1.4" for 7/5,
// "1e-06" style exponents for small values), for messages and text output. std::to_string
// prints 6 decimals, which turns an energy of 1e-7 into "0.000000".

#include <string>

namespace escape {

std::string format_number(double value);

}  // namespace escape
