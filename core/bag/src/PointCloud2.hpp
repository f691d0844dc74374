#pragma once

#include <sensor_msgs/PointCloud2.h>

#include <string>

#include "dor/core/Frame.hpp"

namespace dor::bag {

// The points of a sensor_msgs/PointCloud2, in message order (NaN points of an organised cloud
// included): x, y, z as float32 or float64, intensity (or reflectance) of any numeric type when
// present. Throws std::runtime_error "<where>: <problem>" naming the fields for a layout it
// cannot read.
Frame frameFromPointCloud2(const sensor_msgs::PointCloud2& cloud, const std::string& where);

}  // namespace dor::bag
