#pragma once
//! A grasp-quality plot of one setting: the Ferrari-Canny epsilon of every grasp held against
//! the object's offset (docs/quality.md), one colour per strategy, each grasp a dot and the median
//! at each offset a line (broken where no grasp was held). Drawn from plain data.

#include <filesystem>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace graspctl::render {

//! One strategy's grasps: every held grasp's offset and epsilon, and the median per offset
//! (NaN where none was held, which breaks the line there).
struct QualitySeries {
  std::string name;
  std::vector<double> offset_mm;
  std::vector<double> epsilon;
  std::vector<double> median_offset_mm;
  std::vector<double> median;
};

struct QualityPlot {
  std::string title;
  std::string x_label;
  std::vector<QualitySeries> series;
};

//! Renders the plot as an image of width x height pixels. Throws RenderError when no series has
//! a finite point or a series' lists differ in length.
Image render_quality_plot(const QualityPlot& plot, int width = 1200, int height = 800);
//! Renders the plot and writes it as PNG (a temporary file renamed over path).
void write_quality_plot(const QualityPlot& plot, const std::filesystem::path& path,
                        int width = 1200, int height = 800);

}  // namespace graspctl::render
