#include "escape/core/format.hpp"

#include <charconv>
#include <system_error>

namespace escape {

std::string format_number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (ec != std::errc()) return std::to_string(value);  // cannot happen with 64 chars
  return std::string(buffer, end);
}

}  // namespace escape
