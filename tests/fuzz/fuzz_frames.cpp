// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the frame-directory readers. The first byte picks the reader (PPM, depth
// PGM, camera file, objects file, frames file); the rest is its input. An image that reads is
// tracked (a 1-object model) against a camera of its size, and written back. Only
// hifes::InvalidArgument may be thrown.
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/picture.hpp>

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  using namespace hifes::perception;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 5) {
      case 0: {
        const auto img = parse_ppm(text, "fuzz.ppm");
        if (parse_ppm(format_ppm(img)).data != img.data) __builtin_trap();  // round trip
        if (img.size() <= 4096) (void)format_png(img);
        Camera c;
        c.intrinsics = Intrinsics::from_fov(img.width, img.height, 1.0);
        ObjectModel m;
        m.name = "x";
        m.color = HsvRange{0, 360, 0, 1, 0, 1};
        Tracker t({m});
        (void)t.detect(img, DepthImage(img.width, img.height, 1.0f), c);
        break;
      }
      case 1: {
        const auto d = parse_depth_pgm(text, "fuzz.pgm");
        (void)parse_depth_pgm(format_depth_pgm(d));
        break;
      }
      case 2: (void)format_camera(parse_camera(text, "camera.txt")); break;
      case 3: (void)parse_objects(format_objects(parse_objects(text, "objects.txt"))); break;
      default: (void)parse_frames(format_frames(parse_frames(text, "frames.txt"))); break;
    }
  } catch (const hifes::InvalidArgument&) {
  }
  return 0;
}
