#pragma once

#include <string>

namespace dor::bag {

// Checks a ROS 1 bag's structure before rosbag reads it, because rosbag trusts the file: it
// allocates what a length claims, parses record headers without bounds (a field's length can run
// past its record) and reads a message wherever an index points. Walks every record (4-byte
// header length, header of "name=value" fields each after its 4-byte length, 4-byte data length,
// data), the records inside each chunk (decompressed when bz2 or lz4), the connection headers,
// and checks that the file header, chunk infos and index entries point at records of the right
// kind. Reads only headers of uncompressed chunks, so the cost is a few reads per message.
// Throws std::runtime_error "<file>: not a readable ROS 1 bag (<problem at byte N>)".
void checkBagStructure(const std::string& file);

}  // namespace dor::bag
