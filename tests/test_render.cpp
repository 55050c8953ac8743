// SPDX-License-Identifier: BSD-3-Clause
// The renderer (perception/render.hpp, scene.hpp, colors.hpp, demo_render.hpp): real occlusion,
// the hands and the camera's look-away, the colours it gives objects, and the generator's tasks
// rendered, tracked and observed.
#include <hifes/infer/observe.hpp>
#include <hifes/perception/demo_render.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include "catch.hpp"
#include "helpers.hpp"
#include "render_helpers.hpp"

#include <string>
#include <vector>

namespace {

using namespace hifes::perception;

constexpr Rgb render_green{40, 170, 60};
constexpr Rgb render_grey{128, 128, 128};

int seeds() { return test::sweep_seeds(); }  // the sanitizer build renders fewer

}  // namespace

TEST_CASE("the renderer's occlusion is real: a box hides what is behind it", "[perception][render]") {
  RenderOptions ro;
  ro.intrinsics = Intrinsics::from_fov(160, 120, 1.4);
  ro.color_noise = 0, ro.depth_noise = 0;
  Renderer r(ro);
  const Camera cam = aero_camera(ro.view, ro.intrinsics);
  Solid dish;
  dish.kind = Solid::Kind::Cylinder;
  dish.centre = Eigen::Vector3d(0.55, 0.2, 0.71);
  dish.half = Eigen::Vector3d(0.09, 0.09, 0.01);
  dish.color = render_green;
  dish.object = 0;
  const auto seen = r.render({dish}, cam, 1, 1);
  CHECK(seen.visible_pixels[0] > 30);
  std::size_t counted = 0;
  for (auto o : seen.object_at) counted += o == 0;
  CHECK(counted == seen.visible_pixels[0]);
  // a closed solid between the camera and the dish hides it
  Solid wall;
  wall.kind = Solid::Kind::Box;
  wall.centre = 0.5 * (cam.world_T_camera.translation() + dish.centre);
  wall.half = Eigen::Vector3d(0.2, 0.2, 0.2);
  wall.color = render_grey;
  const auto hidden = r.render({dish, wall}, cam, 1, 1);
  CHECK(hidden.visible_pixels[0] == 0);
  // depth along the optical axis: the dish's nearest pixel is no nearer than its bounding sphere
  const double dist = (cam.world_T_camera.inverse() * dish.centre).z();
  float nearest = 1e9f;
  for (std::size_t i = 0; i < seen.object_at.size(); ++i)
    if (seen.object_at[i] == 0) nearest = std::min(nearest, seen.frame.depth.data[i]);
  CHECK(nearest >= dist - 0.1);
  CHECK(nearest <= dist + 0.1);
}

namespace {
// Task @p task rendered with the hand, tracked and observed, for seeds() seeds: the paper's goals
// and usages, and no hidden object reported. One test case per task, so that they run in parallel.
void check_rendered_task(int task) {
  const int n = seeds();
  int correct = 0;
  std::size_t frames = 0, hidden = 0, reported = 0;
  for (int seed = 1; seed <= n; ++seed) {
    auto script = hifes::sim::paper_task(task);
    script.tracker.dropout = 0.0;  // misses come from the pixels
    const auto demo = hifes::sim::generate(script, static_cast<std::uint64_t>(seed));
    test::RenderedDemo rd(script, demo, 320, 240);
    auto& renderer = rd.renderer;
    auto& tracker = rd.tracker;
    auto& seq = rd.seq;
    bool hand_seen = false;
    for (std::size_t f = 0; f < renderer.frames(); ++f) {
      const auto r = renderer.render(f, static_cast<std::uint64_t>(seed));
      const auto d = tracker.detect(r.frame);
      for (std::size_t k = 0; k < d.size(); ++k) {
        ++frames;
        if (r.visible_pixels[k] == 0) {
          ++hidden;
          INFO("T" << task << " seed " << seed << " frame " << f << " object " << k);
          CHECK_FALSE(d[k].recognized);  // fully hidden: never a position
        }
        if (d[k].recognized) {
          ++reported;
          // the position is on the object: inside its bounding sphere (plus noise)
          const auto& o = script.objects[k];
          const double bound = std::hypot(o.radius, 0.5 * o.height) + 0.01;
          INFO("T" << task << " seed " << seed << " frame " << f << " object " << k);
          CHECK((d[k].position - demo.truth.position[k][f]).norm() <= bound);
        }
      }
      tracker.append(seq, r.frame.time, d);
      // the hand is in view: some skin-coloured pixel in most frames
      if (!hand_seen)
        for (const auto& c : r.frame.color.data) {
          float h, s, v;
          rgb_to_hsv(c, h, s, v);
          if (h > 10 && h < 30 && s > 0.2f && s < 0.45f && v > 0.4f) {
            hand_seen = true;
            break;
          }
        }
    }
    CHECK(hand_seen);
    const auto res = hifes::observe(seq);
    INFO("T" << task << " seed " << seed);
    const bool ok = res.goal_strings() == demo.truth.goals && res.usage_strings() == demo.truth.usages;
    CHECK(res.goal_strings() == demo.truth.goals);
    CHECK(res.usage_strings() == demo.truth.usages);
    correct += ok;
  }
  CHECK(correct == n);
  CHECK(hidden > 0);             // the demonstrations do hide objects (T2, T4), and frame-outs
  CHECK(reported > frames / 2);  // and the tracker sees them most of the time
}
}  // namespace

