#include "prospec/ros/publisher_filter.h"

#include <algorithm>
#include <sstream>

namespace prospec::ros_bridge {

PublisherFilter::PublisherFilter(std::vector<std::string> allowed) : allowed_(std::move(allowed)) {
  any_ = std::find(allowed_.begin(), allowed_.end(), "*") != allowed_.end();
}

bool PublisherFilter::allows(const std::string& publisher) const {
  return any_ || std::find(allowed_.begin(), allowed_.end(), publisher) != allowed_.end();
}

std::string PublisherFilter::refuse(const std::string& what, const std::string& publisher,
                                    const std::string& param) {
  ++refused_;
  const uint64_t count = ++refused_by_[publisher];
  return "refused " + what + " from " + (publisher.empty() ? "an unnamed publisher" : publisher) +
         ": only " + allowed_list() + " may publish it (parameter " + param + "); " +
         std::to_string(count) + " refused from it so far";
}

uint64_t PublisherFilter::refused_from(const std::string& publisher) const {
  auto it = refused_by_.find(publisher);
  return it == refused_by_.end() ? 0 : it->second;
}

std::string PublisherFilter::allowed_list() const {
  if (any_) return "any publisher";
  if (allowed_.empty()) return "nobody";
  std::string out;
  for (const auto& name : allowed_) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::vector<std::string> split_names(const std::string& text) {
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream in(spaced);
  std::vector<std::string> out;
  for (std::string name; in >> name;) out.push_back(name);
  return out;
}

}  // namespace prospec::ros_bridge
