// Drives a running mujoco_sim (launched by sim_node.test) over ROS: lock-step ordering with
// nothing lost or doubled, refusal of bad actions, reset and describe services, clock, tf.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <deque>
#include <limits>
#include <map>

#include "prospec/Action.h"
#include "prospec/DescribeTask.h"
#include "prospec/Observation.h"
#include "prospec/ResetEpisode.h"

namespace {

class SimClient {
 public:
  SimClient() : nh_("mujoco_sim") {
    obs_sub_ = nh_.subscribe("observation", 1000, &SimClient::on_observation, this);
    clock_sub_ = ros::NodeHandle().subscribe("/clock", 100, &SimClient::on_clock, this);
    action_pub_ = nh_.advertise<prospec::Action>("action", 100);
    reset_ = nh_.serviceClient<prospec::ResetEpisode>("reset");
    describe_ = nh_.serviceClient<prospec::DescribeTask>("describe");
  }

  // Spins until `n` observations are queued or `seconds` pass.
  bool wait_for(size_t n, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (received_.size() < n && ros::WallTime::now() < end && ros::ok()) {
      ros::spinOnce();
      ros::WallDuration(0.0005).sleep();
    }
    return received_.size() >= n;
  }

  void wait_for_subscriber() {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(20);
    while (action_pub_.getNumSubscribers() == 0 && ros::WallTime::now() < end)
      ros::WallDuration(0.01).sleep();
  }

  prospec::Observation::ConstPtr pop() {
    auto obs = received_.front();
    received_.pop_front();
    return obs;
  }

  void send(uint64_t seq, std::vector<float> values) {
    prospec::Action a;
    a.seq = seq;
    a.values = std::move(values);
    action_pub_.publish(a);
  }

  size_t queued() const { return received_.size(); }
  int clock_messages = 0;
  ros::Time last_clock;
  ros::NodeHandle nh_;
  ros::ServiceClient reset_, describe_;

 private:
  // roscpp may deliver a latched message twice when a subscriber connects while the publisher
  // registers (both the registration reply and the master's update open a link): a lock-step
  // client drops observations whose seq it has seen. Only the latched first one may repeat.
  void on_observation(const prospec::Observation::ConstPtr& obs) {
    ++copies_[obs->seq];
    if (any_ && obs->seq <= newest_seq_) {
      if (obs->seq != first_seq_) ++repeated_after_start;
      return;
    }
    if (!any_) first_seq_ = obs->seq;
    any_ = true;
    newest_seq_ = obs->seq;
    received_.push_back(obs);
  }
  bool any_ = false;
  uint64_t first_seq_ = 0, newest_seq_ = 0;
  std::map<uint64_t, int> copies_;

 public:
  int repeated_after_start = 0;
  int copies(uint64_t seq) const {
    auto it = copies_.find(seq);
    return it == copies_.end() ? 0 : it->second;
  }
  void spin_for(double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end && ros::ok()) {
      ros::spinOnce();
      ros::WallDuration(0.001).sleep();
    }
  }

 private:
  void on_clock(const rosgraph_msgs::Clock::ConstPtr& c) {
    ++clock_messages;
    last_clock = c->clock;
  }
  std::deque<prospec::Observation::ConstPtr> received_;
  ros::Subscriber obs_sub_, clock_sub_;
  ros::Publisher action_pub_;
};

SimClient* client = nullptr;
prospec::Observation::ConstPtr latest;  // the observation the node waits an answer for

const std::vector<float> kGoodAction(6, 0.2f);

// Sends the answer to `latest` and returns the observation(s) it produced.
std::vector<prospec::Observation::ConstPtr> answer(const std::vector<float>& values) {
  client->send(latest->seq, values);
  std::vector<prospec::Observation::ConstPtr> out;
  if (!client->wait_for(1, 10)) return out;
  out.push_back(client->pop());
  if (out.back()->last) {  // the node resets at once: the first observation follows unasked
    if (client->wait_for(1, 10)) out.push_back(client->pop());
  }
  latest = out.back();
  return out;
}

TEST(MujocoSimNode, FirstObservationIsLatched) {
  ASSERT_TRUE(client->wait_for(1, 30)) << "no observation from mujoco_sim";
  latest = client->pop();
  EXPECT_EQ(latest->step, 0u);
  EXPECT_TRUE(latest->first);
  EXPECT_EQ(latest->state.size(), 24u);
  EXPECT_EQ(latest->image.width, 32u);
  EXPECT_EQ(latest->image.data.size(), 32u * 32 * 3);
  EXPECT_EQ(latest->image.encoding, "rgb8");
  EXPECT_EQ(latest->body_positions.size(), 7u);
  client->wait_for_subscriber();
}

