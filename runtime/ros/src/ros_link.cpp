#include "pgcd/runtime/ros_link.h"

#include <map>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

namespace pgcd::runtime::ros_link {

struct Link::Impl {
  std::unique_ptr<ros::NodeHandle> nh;
  std::map<std::string, ros::Publisher> publishers;
  std::map<std::string, ros::Subscriber> subscribers;
  std::map<std::string, ros::Subscriber> bag_subscribers;  // by topic
  std::unique_ptr<tf2_ros::Buffer> buffer;
  std::unique_ptr<tf2_ros::TransformListener> listener;
  std::unique_ptr<tf2_ros::TransformBroadcaster> broadcaster;
  std::unique_ptr<rosbag::Bag> bag;
};

Link::Link(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Link::~Link() {
  stop_recording();
  impl_->listener.reset();
  impl_->broadcaster.reset();
  impl_->subscribers.clear();
  impl_->publishers.clear();
  impl_->nh.reset();
  ros::shutdown();
}

std::unique_ptr<Link> Link::start(const std::string& ns, const std::string& name, double timeout, std::string* error) {
  std::map<std::string, std::string> remappings{{"__ns", ns}};
  ros::init(remappings, name, ros::init_options::NoRosout);
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(timeout);
  while (!ros::master::check()) {
    if (ros::WallTime::now() > give_up) {
      *error = "no ROS master answers at " + ros::master::getURI();
      return nullptr;
    }
    ros::WallDuration(0.05).sleep();
  }
  auto impl = std::make_unique<Impl>();
  impl->nh = std::make_unique<ros::NodeHandle>();
  impl->buffer = std::make_unique<tf2_ros::Buffer>(ros::Duration(600.0));
  impl->listener = std::make_unique<tf2_ros::TransformListener>(*impl->buffer);
  impl->broadcaster = std::make_unique<tf2_ros::TransformBroadcaster>();
  return std::unique_ptr<Link>(new Link(std::move(impl)));
}

bool Link::ok() const { return ros::ok(); }
void Link::spin_once() { ros::spinOnce(); }
double Link::now() const { return ros::Time::now().toSec(); }

void Link::advertise_text(const std::string& topic, bool latched) {
  impl_->publishers[topic] = impl_->nh->advertise<std_msgs::String>(topic, 100, latched);
}

void Link::publish_text(const std::string& topic, const std::string& data) {
  std_msgs::String m;
  m.data = data;
  impl_->publishers.at(topic).publish(m);
}

void Link::subscribe_text(const std::string& topic, std::function<void(const std::string&)> callback) {
  impl_->subscribers[topic] = impl_->nh->subscribe<std_msgs::String>(
      topic, 100, [cb = std::move(callback)](const std_msgs::String::ConstPtr& m) { cb(m->data); });
}

void Link::advertise_joint_states(const std::string& topic) {
  impl_->publishers[topic] = impl_->nh->advertise<sensor_msgs::JointState>(topic, 100);
}

void Link::publish_joint_state(const std::string& topic, const std::vector<std::string>& names,
                               const std::vector<double>& positions, double stamp) {
  sensor_msgs::JointState m;
  m.header.stamp = ros::Time(stamp);
  m.name = names;
  m.position = positions;
  impl_->publishers.at(topic).publish(m);
}

void Link::subscribe_joint_states(
    const std::string& topic,
    std::function<void(const std::vector<std::string>&, const std::vector<double>&, double)> callback) {
  impl_->subscribers[topic] = impl_->nh->subscribe<sensor_msgs::JointState>(
      topic, 100, [cb = std::move(callback)](const sensor_msgs::JointState::ConstPtr& m) {
        cb(m->name, m->position, m->header.stamp.toSec());
      });
}

int Link::subscribers(const std::string& topic) const {
  const auto it = impl_->publishers.find(topic);
  return it == impl_->publishers.end() ? 0 : static_cast<int>(it->second.getNumSubscribers());
}

int Link::publishers(const std::string& topic) const {
  if (const auto it = impl_->subscribers.find(topic); it != impl_->subscribers.end())
    return static_cast<int>(it->second.getNumPublishers());
  if (const auto it = impl_->bag_subscribers.find(topic); it != impl_->bag_subscribers.end())
    return static_cast<int>(it->second.getNumPublishers());
  return 0;
}

void Link::broadcast(const std::vector<FrameTransform>& frames, double stamp) {
  std::vector<geometry_msgs::TransformStamped> out;
  for (const FrameTransform& f : frames) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time(stamp);
    t.header.frame_id = f.parent;
    t.child_frame_id = f.child;
    t.transform.translation.x = f.xyz[0];
    t.transform.translation.y = f.xyz[1];
    t.transform.translation.z = f.xyz[2];
    t.transform.rotation.x = f.qxyzw[0];
    t.transform.rotation.y = f.qxyzw[1];
    t.transform.rotation.z = f.qxyzw[2];
    t.transform.rotation.w = f.qxyzw[3];
    out.push_back(t);
  }
  impl_->broadcaster->sendTransform(out);
}

std::optional<std::array<double, 3>> Link::transform(bool is_point, const std::array<double, 3>& value,
                                                     const std::string& source, double source_stamp,
                                                     const std::string& target, double target_stamp,
                                                     const std::string& fixed, double timeout, std::string* error) {
  geometry_msgs::TransformStamped tf;
  try {
    tf = impl_->buffer->lookupTransform(target, ros::Time(target_stamp), source, ros::Time(source_stamp), fixed,
                                        ros::Duration(timeout));
  } catch (const tf2::TransformException& e) {
    *error = e.what();
    return std::nullopt;
  }
  if (is_point) {
    geometry_msgs::PointStamped in, out;
    in.header.frame_id = source;
    in.point.x = value[0];
    in.point.y = value[1];
    in.point.z = value[2];
    tf2::doTransform(in, out, tf);
    return std::array<double, 3>{out.point.x, out.point.y, out.point.z};
  }
  geometry_msgs::Vector3Stamped in, out;
  in.header.frame_id = source;
  in.vector.x = value[0];
  in.vector.y = value[1];
  in.vector.z = value[2];
  tf2::doTransform(in, out, tf);
  return std::array<double, 3>{out.vector.x, out.vector.y, out.vector.z};
}

bool Link::record(const std::string& path, const std::vector<std::string>& text_topics,
                  const std::vector<std::string>& joint_state_topics, std::string* error) {
  try {
    impl_->bag = std::make_unique<rosbag::Bag>(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  rosbag::Bag* bag = impl_->bag.get();
  for (const std::string& topic : text_topics)
    impl_->bag_subscribers[topic] = impl_->nh->subscribe<std_msgs::String>(
        topic, 1000, [bag, topic](const std_msgs::String::ConstPtr& m) { bag->write(topic, ros::Time::now(), *m); });
  for (const std::string& topic : joint_state_topics)
    impl_->bag_subscribers[topic] = impl_->nh->subscribe<sensor_msgs::JointState>(
        topic, 1000, [bag, topic](const sensor_msgs::JointState::ConstPtr& m) { bag->write(topic, ros::Time::now(), *m); });
  impl_->bag_subscribers["/tf"] = impl_->nh->subscribe<tf2_msgs::TFMessage>(
      "/tf", 1000, [bag](const tf2_msgs::TFMessage::ConstPtr& m) { bag->write("/tf", ros::Time::now(), *m); });
  return true;
}

void Link::stop_recording() {
  impl_->bag_subscribers.clear();
  if (impl_->bag) impl_->bag->close();
  impl_->bag.reset();
}

}  // namespace pgcd::runtime::ros_link
