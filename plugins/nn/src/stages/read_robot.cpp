#include "common.h"
#include "robot_csv.h"

#include <pipe/context.h>

#include <set>

namespace pipeline::nn {

ReadRobotTrials::ReadRobotTrials()
    : Stage("nn.read_robot",
            "Reads Baxter execution logs (header-less CSV: sec, nsec, Fx, Fy, Fz, Tx, Ty, Tz, gripper, action; one "
            "file per successful trial) and cuts each at label changes into action instances. Each instance becomes "
            "one row with the robot state when the next action began (its post-condition; the last row of the file "
            "for the last instance), the action and the next action (\"end\" after the last). Forces in N, torques "
            "in N m, the gripper in the recordings' 0..255 units.") {}

void ReadRobotTrials::run(Context& ctx) const {
  const RobotSamples s = read_robot_trials(ctx.param(directory), ctx.param(pattern));
  ctx.log().info("{} robot action instances from {} trials", s.size(),
                 std::set<std::string>(s.trial.begin(), s.trial.end()).size());
  ctx.set(samples, robot_table(s));
}

}  // namespace pipeline::nn
