// The trial's --snapshot and --plot pictures from a real simulated trial: the object's colour
// shows where the object is, the trace plot holds the springs, bad --at values are refused.
#include "console/trial_pictures.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "controller/errors.hpp"
#include "render/image.hpp"
#include "sim/trial.hpp"
#include "tests/support/process.hpp"

namespace graspctl {
namespace {

TEST(TrialPictures, SnapshotShowsTheObjectAndThePlotIsWritten) {
  test::TempDir dir;
  TrialSpec spec;
  spec.object = "glue_stick";
  spec.form = 2;
  spec.offset_x = 0.01;
  const auto snap = dir / "snap.png";
  const auto plot = dir / "plot.png";
  TrialPictures pictures(spec, snap.string(), "approach", plot.string());
  TrialOptions options;
  options.observer = [&](const TrialCycle& c) { pictures.observe(c); };
  run_trial(spec, options);
  pictures.write();
  ASSERT_TRUE(pictures.scene().has_value());
  const render::Scene& scene = *pictures.scene();
  const render::Image image = render::read_png(snap);
  const render::View view = render::View::three_quarter(scene);
  int checked = 0;
  for (const render::SceneShape& s : scene.shapes) {
    if (s.body != "object") continue;
    const Eigen::Vector2d p =
        render::project(view, image.width(), image.height(), s.world_T_shape.translation());
    const render::Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    const Eigen::Vector3d a(px.r, px.g, px.b);
    const Eigen::Vector3d b(s.colour.r, s.colour.g, s.colour.b);
    EXPECT_GT(a.normalized().dot(b.normalized()), 0.99)
        << int(px.r) << "," << int(px.g) << "," << int(px.b);
    ++checked;
  }
  EXPECT_GT(checked, 0);
  const render::Image trace = render::read_png(plot);
  EXPECT_EQ(trace.width(), 1200);
}

TEST(TrialPictures, BadAtIsRefused) {
  TrialSpec spec;
  EXPECT_THROW(TrialPictures(spec, "x.png", "lunch", ""), ConfigError);
  EXPECT_THROW(TrialPictures(spec, "x.png", "-1", ""), ConfigError);
  EXPECT_NO_THROW(TrialPictures(spec, "x.png", "1.5", ""));
  // a moment after the end: nothing to write, a clear error, no file
  test::TempDir dir;
  TrialPictures late(spec, (dir / "late.png").string(), "1000", "");
  EXPECT_THROW(late.write(), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "late.png"));
}

}  // namespace
}  // namespace graspctl
