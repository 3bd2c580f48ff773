#include "render/trace_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "render/canvas.hpp"
#include "render/plot.hpp"
#include "render/render_target.hpp"

namespace graspctl::render {
namespace {

constexpr double kMm = 1e3;  // metres to millimetres, at the picture's edge only

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [k](double x) { return x * k; });
  return out;
}

Color series_color(std::size_t i) {
  return palette::kSeries[i % std::size(palette::kSeries)];
}

}  // namespace

TraceRecorder::TraceRecorder(const HandModel& model, const SpringNetwork& springs,
                             std::string title) {
  data_.title = std::move(title);
  for (int i = 0; i < springs.size(); ++i) {
    const SpringSpec& s = springs.spring(i);
    SpringTrace t;
    t.name = model.finger(s.a).name + "\u2013" + model.finger(s.b).name;
    t.collision = s.kind == SpringKind::kCollision;
    data_.springs.push_back(std::move(t));
  }
}

void TraceRecorder::reserve(std::size_t samples) {
  data_.time.reserve(samples);
  for (SpringTrace& t : data_.springs) {
    t.length.reserve(samples);
    t.rest_length.reserve(samples);
    t.force.reserve(samples);
    t.damping_force.reserve(samples);
  }
}

void TraceRecorder::record(double time, const Diagnostics& d) {
  if (!data_.time.empty() && !(time > data_.time.back())) return;
  data_.time.push_back(time);
  const int n = std::min<int>(d.spring_count, static_cast<int>(data_.springs.size()));
  for (int i = 0; i < static_cast<int>(data_.springs.size()); ++i) {
    SpringTrace& t = data_.springs[static_cast<std::size_t>(i)];
    if (i < n) {
      const SpringReading& r = d.springs[static_cast<std::size_t>(i)];
      t.length.push_back(r.length);
      t.rest_length.push_back(r.rest_length);
      t.force.push_back(r.force);
      t.damping_force.push_back(r.damping_force);
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      t.length.push_back(nan);
      t.rest_length.push_back(nan);
      t.force.push_back(nan);
      t.damping_force.push_back(nan);
    }
  }
}

void validate(const TraceData& trace) {
  if (trace.time.size() < 2) {
    throw RenderError(fmt::format("trace '{}': expected at least 2 samples, found {}", trace.title,
                                  trace.time.size()));
  }
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    if (!std::isfinite(trace.time[i]) || (i > 0 && !(trace.time[i] > trace.time[i - 1]))) {
      throw RenderError(
          fmt::format("trace '{}': time[{}] = {}: expected finite, strictly increasing times",
                      trace.title, i, trace.time[i]));
    }
  }
  if (trace.springs.empty()) {
    throw RenderError(fmt::format("trace '{}': no springs to plot", trace.title));
  }
  for (const SpringTrace& s : trace.springs) {
    const std::pair<const char*, std::size_t> fields[] = {
        {"length", s.length.size()},
        {"rest_length", s.rest_length.size()},
        {"force", s.force.size()},
        {"damping_force", s.damping_force.size()}};
    for (const auto& [field, size] : fields) {
      if (size != trace.time.size()) {
        throw RenderError(fmt::format("trace '{}', spring '{}': {} has {} samples, time has {}",
                                      trace.title, s.name, field, size, trace.time.size()));
      }
    }
  }
}

Image render_trace_plot(const TraceData& trace, int width, int height) {
  validate(trace);
  const Font regular(Font::default_file());
  const Font bold(Font::default_file(true));
  auto target = make_render_target(width, height);
  Canvas canvas(*target, regular, bold);
  canvas.clear(palette::kWhite);
  const int px = std::clamp(static_cast<int>(std::lround(std::min(width, height) / 55.0)), 9, 40);

  // title band
  const Rect band =
      draw_title_band(canvas, trace.title, width, px * 2.6, static_cast<int>(px * 1.2));

  // (a) distances with their rest lengths dashed, (b) spring forces, (c) damping forces
  LinePlot distances{"(a) inter-finger distances", "time [s]", "distance [mm]", {}};
  LinePlot forces{"(b) spring forces, eq. (4) and (17)", "time [s]", "force [N]", {}};
  LinePlot damping{"(c) damping forces", "time [s]", "force [N]", {}};
  for (std::size_t i = 0; i < trace.springs.size(); ++i) {
    const SpringTrace& s = trace.springs[i];
    const Color c = series_color(i);
    const std::string kind = s.collision ? " (collision)" : "";
    distances.series.push_back({s.name + kind, trace.time, scaled(s.length, kMm), c, false});
    distances.series.push_back({s.collision ? s.name + " l_safe" : s.name + " rest length",
                                trace.time, scaled(s.rest_length, kMm), c.with_alpha(0.8f), true});
    forces.series.push_back({s.name + kind, trace.time, s.force, c, false});
    damping.series.push_back({s.name + kind, trace.time, s.damping_force, c, false});
  }
  const double top = band.bottom() + px * 0.6;
  const double each = (height - top - px * 0.4) / 3.0;
  const LinePlot* plots[] = {&distances, &forces, &damping};
  for (int k = 0; k < 3; ++k) {
    draw_line_plot(canvas, {px * 0.5, top + each * k, width - px * 1.0, each - px * 0.4}, *plots[k],
                   px);
  }
  return target->capture();
}

void render_trace_plot(const TraceData& trace, const std::filesystem::path& path, int width,
                       int height) {
  write_png(render_trace_plot(trace, width, height), path);
}

void write_trace_plot(const TraceData& trace, const std::filesystem::path& path, int width,
                      int height) {
  write_png(render_trace_plot(trace, width, height), path);
}

}  // namespace graspctl::render
