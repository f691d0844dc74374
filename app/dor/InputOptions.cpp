#include "InputOptions.hpp"

#include <sstream>
#include <stdexcept>

void InputOptions::addTo(CLI::App& app) {
  app.add_option("--a", spec.a, "frame A (t1): .bin, .pcd or .ply");
  app.add_option("--b", spec.b, "frame B (t2): .bin, .pcd or .ply");
  app.add_option("--kitti", spec.kitti, "KITTI-style sequence folder (velodyne/, poses.txt, calib.txt)");
  bag.addBagOptions(app);
  app.add_option("--pair", pair, "scan indices I J of the sequence (--kitti or --bag)")->expected(2);
  app.add_option("--pose-b-to-a", spec.pose_b_to_a,
                 "text file with the 3x4 or 4x4 row-major transform that maps B into A");
  app.add_option("--sensor-origin", sensorOrigin, "sensor origin X,Y,Z (m) in each frame's coordinates");
  app.add_option("--rig", spec.rig,
                 "rig JSON: the sensors' origins in the clouds' coordinates, each point's sensor from its "
                 "'sensor' or 'ring' field (see README)");
  parameters.addTo(app);
  app.add_option("--imu", spec.imu, "IMU CSV (time,wx,wy,wz,vx,vy,vz) integrated into the B-to-A transform");
  app.add_option("--time-a", timeA, "time of frame A (s), for --imu");
  app.add_option("--time-b", timeB, "time of frame B (s), for --imu");
  app.add_option("--align", align,
                 "register B to A: auto (when no transform is given), refine (the given one), off (never), "
                 "register (from identity, ignoring the given one), identity (a stationary sensor)")
      ->check(CLI::IsMember({"auto", "refine", "off", "register", "identity"}));
  app.add_option("--viewpoint", viewpoint,
                 "a PCD VIEWPOINT is the sensor's pose in a world frame both files share (pose), or its "
                 "place in the file's own coordinates, used as the sensor origin (origin)")
      ->check(CLI::IsMember({"pose", "origin"}));
  app.add_option("--max-points", spec.max_points,
                 "refuse a frame of more points, before reading it (a run needs about 300 bytes a point)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

dor::InputSpec InputOptions::resolve() const {
  dor::InputSpec out = spec;
  if (timeA) out.time_a = *timeA;
  if (timeB) out.time_b = *timeB;
  out.align = align == "refine"     ? dor::InputSpec::Align::Refine
              : align == "off"      ? dor::InputSpec::Align::Off
              : align == "register" ? dor::InputSpec::Align::Register
              : align == "identity" ? dor::InputSpec::Align::Identity
                                    : dor::InputSpec::Align::Auto;
  out.viewpoint = viewpoint == "origin" ? dor::InputSpec::Viewpoint::Origin : dor::InputSpec::Viewpoint::Pose;
  if (!bag.bag.empty()) {
    if (!spec.kitti.empty()) throw std::runtime_error("give either --kitti or --bag, not both");
    out.sequence = bag.open();
  }
  if (!pair.empty()) {
    if (!out.sequence && spec.kitti.empty()) throw std::runtime_error("--pair needs --kitti or --bag");
    out.index_a = pair[0];
    out.index_b = pair[1];
  }
  if (!out.sequence && spec.kitti.empty() && (spec.a.empty() || spec.b.empty()))
    throw std::runtime_error("give --a and --b, --kitti DIR --pair I J, or --bag FILE --topic T --pair I J");
  if (!sensorOrigin.empty()) {
    std::string text = sensorOrigin;
    for (char& c : text)
      if (c == ',') c = ' ';
    std::istringstream in(text);
    float x, y, z;
    std::string rest;
    if (!(in >> x >> y >> z) || (in >> rest))
      throw std::runtime_error("--sensor-origin: expected X,Y,Z, got '" + sensorOrigin + "'");
    out.sensor_origin = Eigen::Vector3f(x, y, z);
  }
  return out;
}
