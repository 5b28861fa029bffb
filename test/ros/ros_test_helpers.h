// Helpers of the rostest nodes that drive a running launch: waiting for a condition, and the
// process id of a node (for the tests that kill one).
#pragma once

#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpc.h>

#include <functional>
#include <string>

namespace prospec::test {

// Polls `done` every `poll` seconds (wall) until it holds or `seconds` have passed; its last
// value.
inline bool wait_for(const std::function<bool()>& done, double seconds, double poll = 0.01) {
  const auto end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(poll).sleep();
  }
  return done();
}

// From the node's own XML-RPC API (getPid, found through the master); 0 if it cannot be asked.
inline int node_pid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return 0;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return 0;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) || pid_result.size() < 3 ||
      static_cast<int>(pid_result[0]) != 1) {
    return 0;
  }
  return static_cast<int>(pid_result[2]);
}

}  // namespace prospec::test
