#include "prospec/core/config_field.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>

namespace prospec::core {
namespace {

// The shortest of 15 or 17 significant digits that reads back as `value`.
std::string number_text(double value) {
  for (int digits : {15, 17}) {
    std::ostringstream out;
    out.precision(digits);
    out << value;
    if (digits == 17 || std::stod(out.str()) == value) return out.str();
  }
  return "";
}

std::string interval_text(const ConfigRange& r) {
  const bool bounded_below = std::isfinite(r.low), bounded_above = std::isfinite(r.high);
  if (bounded_below && !bounded_above) return (r.low_open ? "> " : ">= ") + number_text(r.low);
  if (!bounded_below && bounded_above) return (r.high_open ? "< " : "<= ") + number_text(r.high);
  return std::string("in ") + (r.low_open ? "(" : "[") + number_text(r.low) + ", " +
         number_text(r.high) + (r.high_open ? ")" : "]");
}

std::string words_text(const std::vector<std::string>& words) {
  std::string text;
  for (size_t i = 0; i < words.size(); ++i) {
    if (i > 0) text += i + 1 == words.size() ? " or " : ", ";
    text += "'" + words[i] + "'";
  }
  return text;
}

}  // namespace

std::optional<std::string> ConfigRange::problem(const ConfigValue& value) const {
  if (const auto* text = std::get_if<std::string>(&value)) {
    if (name) {
      const bool ok = !text->empty() && std::all_of(text->begin(), text->end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
      if (ok) return std::nullopt;
      return "must be a name of letters, digits and '_', got '" + *text + "'";
    }
    if (words.empty()) return std::nullopt;
    for (const auto& word : words) {
      if (word == *text) return std::nullopt;
    }
    return "must be " + words_text(words) + ", got '" + *text + "'";
  }
  if (std::holds_alternative<bool>(value)) return std::nullopt;
  const double x = std::visit(
      [](const auto& v) -> double {
        if constexpr (std::is_arithmetic_v<std::decay_t<decltype(v)>>) {
          return static_cast<double>(v);
        } else {
          return 0;
        }
      },
      value);
  const bool above = low_open ? x > low : x >= low;
  const bool below = high_open ? x < high : x <= high;
  if (above && below) return std::nullopt;
  return "must be " + interval_text(*this) + (meaning.empty() ? "" : " (" + meaning + ")") +
         ", got " + config_value_text(value);
}

ConfigRange at_least(double low, std::string meaning) {
  ConfigRange r;
  r.low = low;
  r.meaning = std::move(meaning);
  return r;
}

ConfigRange at_most(double high, std::string meaning) {
  ConfigRange r;
  r.high = high;
  r.meaning = std::move(meaning);
  return r;
}

ConfigRange within(double low, double high) {
  ConfigRange r;
  r.low = low;
  r.high = high;
  return r;
}

ConfigRange above_up_to(double low, double high) {
  ConfigRange r = within(low, high);
  r.low_open = true;
  return r;
}

ConfigRange from_below(double low, double high) {
  ConfigRange r = within(low, high);
  r.high_open = true;
  return r;
}

ConfigRange positive() {
  ConfigRange r;
  r.low = 0;
  r.low_open = true;
  return r;
}

ConfigRange one_of(std::vector<std::string> words) {
  ConfigRange r;
  r.words = std::move(words);
  return r;
}

ConfigRange a_name() {
  ConfigRange r;
  r.name = true;
  return r;
}

ConfigRange any_value() { return {}; }

std::string config_value_text(const ConfigValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, double>) {
          return number_text(v);
        } else {
          return std::to_string(v);
        }
      },
      value);
}

const ConfigField* find_config_field(const std::string& section, const std::string& key) {
  for (const auto& field : config_fields()) {
    if (field.section == section && field.key == key) return &field;
  }
  return nullptr;
}

}  // namespace prospec::core
