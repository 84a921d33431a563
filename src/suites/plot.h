// Small line plots for the suite reports (PNG through AtomicFile).
#pragma once

#include <string>
#include <vector>

namespace rgbd_people::suites {

struct Series {
  std::string label;
  std::vector<double> x, y;
  bool right_axis = false;  ///< drawn against a second y axis on the right (e.g. counts)
};

/// Writes a line plot with markers, a legend, axis titles (x, left y, and right y when a series uses
/// it) and tick values. Throws Error(path, ...).
void plotLines(const std::string& path, const std::string& title, const std::string& x_label, const std::string& y_label,
               const std::vector<Series>& series, const std::string& y_right_label = "", int width = 800,
               int height = 500);

/// Writes text through AtomicFile (the whole file or nothing). Throws Error(path, ...).
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace rgbd_people::suites