TEST(MujocoSimNode, LockStepDeliversEveryObservationOnceInOrder) {
  int episodes_started = 0;
  for (int i = 0; i < 300; ++i) {
    const auto before = latest;
    const auto got = answer(kGoodAction);
    ASSERT_FALSE(got.empty()) << "no observation answered seq " << before->seq;
    uint64_t expected_seq = before->seq + 1;
    for (const auto& obs : got) {
      ASSERT_EQ(obs->seq, expected_seq++) << "lost or doubled observation";
      EXPECT_GT(obs->header.stamp, before->header.stamp);  // sim time never goes back
    }
    const auto& stepped = got.front();
    EXPECT_EQ(stepped->step, before->step + 1);
    EXPECT_EQ(stepped->episode, before->episode);
    EXPECT_EQ(stepped->last, stepped->step == 125u);
    EXPECT_FALSE(stepped->terminal);  // a time limit is not terminal
    EXPECT_EQ(stepped->discount, 1.0f);
    if (got.size() == 2) {
      EXPECT_TRUE(got[1]->first);
      EXPECT_EQ(got[1]->step, 0u);
      EXPECT_EQ(got[1]->episode, before->episode + 1);
      ++episodes_started;
    }
    ASSERT_TRUE(client->wait_for(0, 0));
  }
  EXPECT_EQ(episodes_started, 2);  // 300 steps cross two 125-step time limits
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();
  EXPECT_EQ(client->queued(), 0u) << "unasked observations arrived";
  EXPECT_EQ(client->repeated_after_start, 0) << "an observation was published twice";
}

// Sends something the node must refuse and checks nothing is stepped.
void expect_refused(uint64_t seq, const std::vector<float>& values, const char* what) {
  client->send(seq, values);
  EXPECT_FALSE(client->wait_for(1, 0.4)) << what << " was stepped";
  while (client->queued() > 0) client->pop();
}

TEST(MujocoSimNode, BadActionsAreRefusedWithoutAStep) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  expect_refused(latest->seq, std::vector<float>(5, 0.f), "a 5-value action");
  expect_refused(latest->seq, std::vector<float>(7, 0.f), "a 7-value action");
  expect_refused(latest->seq, {0, 0, nan, 0, 0, 0}, "a NaN action");
  expect_refused(latest->seq, {0, 0, 0, inf, 0, 0}, "an inf action");
  expect_refused(latest->seq - 1, kGoodAction, "a stale seq");
  expect_refused(latest->seq + 3, kGoodAction, "a future seq");
  // The observation is still waiting for its answer: a good one steps exactly once.
  const auto before = latest;
  client->send(before->seq, kGoodAction);
  client->send(before->seq, kGoodAction);  // doubled: must be ignored
  ASSERT_TRUE(client->wait_for(1, 5));
  latest = client->pop();
  EXPECT_EQ(latest->seq, before->seq + 1);
  EXPECT_FALSE(client->wait_for(1, 0.4)) << "a doubled action was stepped twice";
  // Out of range is clipped, not refused.
  const auto clipped = answer({5, -5, 5, -5, 5, -5});
  ASSERT_FALSE(clipped.empty());
  EXPECT_EQ(clipped.front()->seq, before->seq + 2);
}

// sim_node.test sets republish_after 1 s: an observation without a valid answer goes out again
// (same seq, same content) until answered; then it stops, and a second answer to it is ignored.
TEST(MujocoSimNode, AnUnansweredObservationIsPublishedAgainUntilAnswered) {
  const auto waiting = latest;
  const int before = client->copies(waiting->seq);
  client->spin_for(2.6);
  EXPECT_GE(client->copies(waiting->seq), before + 2) << "not published again";
  while (client->queued() > 0) client->pop();
  const auto produced = answer(kGoodAction);
  ASSERT_FALSE(produced.empty());
  EXPECT_EQ(produced.front()->seq, waiting->seq + 1);
  client->send(waiting->seq, kGoodAction);  // the answer to a republished copy: ignored
  const int after = client->copies(waiting->seq);
  client->spin_for(0.3);
  EXPECT_EQ(client->queued(), 0u) << "a second answer was stepped";
  EXPECT_EQ(client->copies(waiting->seq), after) << "published again after its answer";
  ASSERT_FALSE(answer(kGoodAction).empty());  // answered promptly: no republish in between
  EXPECT_EQ(latest->seq, waiting->seq + 2);
}

