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

// the same pictures through the real binary: graspctl trial --snapshot --at --plot
TEST(TrialPictures, TrialCommandWritesBothPicturesAndRefusesBadInput) {
  test::TempDir dir;
  const auto snap = dir / "snap.png";
  const auto plot = dir / "plot.png";
  const test::ProcessResult ok = test::run_graspctl(
      {"trial", "--object", "glue_stick", "--form", "2", "--offset", "10,0", "--seed", "3",
       "--snapshot", snap.string(), "--at", "close", "--plot", plot.string()});
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("snapshot: " + snap.string()), std::string::npos) << ok.out;
  EXPECT_GT(render::read_png(snap).width(), 0);
  EXPECT_EQ(render::read_png(plot).width(), 1200);

  const auto bad = dir / "bad.png";
  const test::ProcessResult no_snapshot = test::run_graspctl({"trial", "--at", "close"});
  EXPECT_EQ(no_snapshot.status, 2);
  EXPECT_NE(no_snapshot.err.find("--at"), std::string::npos) << no_snapshot.err;
  const test::ProcessResult bad_at =
      test::run_graspctl({"trial", "--snapshot", bad.string(), "--at", "lunch"});
  EXPECT_EQ(bad_at.status, 2);
  EXPECT_FALSE(std::filesystem::exists(bad));
  const test::ProcessResult unwritable =
      test::run_graspctl({"trial", "--plot", (dir / "missing" / "p.png").string()});
  EXPECT_EQ(unwritable.status, 2) << unwritable.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace graspctl
