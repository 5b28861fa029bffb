// The agent node's parameter list (agent_node_params.h) against what sets and documents its
// parameters: every key of config/agent.yaml, every parameter agent.launch gives the node and
// every prospec/<name> any launch or test file sets is on the list; every setting on the list
// is documented in config/agent.yaml or set by agent.launch. And the check the node runs at
// start finds a misspelt name.
#include "prospec/ros/agent_node_params.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace prospec::ros_bridge {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = PROSPEC_SOURCE_DIR;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::set<std::string> known() {
  std::set<std::string> names;
  for (const auto& p : agent_node_params()) names.insert(p.name);
  return names;
}

std::set<std::string> matches(const std::string& text, const std::regex& pattern) {
  std::set<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), pattern), end; it != end; ++it)
    out.insert((*it)[1]);
  return out;
}

std::set<std::string> agent_yaml_keys() {
  std::set<std::string> keys;
  for (const auto& kv : YAML::LoadFile((kSource / "config/agent.yaml").string()))
    keys.insert(kv.first.as<std::string>());
  return keys;
}

// The parameters launch/agent.launch sets inside the prospec node.
std::set<std::string> agent_launch_params() {
  const std::string text = read(kSource / "launch/agent.launch");
  const auto begin = text.find("name=\"prospec\"");
  const auto end = text.find("</node>", begin);
  const std::string node = text.substr(begin, end - begin);
  auto names = matches(node, std::regex(R"re(<param name="(\w+)")re"));
  for (const auto& n : matches(node, std::regex(R"re(<rosparam param="(\w+)")re"))) names.insert(n);
  return names;
}

TEST(AgentNodeParams, EverythingThatSetsOrDocumentsAParameterIsOnTheList) {
  const auto list = known();
  ASSERT_FALSE(agent_yaml_keys().empty());
  for (const auto& key : agent_yaml_keys())
    EXPECT_TRUE(list.count(key)) << "config/agent.yaml: " << key;
  ASSERT_FALSE(agent_launch_params().empty());
  for (const auto& name : agent_launch_params())
    EXPECT_TRUE(list.count(name)) << "launch/agent.launch: " << name;
  size_t files = 0;
  for (const auto* dir : {"launch", "test/ros"}) {
    for (const auto& entry : fs::directory_iterator(kSource / dir)) {
      const auto ext = entry.path().extension();
      if (ext != ".launch" && ext != ".test") continue;
      ++files;
      for (const auto& name :
           matches(read(entry.path()), std::regex(R"re(name="prospec/(\w+)")re"))) {
        EXPECT_TRUE(list.count(name)) << entry.path().filename().string() << ": prospec/" << name;
      }
    }
  }
  EXPECT_GT(files, 5u);
}

TEST(AgentNodeParams, EverySettingIsDocumentedOrSetWhereUsersLook) {
  const auto yaml = agent_yaml_keys();
  const auto launch = agent_launch_params();
  for (const auto& p : agent_node_params()) {
    if (!p.setting) continue;
    EXPECT_TRUE(yaml.count(p.name) || launch.count(p.name))
        << p.name << " is in neither config/agent.yaml nor launch/agent.launch";
  }
}

TEST(AgentNodeParams, AMisspeltNameIsFoundAndTheKnownOnesAreNot) {
  EXPECT_EQ(unknown_agent_params({"run_dir", "autosave_every", "camera/compressed/format",
                                  "probe_lr", "stats_perod"}),
            (std::vector<std::string>{"autosave_every", "stats_perod"}));
}

}  // namespace
}  // namespace prospec::ros_bridge
