#include "lcl/eval/alignment.hpp"

#include "lcl/core/alignment.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::eval {

const char* toString(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kFirstPose:
      return "first";
    case Alignment::kSe3:
      return "se3";
  }
  return "unknown";
}

Alignment parseAlignment(const std::string& name) {
  for (const Alignment a : {Alignment::kNone, Alignment::kFirstPose, Alignment::kSe3}) {
    if (name == toString(a)) return a;
  }
  throw InvalidArgument("unknown alignment '" + name + "' (expected none, first or se3)");
}

SE3 alignmentTransform(const std::vector<SE3>& T_world_est, const std::vector<SE3>& T_world_gt,
                       Alignment alignment) {
  if (T_world_est.size() != T_world_gt.size() || T_world_est.empty()) {
    throw InvalidArgument("alignmentTransform: " + std::to_string(T_world_est.size()) +
                          " estimated poses against " + std::to_string(T_world_gt.size()) +
                          " ground-truth poses (need the same, non-zero count)");
  }
  switch (alignment) {
    case Alignment::kNone:
      return SE3();
    case Alignment::kFirstPose:
      return T_world_gt.front() * T_world_est.front().inverse();
    case Alignment::kSe3:
      return alignRigid(T_world_gt, T_world_est);
  }
  return SE3();
}

}  // namespace lcl::eval
