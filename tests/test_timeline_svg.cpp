// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"
#include "mini_xml.hpp"
#include "scenarios.hpp"

#include <hifes/report/timeline_svg.hpp>
#include <hifes/report/write.hpp>

#include <fstream>

using Catch::Matchers::Contains;

namespace {
hifes::ObserveResult observe_file(const std::string& name) {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + name);
  return hifes::observe(seq, {hifes::parameters_for(seq), {}});
}
std::string svg_of(const hifes::ObserveResult& r, const std::string& title) {
  std::ostringstream out;
  hifes::TimelineOptions opt;
  opt.title = title;
  hifes::write_timeline_svg(out, r, opt);
  return out.str();
}
}  // namespace

TEST_CASE("T2 and T4 timelines are well-formed SVG with the expected rows and labels", "[timeline]") {
  for (const char* name : {"t2.csv", "t4.csv"}) {
    INFO(name);
    const auto r = observe_file(name);
    const std::string svg = svg_of(r, std::string("Hi-Fes timeline: ") + name);
    CHECK(test::xml::check(svg).empty());
    CHECK_THAT(svg, Contains("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    for (const auto& o : r.objects) {
      CHECK_THAT(svg, Contains(">" + o + "  Recog.<") && Contains(">" + o + "  Move.<"));
    }
    const std::string pair = r.objects[0] + " ~ " + r.objects[1];
    CHECK_THAT(svg, Contains(pair + "  Distance") && Contains(pair + "  Co-move.") &&
                        Contains(pair + "  Hierarchy"));
    for (const char* rule : {">K1<", ">K3<", ">K5<"}) CHECK_THAT(svg, Contains(rule));
    CHECK_THAT(svg, Contains("time [s]") && Contains("filled by a rule") && Contains("Task goal") &&
                        Contains("Object usages"));
    for (const auto& g : r.goal_strings()) CHECK_THAT(svg, Contains(">" + g + "<"));
    for (const auto& u : r.usage_strings(true)) CHECK_THAT(svg, Contains(">" + u + "<"));
  }
  CHECK_THAT(svg_of(observe_file("t2.csv"), "x"), Contains("LOAD dish-orange → dish-green"));
  CHECK_THAT(svg_of(observe_file("t4.csv"), "x"), Contains("BOX red-penguin → orange-box"));
}

TEST_CASE("the timelines in docs/ are the ones the code draws now", "[timeline]") {
  for (const char* name : {"t2", "t4"}) {
    INFO(name << ": regenerate with hifes observe examples/data/" << name << ".csv --svg docs/" << name
              << "-timeline.svg");
    const std::string fresh =
        svg_of(observe_file(std::string(name) + ".csv"), std::string("Hi-Fes timeline: ") + name + ".csv");
    CHECK(test::slurp(std::string(HIFES_SOURCE_DIR) + "/docs/" + name + "-timeline.svg") == fresh);
  }
}

TEST_CASE("with six objects, pairs that never interact are left out", "[timeline]") {
  auto script = test::two_carriers();
  script.objects.push_back(test::dish("dish-far", 0.30, 0.50));
  script.objects.push_back(test::dish("dish-other", 0.90, -0.50));
  const auto d = hifes::sim::generate(script, 1);
  const auto r = hifes::observe(d.track);
  const std::string svg = svg_of(r, "six");
  CHECK(test::xml::check(svg).empty());
  CHECK_THAT(svg, Contains("red-penguin ~ orange-box  Hierarchy"));
  CHECK_THAT(svg, Contains("dish-orange ~ dish-green  Hierarchy"));
  CHECK(svg.find("dish-far ~") == std::string::npos);
  CHECK(svg.find("~ dish-far") == std::string::npos);
}

TEST_CASE("explanations (observe --explain) give the chain of evidence for T2 and T4", "[explain]") {
  std::ostringstream t2;
  hifes::write_explanation(t2, observe_file("t2.csv"));
  const std::string e2 = t2.str();
  CHECK_THAT(e2, Contains("(on dish-orange dish-green)\n  LOAD (Eq. 2): dish-orange stops at frame"));
  CHECK_THAT(e2, Contains("S_D(dish-orange, dish-green) = Near (K3)"));
  CHECK_THAT(e2, Contains("S_H = One-way(dish-orange) (K1): it hides the other"));
  CHECK_THAT(e2, Contains("not Yes: not carried in together"));
  CHECK_THAT(e2, Contains("(at dish-green shelf)\n  where it is at the end"));
  CHECK_THAT(e2, Contains("not seen: hidden by dish-orange"));
  CHECK_THAT(e2, Contains("(as-tray? dish-green)\n  carried dish-orange on it from frame"));
  CHECK_THAT(e2, Contains("s_M(dish-green) = Yes (K5), S_C(dish-orange, dish-green) = Yes (K5)"));
  std::ostringstream t4;
  hifes::write_explanation(t4, observe_file("t4.csv"));
  const std::string e4 = t4.str();
  CHECK_THAT(e4, Contains("(in red-penguin orange-box)\n  BOX (Eq. 3): red-penguin stops at frame"));
  CHECK_THAT(e4, Contains("S_H = One-way(orange-box) (K1): the other hides it"));
  CHECK_THAT(e4, Contains("s_M(red-penguin): Yes (observed)"));
  CHECK_THAT(e4, Contains("No (K5)"));
  CHECK_THAT(e4, Contains("(as-container? orange-box)\n  carried red-penguin in it from frame"));
  CHECK_THAT(
      e4, Contains("(at orange-box shelf)\n  where it is at the end") && Contains("seen there (observed)"));
}

TEST_CASE("the time axis has at most 41 ticks whatever the span: 1e-3 s to 1e12 s", "[timeline][hostile]") {
  for (const double span : {1e-3, 10.0, 3600.0, 1e12}) {
    INFO(span);
    std::ostringstream csv;
    csv << "# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1,0,0,0\n"
        << hifes::detail::format_number(span) << ",a,1,0,0,0\n";
    const auto seq = test::parse(csv.str());
    const std::string svg = svg_of(hifes::observe(seq), "span");
    CHECK(test::xml::check(svg).empty());
    const std::string axis =
        svg.substr(svg.find("<g class=\"axis\">"),
                   svg.find("</g>", svg.find("<g class=\"axis\">")) - svg.find("<g class=\"axis\">"));
    std::size_t ticks = 0;
    for (std::size_t at = 0; (at = axis.find("<line", at)) != std::string::npos; ++at) ++ticks;
    CHECK(ticks >= 1);
    CHECK(ticks <= 41);
  }
}
