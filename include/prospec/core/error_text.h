// What an exception says to a user. libtorch's c10::Error::what() carries a C++ backtrace (tens
// of lines of frames); error_text() gives its message alone, on one line, for info/error logs
// and service answers. error_detail() is the whole text, backtrace included, for debug logs.
#pragma once

#include <exception>
#include <string>

namespace prospec::core {

std::string error_text(const std::exception& e);
std::string error_detail(const std::exception& e);

}  // namespace prospec::core
