// SPDX-License-Identifier: BSD-3-Clause
// A demonstration rendered as the camera sees it and a tracker for its objects, with a sequence
// to append the tracker's frames to: the setup the renderer's and the perception's tests share.
#pragma once

#include <hifes/perception/demo_render.hpp>
#include <hifes/perception/tracker.hpp>
#include <hifes/sim/demonstration.hpp>

namespace test {

struct RenderedDemo {
  hifes::perception::DemoRenderer renderer;
  hifes::perception::Tracker tracker;
  hifes::TrackSequence<double> seq;  ///< the tracker's objects and the script's places, no frame yet

  /// @p demo of @p script rendered at @p width x @p height pixels, a 1.4 rad field of view.
  RenderedDemo(const hifes::sim::Script& script, const hifes::sim::Demonstration& demo, int width, int height)
      : renderer(script, demo, options(width, height)),
        tracker(renderer.models()),
        seq(tracker.make_sequence()) {
    for (const auto& p : script.places) seq.add_place(p.name, p.min, p.max);
  }

 private:
  static hifes::perception::RenderOptions options(int width, int height) {
    hifes::perception::RenderOptions ro;
    ro.intrinsics = hifes::perception::Intrinsics::from_fov(width, height, 1.4);
    return ro;
  }
};

}  // namespace test
