// Small statistics of measured values (timings, lengths, scores), shared by every room.
#pragma once

#include <vector>

namespace rgbd_people {

/// The median: the middle value, the mean of the two middle ones for an even count; 0 for none.
double median(std::vector<double> values);
/// The upper median: the value at position n / 2 of the sorted values (the higher of the two middle
/// ones for an even count); 0 for none. Always one of the values (a robust reference length).
double upperMedian(std::vector<double> values);

}  // namespace rgbd_people
