// A robot trial as a replay scene (pipe/scene_page.h): from the sensor log baxter.execute writes
// for its first trial, the arm by forward kinematics of the logged joints, the fingers at their
// logged opening, the lid where the simulated world had it, the wrist force as an arrow and the
// actions as segments.
#pragma once

#include <pipe/scene_page.h>
#include <pipe/types.h>
#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/robot.h>
#include <pipe/vocab/trials.h>

namespace pipeline::baxter {

// `log` needs time, Fx, Fy, Fz, action and the world's columns (s0..w2, opening, lid_x, lid_y,
// lid_z, lid_angle); a missing one is a pipeline::Error naming it.
scene::Scene trial_scene(const RobotPrimitives& robot, const BottleSpec& bottle, const Table& log, const TrialRecord& trial);

}  // namespace pipeline::baxter
