#include "prospec/core/error_text.h"

#include <c10/util/Exception.h>

namespace prospec::core {

std::string error_text(const std::exception& e) {
  const auto* torch_error = dynamic_cast<const c10::Error*>(&e);
  std::string text = torch_error ? torch_error->what_without_backtrace() : e.what();
  // One line: inner newlines become "; ", trailing whitespace goes.
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

std::string error_detail(const std::exception& e) { return e.what(); }

}  // namespace prospec::core
