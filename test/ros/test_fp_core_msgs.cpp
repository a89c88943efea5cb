// The generated fp_core_msgs types carry exactly the md5 sums of the robot's own definitions
// (docs/ros.md, "The robot's node"): ROS 1 connects peers only when they agree.
#include <gtest/gtest.h>
#include <ros/message_traits.h>
#include <ros/service_traits.h>

#include <fp_core_msgs/Calibrate.h>
#include <fp_core_msgs/ForwardKinematics.h>
#include <fp_core_msgs/GetListFloat.h>
#include <fp_core_msgs/GetStatus.h>
#include <fp_core_msgs/Initialize.h>
#include <fp_core_msgs/IsMotorMoving.h>
#include <fp_core_msgs/JointAngles.h>
#include <fp_core_msgs/MoveJoint.h>
#include <fp_core_msgs/OrientationNautical.h>
#include <fp_core_msgs/Pose.h>
#include <fp_core_msgs/RequestData.h>
#include <fp_core_msgs/SimplePath.h>

namespace {

template <class M>
std::string msgMd5() {
  return ros::message_traits::MD5Sum<M>::value();
}
template <class S>
std::string srvMd5() {
  return ros::service_traits::MD5Sum<S>::value();
}

TEST(FpCoreMsgs, MessageMd5SumsMatchTheRobot) {
  EXPECT_EQ(msgMd5<fp_core_msgs::JointAngles>(), "500517ac65e26e2ba75ed60def015c0a");
  EXPECT_EQ(msgMd5<fp_core_msgs::OrientationNautical>(), "6de4259b4fd46914832c00602a20f670");
  EXPECT_EQ(msgMd5<fp_core_msgs::Pose>(), "5380895af33723f102554b83fe404fcd");
}

TEST(FpCoreMsgs, ServiceMd5SumsMatchTheRobot) {
  EXPECT_EQ(srvMd5<fp_core_msgs::Initialize>(), "322b68eedb324d8a30a4b7245e7481c7");
  EXPECT_EQ(srvMd5<fp_core_msgs::Calibrate>(), "982079cc8bf2cb50d4f5f5417f4dc2d6");
  EXPECT_EQ(srvMd5<fp_core_msgs::MoveJoint>(), "c757bf8289e6a3de1a0ce3bfed080eb3");
  EXPECT_EQ(srvMd5<fp_core_msgs::SimplePath>(), "a6a8f1a587e8c2fd88c51ef383461614");
  EXPECT_EQ(srvMd5<fp_core_msgs::GetStatus>(), "e5292ba03c78bd2cecf0b138dfb269bc");
  EXPECT_EQ(srvMd5<fp_core_msgs::RequestData>(), "937c9679a518e3a18d831e57125ea522");
  EXPECT_EQ(srvMd5<fp_core_msgs::GetListFloat>(), "3cf2483580d29546f4c2e22c96e279d3");
  EXPECT_EQ(srvMd5<fp_core_msgs::IsMotorMoving>(), "212e8374b5aed48db47a476e02eff098");
  EXPECT_EQ(srvMd5<fp_core_msgs::ForwardKinematics>(), "908e7775fa49d76e8178d72eba580ee6");
}

TEST(FpCoreMsgs, TypeNamesAndStatusConstantsAreTheRobots) {
  EXPECT_STREQ(ros::message_traits::DataType<fp_core_msgs::Pose>::value(), "fp_core_msgs/Pose");
  EXPECT_STREQ(ros::service_traits::DataType<fp_core_msgs::MoveJoint>::value(),
               "fp_core_msgs/MoveJoint");
  EXPECT_EQ(fp_core_msgs::GetStatus::Response::READY, 3u);
  EXPECT_EQ(fp_core_msgs::GetStatus::Response::LISTEN, 14u);
}

}  // namespace