TEST_CASE(
    "rendered T1 with the hand: tracked and observed give the paper's goals and usages, and no "
    "hidden object is reported",
    "[perception][paper][slow]") {
  check_rendered_task(1);
}

TEST_CASE(
    "rendered T2 with the hand: tracked and observed give the paper's goals and usages, and no "
    "hidden object is reported",
    "[perception][paper][slow]") {
  check_rendered_task(2);
}

TEST_CASE(
    "rendered T3 with the hand: tracked and observed give the paper's goals and usages, and no "
    "hidden object is reported",
    "[perception][paper][slow]") {
  check_rendered_task(3);
}

TEST_CASE(
    "rendered T4 with the hand: tracked and observed give the paper's goals and usages, and no "
    "hidden object is reported",
    "[perception][paper][slow]") {
  check_rendered_task(4);
}

TEST_CASE("renderer colours: from the name's colour word, distinct otherwise, one colour per object",
          "[perception][render][errors]") {
  const auto c = object_colors({"dish-green", "thing", "red-penguin", "other"});
  REQUIRE(c.size() == 4);
  CHECK(c[0] == Rgb{40, 170, 60});   // green
  CHECK(c[2] == Rgb{220, 30, 30});   // red
  CHECK(c[1] == Rgb{240, 140, 20});  // the first colour no other object uses: orange
  CHECK(c[3] == Rgb{230, 210, 30});  // then yellow
  CHECK_THROWS_WITH(object_colors({"dish-orange", "orange-box"}),
                    Catch::Contains("of the same colour (orange)"));
  std::vector<std::string> many;
  for (int i = 0; i < 9; ++i) many.push_back("o" + std::to_string(i));
  CHECK_THROWS_WITH(object_colors(many), Catch::Contains("at most 8 objects without a colour word"));
  // color_fault() names the object concerned, so a script reader can point at its line.
  const auto fault = color_fault({"cup", "dish-orange", "bowl", "orange-box"});
  REQUIRE(fault.has_value());
  CHECK(fault->first == 3);
  CHECK_THAT(fault->second, Catch::Contains("'dish-orange' and 'orange-box'"));
  CHECK_FALSE(color_fault({"cup", "dish-orange", "bowl"}).has_value());
  CHECK(color_fault(many)->first == 8);
  CHECK_THROWS_WITH(Intrinsics::from_fov(320, 240, 0.0), Catch::Contains("field of view"));
  CHECK_THROWS_WITH(Intrinsics::from_fov(0, 240, 1.0), Catch::Contains("image size 0 x 240"));
}

TEST_CASE("the hands are drawn only when asked, and the camera looks away in a frame-out",
          "[perception][render]") {
  const auto script = hifes::sim::paper_task(2);  // frame-out from 5.6 s to 7.6 s
  const auto demo = hifes::sim::generate(script, 1);
  RenderOptions ro;
  ro.intrinsics = Intrinsics::from_fov(160, 120, 1.4);
  DemoRenderer with(script, demo, ro);
  ro.hands = false;
  DemoRenderer without(script, demo, ro);
  std::size_t f = 0;
  while (demo.track.time(f) < 1.5) ++f;  // the orange dish is being stacked: a hand holds it
  const auto skin = [](const std::vector<Solid>& s) {
    return std::count_if(s.begin(), s.end(), [](const Solid& x) { return x.color == skin_color; });
  };
  CHECK(skin(with.solids(f)) == 4);  // two hands, two arms
  CHECK(skin(without.solids(f)) == 0);
  CHECK(with.solids(f).size() == without.solids(f).size() + 4);
  std::size_t away = 0;
  while (demo.track.time(away) < 6.0) ++away;
  CHECK(with.camera_at(f).world_T_camera.isApprox(with.camera().world_T_camera));
  CHECK_FALSE(with.camera_at(away).world_T_camera.isApprox(with.camera().world_T_camera));
  const auto r = with.render(away, 1);
  CHECK(r.visible_pixels[0] == 0);
  CHECK(r.visible_pixels[1] == 0);
}