TEST(MujocoSimNode, ResetServiceStartsANewEpisode) {
  prospec::ResetEpisode srv;
  srv.request.use_seed = true;
  srv.request.seed = 42;
  ASSERT_TRUE(client->reset_.call(srv));
  EXPECT_TRUE(srv.response.success);
  EXPECT_EQ(srv.response.seq, latest->seq + 1);
  ASSERT_TRUE(client->wait_for(1, 5));
  const auto first = client->pop();
  EXPECT_EQ(first->seq, srv.response.seq);
  EXPECT_TRUE(first->first);
  EXPECT_EQ(first->step, 0u);
  EXPECT_EQ(first->episode, latest->episode + 1);
  EXPECT_GT(first->header.stamp, latest->header.stamp);
  // The old observation's answer is now stale.
  expect_refused(latest->seq, kGoodAction, "an answer to the pre-reset observation");
  latest = first;
  // The same seed gives the same start state.
  ASSERT_TRUE(client->reset_.call(srv));
  ASSERT_TRUE(client->wait_for(1, 5));
  const auto again = client->pop();
  EXPECT_EQ(again->state, first->state);
  latest = again;
  ASSERT_FALSE(answer(kGoodAction).empty());
}

TEST(MujocoSimNode, DescribeReportsTheTask) {
  prospec::DescribeTask srv;
  ASSERT_TRUE(client->describe_.call(srv));
  const auto& r = srv.response;
  EXPECT_EQ(r.task, "walker_walk");
  EXPECT_EQ(r.state_dim, 24u);
  EXPECT_EQ(r.action_dim, 6u);
  EXPECT_EQ(r.image_width, 32u);
  EXPECT_EQ(r.image_encoding, "rgb8");
  EXPECT_EQ(r.action_repeat, 8u);
  EXPECT_EQ(r.episode_length, 125u);
  EXPECT_NEAR(r.control_timestep, 0.2, 1e-12);
  EXPECT_TRUE(r.lock_step);
  ASSERT_EQ(r.action_low.size(), 6u);
  EXPECT_EQ(r.action_low[0], -1.f);
  EXPECT_EQ(r.body_names.size(), 7u);
}

TEST(MujocoSimNode, ClockTfAndRobotDescription) {
  // /clock and the observation travel on different connections: wait for the clock to catch up.
  const ros::WallTime clock_end = ros::WallTime::now() + ros::WallDuration(5);
  while (client->last_clock != latest->header.stamp && ros::WallTime::now() < clock_end) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  EXPECT_GT(client->clock_messages, 0);
  EXPECT_EQ(client->last_clock, latest->header.stamp);
  std::string urdf;
  ASSERT_TRUE(ros::param::get("robot_description", urdf));
  EXPECT_NE(urdf.find("<robot name=\"walker\""), std::string::npos);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  answer(kGoodAction);  // publish a fresh set of transforms while we listen
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5);
  while (!buffer.canTransform("world", "right_foot", ros::Time(0)) && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
    if (client->queued() == 0 && ros::WallTime::now() > end - ros::WallDuration(4))
      answer(kGoodAction);
  }
  ASSERT_TRUE(buffer.canTransform("world", "right_foot", ros::Time(0)));
  EXPECT_TRUE(buffer.canTransform("world", "left_knee_pivot", ros::Time(0)));
  EXPECT_TRUE(buffer.canTransform("world", "base_x", ros::Time(0)));
  EXPECT_TRUE(buffer.canTransform("world", latest->image.header.frame_id, ros::Time(0)));
  EXPECT_EQ(latest->image.header.frame_id, "side");
  EXPECT_EQ(latest->header.frame_id, "world");
  // Who publishes the bodies: the simulator itself (torso a child of world), or
  // robot_state_publisher from joint_states and the URDF (torso below the planar base links).
  std::string torso_parent;
  ASSERT_TRUE(buffer._getParent("torso", ros::Time(0), torso_parent));
  bool expect_rsp = false;
  ros::NodeHandle("~").param("expect_robot_state_publisher", expect_rsp, false);
  EXPECT_EQ(torso_parent, expect_rsp ? "base_z" : "world");
  // Either way, tf at the observation's stamp is MuJoCo's body position in that observation.
  prospec::DescribeTask describe;
  ASSERT_TRUE(client->describe_.call(describe));
  const auto& names = describe.response.body_names;
  for (const std::string body : {"torso", "right_foot", "left_leg"}) {
    const auto at = std::find(names.begin(), names.end(), body) - names.begin();
    ASSERT_LT(static_cast<size_t>(at), latest->body_positions.size()) << body;
    ASSERT_TRUE(buffer.canTransform("world", body, latest->header.stamp, ros::Duration(2))) << body;
    const auto tf = buffer.lookupTransform("world", body, latest->header.stamp);
    const auto& p = latest->body_positions[at];
    EXPECT_NEAR(tf.transform.translation.x, p.x, 1e-5) << body;
    EXPECT_NEAR(tf.transform.translation.y, p.y, 1e-5) << body;  // planar walker: 0
    EXPECT_NEAR(tf.transform.translation.z, p.z, 1e-5) << body;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_test_node");
  SimClient c;
  client = &c;
  return RUN_ALL_TESTS();
}
