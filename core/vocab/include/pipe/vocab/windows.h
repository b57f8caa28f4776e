// Labelled pre/post-condition windows of human demonstrations (feeling-the-force paper, sec. 4):
// for every action instance, the 159-dimensional glove feature vector (133 hand-pose values then
// 26 Velostat forces) just before the action (pre-condition) and when it ends (post-condition),
// with the action performed and the action that followed it.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// The 13-entry action index of the human and robot learning data; 0 means "end" (no next
// action). This is not the 1..12 numbering of grammar/annotation_mapping.txt.
inline constexpr std::array<const char*, 13> kHumanActions = {
    "end",  "approach", "move",    "grasp_left", "grasp_right", "ungrasp_left", "ungrasp_right",
    "twist", "push",    "neutral", "pull",       "pinch",       "unpinch"};
// The index of `name` in kHumanActions, or -1 when it is not an action name.
PIPE_VOCAB_API int human_action_index(const std::string& name);

struct PIPE_VOCAB_API HumanWindows : Value {
  PIPE_VALUE_TYPE("HumanWindows");
  ~HumanWindows() override;
  static constexpr int kPoseWidth = 133;
  static constexpr int kForceWidth = 26;
  static constexpr int kFeatures = kPoseWidth + kForceWidth;  // 159: pose columns, then force

  // One row per action instance (window pair); all members have size pairs().
  Eigen::MatrixXd pre;               // pairs x 159, the pre-condition feature row
  Eigen::MatrixXd post;              // pairs x 159, the post-condition feature row
  Eigen::VectorXi action;            // the action performed, index into kHumanActions
  Eigen::VectorXi next_action;       // the action that followed (0 = end), index into kHumanActions
  Eigen::VectorXd pre_time;          // seconds (recording clock) of the pre-condition row
  Eigen::VectorXd post_time;         // seconds of the post-condition row
  Eigen::VectorXi pre_frame;         // frame index of the pre-condition row in its recording
  Eigen::VectorXi post_frame;
  std::vector<std::string> source;   // the file each pair was read from (file name only)
  // The demonstration each pair belongs to; empty when the input does not say (the real .mat
  // files hold one action each, and their demonstrations follow from the windows' time order).
  std::vector<std::string> demonstration;

  Eigen::Index pairs() const { return pre.rows(); }
};

}  // namespace v0
}  // namespace pipeline
