// core::TaskDescription <-> the DescribeTask service, both ways: what every node that offers a
// task (mujoco_sim, observation_assembler) answers and what the agent reads from the answer.
#pragma once

#include "prospec/DescribeTask.h"
#include "prospec/core/task_description.h"

namespace prospec::ros_bridge {

void fill_describe_response(const core::TaskDescription& spec, bool lock_step,
                            prospec::DescribeTask::Response& res);

core::TaskDescription to_task_description(const prospec::DescribeTask::Response& res);

}  // namespace prospec::ros_bridge
