#pragma once

#include <string>

#include "dor/sim/Sequence.hpp"

namespace dor::sim {

// Writes a KITTI / SemanticKITTI-style sequence folder:
//   velodyne/NNNNNN.bin   float32 LE x, y, z, reflectance per point, sensor frame
//   labels/NNNNNN.label   uint32 LE per point: class | instance << 16
//   poses.txt             3x4 row-major camera-0 poses P_i = Tr * T_i * inv(Tr)
//   calib.txt             KITTI sequence 00's P0..P3 and Tr (velodyne -> camera 0)
//   times.txt             frame times (s)
//   imu.csv               time,wx,wy,wz,vx,vy,vz (rad/s, m/s, sensor frame)
//   objects.json          ground-truth boxes and the generator's config
// Creates `dir` if needed. Every file is written under a temporary name and renamed into
// place. Throws std::runtime_error naming the path on failure.
void writeKittiSequence(const GeneratedSequence& sequence, const std::string& dir);

// KITTI sequence 00's Tr as a 4x4 (velodyne -> camera 0).
Eigen::Matrix4d kittiVelodyneToCamera();

}  // namespace dor::sim
