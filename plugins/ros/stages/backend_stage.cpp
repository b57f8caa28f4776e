#include "stages.h"

#include "baxter_executor.h"

namespace pipeline::rosbridge {

BaxterBackend::BaxterBackend()
    : Stage("ros.baxter",
            "A real Baxter over ROS 1 as the execution backend of baxter.execute: planned trajectories go out as "
            "baxter_core_msgs/JointCommand (position mode) at the trajectory's own rate, gripper changes as "
            "EndEffectorCommand grip/release; joint states and the wrist wrench come back and feed the bottom-up "
            "planner's observation; the lid's state is the operator's std_msgs/Bool on task_complete_topic. Refuses "
            "to start without a master (connect_timeout), stops the arm with a zero-velocity command on cancellation "
            "or when the joint states stop.") {}

void BaxterBackend::run(Context& ctx) const {
  BaxterRosOptions o;
  o.master_uri = ctx.param(master_uri);
  o.side = ctx.param(side);
  o.joint_command = ctx.param(joint_command_topic);
  o.joint_states = ctx.param(joint_states_topic);
  o.wrench = ctx.param(wrench_topic);
  o.wrench_type = wrench_type_from_name(ctx.param(wrench_type));
  o.gripper_command = ctx.param(gripper_topic);
  o.gripper_id = static_cast<uint32_t>(ctx.param(gripper_id));
  o.gripper_joint = ctx.param(gripper_joint);
  o.task_complete = ctx.param(task_complete_topic);
  o.connect_timeout = ctx.param(connect_timeout);
  o.state_timeout = ctx.param(state_timeout);
  o.max_start_error = ctx.param(max_start_error);
  auto b = std::make_shared<const BaxterRosBackend>(o);
  ctx.log().info("{}", b->describe());
  ctx.set(backend, std::shared_ptr<const ExecutionBackend>(b));
}

}  // namespace pipeline::rosbridge
