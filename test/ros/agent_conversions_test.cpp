// The agent node's message conversions without a ROS master: an observation's image (row
// padding, encodings, sizes that do not add up), its stamp, and the realised-track markers.
#include <gtest/gtest.h>

#include <sensor_msgs/image_encodings.h>

#include "prospec/ros/agent_conversions.h"

namespace prospec::ros_bridge {
namespace {

prospec::Observation image_observation(uint32_t width, uint32_t height, uint32_t step) {
  prospec::Observation msg;
  msg.seq = 4;
  msg.header.stamp = ros::Time(12, 500000000);
  msg.state = {1.f, 2.f};
  msg.image.encoding = sensor_msgs::image_encodings::RGB8;
  msg.image.width = width;
  msg.image.height = height;
  msg.image.step = step;
  msg.image.data.resize(static_cast<size_t>(step) * height);
  for (size_t i = 0; i < msg.image.data.size(); ++i) msg.image.data[i] = static_cast<uint8_t>(i);
  return msg;
}

TEST(ToAgentInput, CopiesRowsWithoutTheirPadding) {
  const uint32_t width = 3, height = 2, step = 3 * width + 5;  // 5 bytes of padding per row
  const auto msg = image_observation(width, height, step);
  agent::AgentInput in;
  ASSERT_FALSE(to_agent_input(msg, in));
  EXPECT_EQ(in.seq, 4u);
  EXPECT_DOUBLE_EQ(in.stamp, 12.5);
  EXPECT_EQ(in.image_width, 3);
  EXPECT_EQ(in.image_height, 2);
  ASSERT_EQ(in.image.size(), 3u * width * height);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < 3 * width; ++x)
      EXPECT_EQ(in.image[y * 3 * width + x], msg.image.data[y * step + x]) << y << " " << x;
  }
}

TEST(ToAgentInput, TakesUnpaddedRowsAsTheyAre) {
  const auto msg = image_observation(4, 3, 12);
  agent::AgentInput in;
  ASSERT_FALSE(to_agent_input(msg, in));
  EXPECT_EQ(in.image, msg.image.data);
}

TEST(ToAgentInput, RefusesOtherEncodingsAndSizesThatDoNotAddUp) {
  agent::AgentInput in;
  auto msg = image_observation(4, 3, 12);
  msg.image.encoding = sensor_msgs::image_encodings::BGR8;
  EXPECT_EQ(to_agent_input(msg, in).value_or(""), "image encoding is 'bgr8', expected rgb8");
  msg = image_observation(4, 3, 12);
  msg.image.data.pop_back();
  EXPECT_NE(to_agent_input(msg, in).value_or("").find("does not match its 4x3 rgb8 size"),
            std::string::npos);
  msg = image_observation(4, 3, 12);
  msg.image.step = 11;  // shorter than a row
  msg.image.data.resize(11 * 3);
  EXPECT_TRUE(to_agent_input(msg, in));
}

TEST(ToAgentInput, AStateOnlyObservationHasNoImage) {
  prospec::Observation msg;
  msg.state = {0.5f};
  agent::AgentInput in;
  in.image = {1, 2, 3};  // from an earlier observation
  ASSERT_FALSE(to_agent_input(msg, in));
  EXPECT_TRUE(in.image.empty());
  EXPECT_EQ(in.state, std::vector<float>{0.5f});
}

TEST(RealisedMarkers, EachTrackBesideTheImaginedOneItAnswers) {
  agent::RealisedTrack track;
  track.imagined = {{0, 0, 1}, {0.1, 0, 1.1}};
  track.realised = {{0, 0, 1}, {0.2, 0, 0.9}};
  MarkerStyle style;
  const auto array = to_realised_marker_array({track, track}, ros::Time(3), style);
  ASSERT_EQ(array.markers.size(), 5u);  // DELETEALL, then two strips per track
  EXPECT_EQ(array.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(array.markers[1].ns, "realised");
  EXPECT_EQ(array.markers[2].ns, "answered");
  EXPECT_EQ(array.markers[3].id, 1);
  EXPECT_DOUBLE_EQ(array.markers[1].points[1].x, 0.2);
  EXPECT_DOUBLE_EQ(array.markers[2].points[1].z, 1.1);
  EXPECT_FLOAT_EQ(array.markers[1].color.b, style.realised_colour.b);
  EXPECT_DOUBLE_EQ(array.markers[2].pose.orientation.w, 1.0);
}

}  // namespace
}  // namespace prospec::ros_bridge
