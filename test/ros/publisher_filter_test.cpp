// Who may publish to a node (no ROS needed): the allowed list, "*", the refusal line.
#include <gtest/gtest.h>

#include "prospec/ros/publisher_filter.h"

namespace prospec::ros_bridge {
namespace {

TEST(PublisherFilter, AllowsOnlyTheListedNodes) {
  PublisherFilter filter({"/mujoco_sim", "/robot_driver"});
  EXPECT_TRUE(filter.allows("/mujoco_sim"));
  EXPECT_TRUE(filter.allows("/robot_driver"));
  EXPECT_FALSE(filter.allows("/intruder"));
  EXPECT_FALSE(filter.allows("mujoco_sim"));  // names are compared resolved
  EXPECT_FALSE(filter.allows(""));
  EXPECT_EQ(filter.allowed_list(), "/mujoco_sim, /robot_driver");
  EXPECT_FALSE(PublisherFilter().allows("/mujoco_sim"));
  EXPECT_EQ(PublisherFilter().allowed_list(), "nobody");
}

TEST(PublisherFilter, StarAllowsEveryone) {
  PublisherFilter filter({"*"});
  EXPECT_TRUE(filter.allows("/anyone"));
  EXPECT_TRUE(filter.allows(""));
  EXPECT_EQ(filter.allowed_list(), "any publisher");
}

TEST(PublisherFilter, RefusalIsOneLineNamingThePublisherAndCounts) {
  PublisherFilter filter({"/prospec"});
  auto line = filter.refuse("action for seq 7", "/intruder", "~allowed_action_publishers");
  EXPECT_EQ(line,
            "refused action for seq 7 from /intruder: only /prospec may publish it (parameter "
            "~allowed_action_publishers); 1 refused from it so far");
  filter.refuse("action for seq 8", "/intruder", "~allowed_action_publishers");
  line = filter.refuse("action for seq 9", "/other", "~allowed_action_publishers");
  EXPECT_NE(line.find("1 refused from it"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(filter.refused(), 3u);
  EXPECT_EQ(filter.refused_from("/intruder"), 2u);
  EXPECT_EQ(filter.refused_from("/prospec"), 0u);
}

TEST(SplitNames, CommasAndSpaces) {
  EXPECT_EQ(split_names("a, b  c,,d"), (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_TRUE(split_names(" , ").empty());
}

}  // namespace
}  // namespace prospec::ros_bridge
