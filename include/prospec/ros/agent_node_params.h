// Every private parameter of prospec_agent, each once: its name and what it is for. The values
// and their defaults are config/agent.yaml's (loaded by launch/agent.launch; the launch-file
// conveniences are set there from its arguments). The node says, in one line each, which
// parameters in its namespace are none of these (a misspelt name would otherwise be ignored
// without a word), and test/ros/agent_node_params_test.cpp checks config/agent.yaml and every
// launch and test file that sets one against this list.
#pragma once

#include <string>
#include <vector>

namespace prospec::ros_bridge {

struct NodeParam {
  const char* name;
  const char* what;     // one line
  bool setting = true;  // false: written by the node or a library it uses, not set by users
};

const std::vector<NodeParam>& agent_node_params();

// Of `names` (private parameter names, relative to the node: "run_dir", "camera/format"), the
// ones whose first component is no parameter of the list.
std::vector<std::string> unknown_agent_params(const std::vector<std::string>& names);

}  // namespace prospec::ros_bridge
